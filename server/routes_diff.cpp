#include <httplib.h>

#include <cstdlib>
#include <fstream>
#include <utility>

#include "core/json_text.hpp"
#include "image/image_io.hpp"
#include "image_diff.hpp"
#include "problem.hpp"
#include "render_queue.hpp"
#include "routes.hpp"
#include "service_state.hpp"

namespace pem::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The two uploads as files for the decoder, removed when the request is done.
class ScratchFolder {
 public:
  static Expected<ScratchFolder> make() {
    std::string pattern = (fs::temp_directory_path() / "pemrender-diff-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) return make_error(ErrorCode::Io, "cannot create a folder for the images");
    return ScratchFolder(pattern);
  }
  ScratchFolder(ScratchFolder&& other) noexcept : path_(std::exchange(other.path_, {})) {}
  ~ScratchFolder() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  explicit ScratchFolder(fs::path path) : path_(std::move(path)) {}
  fs::path path_;
};

// The part's bytes under a name whose extension the decoder goes by: EXR by its magic
// number, anything else as PNG (or what OpenImageIO finds it to be).
Expected<fs::path> saved_part(const httplib::Request& req, const std::string& field, const fs::path& folder,
                              uint64_t max_pixels) {
  const std::string& bytes = req.get_file_value(field).content;
  const bool exr = bytes.size() >= 4 && bytes.compare(0, 4, "\x76\x2f\x31\x01") == 0;
  const fs::path file = folder / (field + (exr ? ".exr" : ".png"));
  std::ofstream(file, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  PEM_TRY(extent, read_image_extent(file));
  if (uint64_t(extent.width) * extent.height > max_pixels)
    return make_error(ErrorCode::LimitExceeded, std::to_string(extent.width) + "x" + std::to_string(extent.height) +
                                                    " is more than the limit of " + std::to_string(max_pixels) + " pixels");
  return file;
}

bool flag(const httplib::Request& req, const std::string& name) {
  const std::string v = req.has_param(name) ? req.get_param_value(name) : "";
  return v == "1" || v == "true";
}

Expected<api::DiffOptions> diff_options(const httplib::Request& req) {
  api::DiffOptions options;
  options.mask_alpha = flag(req, "mask_alpha");
  if (req.has_param("ppd")) {
    const std::string text = req.get_param_value("ppd");
    char* end = nullptr;
    const double ppd = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(ppd >= api::kFlipMinPpd && ppd <= api::kFlipMaxPpd))
      return make_error(ErrorCode::InvalidArgument, "ppd: \"" + text + "\" is not a number of pixels per degree in [" +
                                                        std::to_string(int(api::kFlipMinPpd)) + ", " +
                                                        std::to_string(int(api::kFlipMaxPpd)) + "]");
    options.ppd = ppd;
  }
  if (req.has_file("thresholds")) {
    PEM_TRY(j, parse_json(req.get_file_value("thresholds").content, "part \"thresholds\""));
    PEM_TRY(thresholds, api::parse_diff_thresholds(j));
    options.thresholds = thresholds;
  }
  return options;
}

std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                       (i + 2 < bytes.size() ? uint32_t(bytes[i + 2]) : 0);
    out.push_back(digits[(n >> 18) & 63]);
    out.push_back(digits[(n >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? digits[n & 63] : '=');
  }
  return out;
}

// The comparison and, when asked, its heatmap as a PNG data URI the page can show as is.
Expected<json> compare(const fs::path& test, const fs::path& reference, const api::DiffOptions& options,
                       bool heatmap) {
  PEM_TRY(report, api::diff_files(test, reference, options));
  json body = api::diff_report_json(report);
  if (heatmap) {
    EncodeOptions png;
    png.format = ImageFormat::Png;
    PEM_TRY(bytes, encode_image(api::diff_heatmap(report), png));
    body["heatmap"] = "data:image/png;base64," + base64(bytes);
  }
  return body;
}

}  // namespace

std::vector<Route> diff_routes(ServiceState& state) {
  return {
      {"POST", "/v1/diff", "POST /v1/diff",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         if (media_type(req) != "multipart/form-data")
           return send_problem(res, problem(415, "POST /v1/diff takes multipart/form-data with parts test and "
                                                 "reference (PNG or EXR) and, optionally, thresholds (JSON)"));
         auto options = diff_options(req);
         if (!options.ok()) return send_problem(res, problem(400, options.error().message));
         auto folder = ScratchFolder::make();
         if (!folder.ok()) return send_problem(res, problem_from_error(folder.error()));
         for (const char* part : {"test", "reference"})
           if (!req.has_file(part))
             return send_problem(res, problem(400, "part \"" + std::string(part) + "\" is missing: send the image as a "
                                                   "file part"));
         const uint64_t max_pixels = state.options.limits.output_pixels;
         auto test = saved_part(req, "test", folder->path(), max_pixels);
         if (!test.ok()) return send_problem(res, problem_from_input_error(test.error(), "part \"test\""));
         auto reference = saved_part(req, "reference", folder->path(), max_pixels);
         if (!reference.ok()) return send_problem(res, problem_from_input_error(reference.error(), "part \"reference\""));
         // FLIP is seconds of CPU for a large pair: it takes a place in the render queue like a render.
         std::optional<Expected<json>> outcome;
         const bool heatmap = flag(req, "heatmap");
         auto task = state.queue->submit([&] { outcome = compare(*test, *reference, *options, heatmap); },
                                         Clock::now() + state.options.deadline);
         if (!task) {
           res.set_header("Retry-After", "1");
           return send_problem(res, problem(429, "the render queue is full; retry after a second"));
         }
         if (task->wait() == QueuedTask::State::Abandoned)
           return send_problem(res, problem(503, "the comparison could not start within the deadline"));
         if (!outcome->ok()) {
           const Error& e = outcome->error();
           // Both parts decoded their headers already: a failure now is in their data, not the service.
           if (e.code == ErrorCode::SizeMismatch || e.code == ErrorCode::Io)
             return send_problem(res, problem(422, e.message));
           return send_problem(res, problem_from_input_error(e, "the images"));
         }
         send_json(res, 200, **outcome);
       }},
  };
}

}  // namespace pem::server
