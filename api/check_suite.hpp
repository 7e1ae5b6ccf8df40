#pragma once
// `pemrender check`: render tests compared with golden images. A tests file is JSON:
//   {"thresholds": {...}, "tests": [{"name", "request", "golden", "thresholds", "mask_alpha"}]}
// The suite's thresholds are the defaults; a test's own override them key by key. Paths
// (the request's scene and probe, the golden) resolve against the file's folder and must
// stay under a root.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/expected.hpp"
#include "image_diff.hpp"
#include "render_request.hpp"

namespace pem::api {

class RenderSession;

struct CheckTest {
  std::string name;               // unique in the suite; letters, digits, '.', '_', '-'
  RenderRequest request;          // paths resolved; output format that of the golden
  std::filesystem::path golden;   // resolved; .png or .exr
  DiffOptions diff;
};

struct CheckSuite {
  std::string name;  // the tests file's stem, the JUnit suite's name
  std::vector<CheckTest> tests;
};

Expected<CheckSuite> parse_check_suite(const nlohmann::json& json, const std::string& name,
                                       const std::filesystem::path& base, const std::filesystem::path& root);
// NotFound for a missing file; InvalidArgument naming the test and field for bad content.
Expected<CheckSuite> read_check_suite(const std::filesystem::path& file, const std::filesystem::path& root);

enum class CheckOutcome {
  Pass,
  Warn,
  Fail,   // over a threshold, a different size, or no golden yet
  Error,  // the render failed or the golden cannot be read
};

enum class GoldenUpdate { None, Failing, All };

struct CheckOptions {
  std::filesystem::path output_dir;  // where each test's render is written, as <name>.png|exr
  GoldenUpdate update = GoldenUpdate::None;
};

struct CheckResult {
  std::string name;
  CheckOutcome outcome = CheckOutcome::Error;
  std::string message;             // why it failed, in words; empty for a pass
  std::optional<DiffReport> diff;  // absent when nothing could be compared
  std::filesystem::path output;    // the render, when it was made
  std::filesystem::path golden;
  bool golden_updated = false;     // the render became the golden (--update)
  double seconds = 0;              // render and compare
  std::vector<std::string> validation;  // what the Vulkan validation layer said of the render
};

// Renders every test through the session in the order given, compares it with its golden
// and, as `options.update` asks, makes the render the new golden (an updated test counts
// as passed). `on_result` sees each result as it is made.
std::vector<CheckResult> run_check_suite(RenderSession& session, const CheckSuite& suite, const CheckOptions& options,
                                         const std::function<void(const CheckResult&)>& on_result = {});

const char* to_string(CheckOutcome outcome);

}  // namespace pem::api
