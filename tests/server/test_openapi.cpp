#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "server_fixture.hpp"

namespace pem::testing {
namespace {

const std::filesystem::path kSpec = std::filesystem::path(PEM_SOURCE_DIR) / "api" / "openapi.yaml";
// Installed by scripts/install-test-tools.sh (make test runs it).
const std::filesystem::path kRedocly = std::filesystem::path(PEM_SOURCE_DIR) / ".tools/node_modules/.bin/redocly";

int run(const std::string& command, std::string& output) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(OpenApi, TheContractPassesRedoclyLint) {
  ASSERT_TRUE(std::filesystem::exists(kRedocly)) << kRedocly << " is missing: run scripts/install-test-tools.sh";
  std::string output;
  EXPECT_EQ(run(kRedocly.string() + " lint " + kSpec.string(), output), 0) << output;
}

class OpenApiRoutes : public ServerTest {};

TEST_F(OpenApiRoutes, TheDocumentedRoutesAreTheServersRoutes) {
  ASSERT_TRUE(std::filesystem::exists(kRedocly)) << kRedocly << " is missing: run scripts/install-test-tools.sh";
  const auto bundled = std::filesystem::temp_directory_path() / ("pem-openapi-" + std::to_string(::getpid()) + ".json");
  std::string output;
  ASSERT_EQ(run(kRedocly.string() + " bundle " + kSpec.string() + " --ext json -o " + bundled.string(), output), 0)
      << output;
  std::ifstream in(bundled);
  const auto spec = nlohmann::json::parse(in);
  std::filesystem::remove(bundled);
  std::set<std::string> documented;
  for (const auto& [path, item] : spec["paths"].items())
    for (const auto& [method, operation] : item.items()) {
      if (method == "parameters") continue;
      std::string upper = method;
      for (char& c : upper) c = char(std::toupper(static_cast<unsigned char>(c)));
      documented.insert(upper + " " + path);
    }
  start();
  const auto& names = route_names();
  const std::set<std::string> served(names.begin(), names.end());
  EXPECT_EQ(documented, served);
}

}  // namespace
}  // namespace pem::testing
