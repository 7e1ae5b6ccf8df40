#include "check_suite.hpp"

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "core/json_text.hpp"
#include "render_job.hpp"
#include "render_session.hpp"

namespace pem::api {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Error suite_error(const std::string& where, const std::string& reason) {
  return make_error(ErrorCode::InvalidArgument, where + ": " + reason);
}

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 128 || name == "." || name == "..") return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

Expected<ImageFormat> golden_format(const fs::path& golden, const std::string& where) {
  std::string ext = golden.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  return suite_error(where + ".golden", "'" + golden.string() + "' is neither .png nor .exr");
}

Expected<CheckTest> parse_test(const json& t, const json& suite_thresholds, const std::string& where,
                               const fs::path& base, const fs::path& root) {
  if (!t.is_object()) return suite_error(where, "must be an object");
  for (const auto& [key, value] : t.items())
    if (key != "name" && key != "request" && key != "golden" && key != "thresholds" && key != "mask_alpha")
      return suite_error(where + "." + key, "unknown field");
  CheckTest test;
  if (!t.contains("name") || !t["name"].is_string()) return suite_error(where + ".name", "a string is required");
  test.name = t["name"].get<std::string>();
  if (!valid_name(test.name))
    return suite_error(where + ".name", "'" + test.name + "' must be 1-128 letters, digits, '.', '_' or '-'");
  const std::string at = where + " (" + test.name + ")";
  if (!t.contains("request")) return suite_error(at + ".request", "a render request is required");
  auto request = parse_render_request(t["request"]);
  if (!request.ok()) return suite_error(at, request.error().message);
  auto resolved = resolve_paths_within(std::move(*request), base, root);
  if (!resolved.ok()) return suite_error(at, resolved.error().message);
  test.request = std::move(*resolved);
  if (!t.contains("golden") || !t["golden"].is_string()) return suite_error(at + ".golden", "a path is required");
  PEM_TRY(golden, resolve_path_within(t["golden"].get<std::string>(), base, root, at + ".golden"));
  test.golden = golden;
  PEM_TRY(format, golden_format(test.golden, at));
  const json& output = t["request"].is_object() && t["request"].contains("output") ? t["request"]["output"] : json();
  if (output.is_object() && output.contains("format") && test.request.output.format != format)
    return suite_error(at + ".request.output.format", "differs from the golden's format");
  test.request.output.format = format;
  json thresholds = suite_thresholds;
  if (t.contains("thresholds")) {
    if (!t["thresholds"].is_object()) return suite_error(at + ".thresholds", "must be an object");
    thresholds.merge_patch(t["thresholds"]);
  }
  auto parsed = parse_diff_thresholds(thresholds);
  if (!parsed.ok()) return suite_error(at + ".thresholds", parsed.error().message);
  test.diff.thresholds = *parsed;
  if (t.contains("mask_alpha")) {
    if (!t["mask_alpha"].is_boolean()) return suite_error(at + ".mask_alpha", "must be true or false");
    test.diff.mask_alpha = t["mask_alpha"].get<bool>();
  }
  return test;
}

}  // namespace

Expected<CheckSuite> parse_check_suite(const json& j, const std::string& name, const fs::path& base,
                                       const fs::path& root) {
  if (!j.is_object()) return suite_error("tests file", "must be an object with a \"tests\" list");
  for (const auto& [key, value] : j.items())
    if (key != "thresholds" && key != "tests" && key.rfind("x-", 0) != 0) return suite_error(key, "unknown field");
  json thresholds = json::object();
  if (j.contains("thresholds")) {
    if (!j["thresholds"].is_object()) return suite_error("thresholds", "must be an object");
    thresholds = j["thresholds"];
    auto valid = parse_diff_thresholds(thresholds);
    if (!valid.ok()) return suite_error("thresholds", valid.error().message);
  }
  if (!j.contains("tests") || !j["tests"].is_array()) return suite_error("tests", "a list of tests is required");
  CheckSuite suite;
  suite.name = name;
  std::set<std::string> names;
  for (size_t i = 0; i < j["tests"].size(); ++i) {
    PEM_TRY(test, parse_test(j["tests"][i], thresholds, "tests[" + std::to_string(i) + "]", base, root));
    if (!names.insert(test.name).second)
      return suite_error("tests[" + std::to_string(i) + "].name", "'" + test.name + "' is used twice");
    suite.tests.push_back(std::move(test));
  }
  return suite;
}

