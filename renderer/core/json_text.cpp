#include "core/json_text.hpp"

namespace pem {
namespace {

struct TooDeep {};

}  // namespace

Expected<nlohmann::json> parse_json(std::string_view text, const std::string& what, int max_depth) {
  try {
    return nlohmann::json::parse(text.begin(), text.end(),
                                 [max_depth](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
                                   if (depth > max_depth) throw TooDeep{};
                                   return true;
                                 });
  } catch (const TooDeep&) {
    return make_error(ErrorCode::InvalidArgument,
                      what + ": nested more than " + std::to_string(max_depth) + " levels deep");
  } catch (const nlohmann::json::exception& e) {
    return make_error(ErrorCode::InvalidArgument, what + ": not valid JSON: " + e.what());
  }
}

}  // namespace pem
