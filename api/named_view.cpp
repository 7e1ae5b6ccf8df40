#include "named_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include <glm/geometric.hpp>

namespace pem::api {
namespace {

constexpr std::array<std::pair<NamedView, const char*>, 6> kNames{{{NamedView::Front, "front"},
                                                                   {NamedView::Back, "back"},
                                                                   {NamedView::Left, "left"},
                                                                   {NamedView::Right, "right"},
                                                                   {NamedView::Top, "top"},
                                                                   {NamedView::ThreeQuarter, "three-quarter"}}};

struct ViewFrame {
  glm::dvec3 from;  // unit, from the centre toward the camera
  glm::dvec3 up;
};

ViewFrame view_frame(NamedView view) {
  switch (view) {
    case NamedView::Front: return {{0, 0, 1}, {0, 1, 0}};
    case NamedView::Back: return {{0, 0, -1}, {0, 1, 0}};
    case NamedView::Left: return {{-1, 0, 0}, {0, 1, 0}};
    case NamedView::Right: return {{1, 0, 0}, {0, 1, 0}};
    // Seen from above with the back at the top of the image, as a plan view is drawn.
    case NamedView::Top: return {{0, 1, 0}, {0, 0, -1}};
    case NamedView::ThreeQuarter: return {glm::normalize(glm::dvec3(0.55, 0.35, 0.75)), {0, 1, 0}};
  }
  return {{0, 0, 1}, {0, 1, 0}};
}

}  // namespace

Expected<NamedView> parse_named_view(std::string_view name) {
  std::string choices;
  for (const auto& [view, text] : kNames) {
    if (name == text) return view;
    choices += std::string(choices.empty() ? "" : ", ") + text;
  }
  return make_error(ErrorCode::InvalidArgument, "unknown view '" + std::string(name) + "' (one of " + choices + ")");
}

const char* to_string(NamedView view) {
  for (const auto& [v, text] : kNames)
    if (v == view) return text;
  return "front";
}

Expected<std::vector<NamedView>> parse_named_views(std::string_view list) {
  std::vector<NamedView> views;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    PEM_TRY(view, parse_named_view(list.substr(start, end - start)));
    views.push_back(view);
    start = end + 1;
  }
  return views;
}

Camera framing_camera(const Bounds& bounds, NamedView view, double aspect) {
  if (bounds.empty()) return Camera{{0.0, 1.2, 5.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, 40.0};
  const glm::dvec3 lo(bounds.min), hi(bounds.max);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * glm::length(hi - lo), 1e-9);
  const double yfov = 40.0;
  const double half_y = 0.5 * yfov * std::numbers::pi / 180.0;
  // The narrower of the two half-angles decides: the horizontal one in a portrait frame.
  const double half = aspect >= 1.0 ? half_y : std::atan(std::tan(half_y) * aspect);
  // A sphere at distance d subtends asin(r / d); 1.1 leaves a margin around it.
  const double distance = 1.1 * radius / std::sin(half);
  const ViewFrame frame = view_frame(view);
  return Camera{centre + distance * frame.from, centre, frame.up, yfov};
}

}  // namespace pem::api