Expected<CheckSuite> read_check_suite(const fs::path& file, const fs::path& root) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open the tests file " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  PEM_TRY(j, parse_json(text.str(), file.string()));
  auto suite = parse_check_suite(j, file.stem().string(), file.parent_path(), root);
  if (!suite.ok()) return make_error(suite.error().code, file.string() + ": " + suite.error().message);
  return suite;
}

namespace {

Status copy_atomically(const fs::path& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) return make_error(ErrorCode::Io, "cannot read " + from.string());
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::error_code ec;
  if (to.has_parent_path()) fs::create_directories(to.parent_path(), ec);
  return write_file_atomically(to, std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

CheckOutcome outcome_of(DiffVerdict verdict) {
  switch (verdict) {
    case DiffVerdict::Pass: return CheckOutcome::Pass;
    case DiffVerdict::Warn: return CheckOutcome::Warn;
    case DiffVerdict::Fail: return CheckOutcome::Fail;
  }
  return CheckOutcome::Fail;
}

std::string joined(const std::vector<std::string>& reasons) {
  std::string out;
  for (const auto& r : reasons) out += (out.empty() ? "" : "; ") + r;
  return out;
}

// Renders the test into options.output_dir and compares it; no golden update yet.
CheckResult run_one(RenderSession& session, const CheckTest& test, const CheckOptions& options) {
  CheckResult r;
  r.name = test.name;
  r.golden = test.golden;
  auto rendered = render(session, test.request);
  if (!rendered.ok()) {
    r.message = "render failed: " + rendered.error().message;
    return r;
  }
  for (const auto& m : rendered->validation) r.validation.push_back(m.severity + ": " + m.text);
  auto bytes = encode_output(rendered->frame, test.request.output, test.request.background);
  if (!bytes.ok()) {
    r.message = "encoding failed: " + bytes.error().message;
    return r;
  }
  r.output = options.output_dir / (test.name + test.golden.extension().string());
  if (auto written = write_file_atomically(r.output, *bytes); !written.ok()) {
    r.output.clear();
    r.message = written.error().message;
    return r;
  }
  std::error_code ec;
  if (!fs::exists(test.golden, ec)) {
    r.outcome = CheckOutcome::Fail;
    r.message = "no golden image at " + test.golden.string();
    return r;
  }
  auto diff = diff_files(r.output, test.golden, test.diff);
  if (!diff.ok()) {
    // A golden of another size is a failed comparison; an unreadable one is an error.
    r.outcome = diff.error().code == ErrorCode::SizeMismatch ? CheckOutcome::Fail : CheckOutcome::Error;
    r.message = diff.error().message;
    return r;
  }
  r.outcome = outcome_of(diff->verdict);
  r.message = joined(diff->reasons);
  r.diff = std::move(*diff);
  return r;
}

bool wants_update(GoldenUpdate update, CheckOutcome outcome) {
  if (outcome == CheckOutcome::Error) return false;
  return update == GoldenUpdate::All || (update == GoldenUpdate::Failing && outcome == CheckOutcome::Fail);
}

}  // namespace

std::vector<CheckResult> run_check_suite(RenderSession& session, const CheckSuite& suite, const CheckOptions& options,
                                         const std::function<void(const CheckResult&)>& on_result) {
  std::vector<CheckResult> results;
  std::error_code ec;
  fs::create_directories(options.output_dir, ec);
  for (const auto& test : suite.tests) {
    const auto start = std::chrono::steady_clock::now();
    CheckResult r = ec ? CheckResult{test.name, CheckOutcome::Error,
                                     "cannot create " + options.output_dir.string() + ": " + ec.message()}
                       : run_one(session, test, options);
    if (wants_update(options.update, r.outcome)) {
      if (auto copied = copy_atomically(r.output, test.golden); copied.ok())
        r.golden_updated = true;
      else
        r.outcome = CheckOutcome::Error, r.message = "cannot update the golden: " + copied.error().message;
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (on_result) on_result(r);
    results.push_back(std::move(r));
  }
  return results;
}

const char* to_string(CheckOutcome outcome) {
  switch (outcome) {
    case CheckOutcome::Pass: return "pass";
    case CheckOutcome::Warn: return "warn";
    case CheckOutcome::Fail: return "fail";
    case CheckOutcome::Error: return "error";
  }
  return "error";
}

}  // namespace pem::api
