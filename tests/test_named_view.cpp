// Named views: each looks at the bounds' centre from its side and keeps the whole
// bounding sphere in the frame, whatever the frame's aspect.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "named_view.hpp"
#include "scene_inputs.hpp"

namespace {

using pem::api::NamedView;

const NamedView kViews[] = {NamedView::Front, NamedView::Back,  NamedView::Left,
                            NamedView::Right, NamedView::Top,   NamedView::ThreeQuarter};

pem::Bounds bounds() {
  pem::Bounds b;
  b.min = {-1.0f, 0.0f, -0.5f};
  b.max = {3.0f, 2.0f, 0.5f};
  return b;
}

TEST(NamedView, EveryViewFramesTheWholeBoundingSphereAtAnyAspect) {
  const pem::Bounds b = bounds();
  const glm::dvec3 centre = 0.5 * (glm::dvec3(b.min) + glm::dvec3(b.max));
  const double radius = 0.5 * glm::length(glm::dvec3(b.max) - glm::dvec3(b.min));
  for (double aspect : {0.25, 0.5, 1.0, 16.0 / 9.0, 4.0})
    for (NamedView view : kViews) {
      const pem::Camera c = pem::api::framing_camera(b, view, aspect);
      EXPECT_EQ(c.target, centre);
      const double half_y = 0.5 * c.yfov_deg * std::numbers::pi / 180.0;
      const double half_x = std::atan(std::tan(half_y) * aspect);
      const double subtended = std::asin(radius / glm::length(c.position - centre));
      // Inside the narrower half-angle, and filling most of it (a thumbnail, not a speck).
      EXPECT_LT(subtended, std::min(half_x, half_y)) << to_string(view) << " at " << aspect;
      EXPECT_GT(subtended, 0.8 * std::min(half_x, half_y)) << to_string(view) << " at " << aspect;
    }
}

TEST(NamedView, EachViewStandsOnItsOwnSide) {
  const pem::Bounds b = bounds();
  const auto from = [&](NamedView v) {
    const pem::Camera c = pem::api::framing_camera(b, v, 1.0);
    return glm::normalize(c.position - c.target);
  };
  EXPECT_GT(from(NamedView::Front).z, 0.999);
  EXPECT_LT(from(NamedView::Back).z, -0.999);
  EXPECT_LT(from(NamedView::Left).x, -0.999);
  EXPECT_GT(from(NamedView::Right).x, 0.999);
  EXPECT_GT(from(NamedView::Top).y, 0.999);
  const glm::dvec3 q = from(NamedView::ThreeQuarter);
  EXPECT_TRUE(q.x > 0 && q.y > 0 && q.z > 0 && q.z > q.x && q.x > q.y);
  // Seen from above, the front is at the bottom of the image.
  EXPECT_EQ(pem::api::framing_camera(b, NamedView::Top, 1.0).up, glm::dvec3(0, 0, -1));
}

TEST(NamedView, ThreeQuarterAtASquareFrameIsTheAutomaticCamera) {
  const pem::Camera a = pem::api::automatic_camera(bounds());
  const pem::Camera q = pem::api::framing_camera(bounds(), NamedView::ThreeQuarter, 1.0);
  EXPECT_EQ(a.position, q.position);
  EXPECT_EQ(a.yfov_deg, q.yfov_deg);
}

TEST(NamedView, AListIsReadInOrderAndAnUnknownNameIsRefused) {
  const auto views = pem::api::parse_named_views("top,three-quarter,front");
  ASSERT_TRUE(views.ok());
  EXPECT_EQ(*views, (std::vector<NamedView>{NamedView::Top, NamedView::ThreeQuarter, NamedView::Front}));
  const auto bad = pem::api::parse_named_views("front,side");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("'side'"), std::string::npos);
  EXPECT_FALSE(pem::api::parse_named_views("front,").ok());
}

}  // namespace
