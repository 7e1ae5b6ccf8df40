#pragma once
// What `pemrender check` writes besides its table: a JUnit XML file for CI systems and an
// HTML page showing golden, render and FLIP heatmap side by side for each test that did
// not pass.
#include <filesystem>
#include <vector>

#include "check_suite.hpp"
#include "core/expected.hpp"

namespace pem::cli {

// The Jenkins/Ant JUnit schema CI systems read: one testsuite, one testcase per test,
// <failure> for a failed comparison, <error> for a render that could not be compared.
Status write_junit(const std::filesystem::path& file, const api::CheckSuite& suite,
                   const std::vector<api::CheckResult>& results);

// DIR/index.html with a summary of every test and, for each one that did not pass, its
// golden, its render and the heatmap as PNGs in DIR/<test>/ (EXR shown through the
// neutral display transform). Self-contained: no scripts, no external assets.
Status write_html_report(const std::filesystem::path& dir, const api::CheckSuite& suite,
                         const std::vector<api::CheckResult>& results);

}  // namespace pem::cli
