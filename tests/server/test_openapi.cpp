#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command_output.hpp"
#include "server_fixture.hpp"

namespace pem::testing {
namespace {

const std::filesystem::path kSpec = std::filesystem::path(PEM_SOURCE_DIR) / "api" / "openapi.yaml";
// Installed by scripts/install-test-tools.sh (make test runs it).
const std::filesystem::path kRedocly = std::filesystem::path(PEM_SOURCE_DIR) / ".tools/node_modules/.bin/redocly";


TEST(OpenApi, TheContractPassesRedoclyLint) {
  ASSERT_TRUE(std::filesystem::exists(kRedocly)) << kRedocly << " is missing: run scripts/install-test-tools.sh";
  const CommandResult lint = run_command(kRedocly.string() + " lint " + kSpec.string());
  EXPECT_EQ(lint.exit_code, 0) << lint.output;
}

class OpenApiRoutes : public ServerTest {};

TEST_F(OpenApiRoutes, TheDocumentedRoutesAreTheServersRoutes) {
  ASSERT_TRUE(std::filesystem::exists(kRedocly)) << kRedocly << " is missing: run scripts/install-test-tools.sh";
  const auto bundled = std::filesystem::temp_directory_path() / ("pem-openapi-" + std::to_string(::getpid()) + ".json");
  const CommandResult bundle = run_command(kRedocly.string() + " bundle " + kSpec.string() + " --ext json -o " +
                                           bundled.string());
  ASSERT_EQ(bundle.exit_code, 0) << bundle.output;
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
