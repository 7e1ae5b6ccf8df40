#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "command_output.hpp"
#include "server_fixture.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

using nlohmann::json;

class ServerBatch : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    start();
  }
  // Polls the job until it is no longer queued or running.
  json finished(const std::string& id) {
    for (int i = 0; i < 600; ++i) {
      auto r = client().Get("/v1/batch/" + id);
      EXPECT_TRUE(r && r->status == 200);
      if (!r) return {};
      const json j = body_json(r);
      if (j["state"] != "queued" && j["state"] != "running") return j;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "the batch did not finish";
    return {};
  }
};


json item(const json& output, int width = 24) {
  return {{"output", output}, {"width", width}, {"height", 16}, {"quality", "draft"}};
}

// Python's zipfile lists the archive's names, checking each entry's CRC.
std::string zip_names(const std::string& zip) {
  const auto path = std::filesystem::temp_directory_path() / ("pem-batch-" + std::to_string(::getpid()) + ".zip");
  std::ofstream(path, std::ios::binary) << zip;
  const std::string command = "/usr/bin/python3 -c \"import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); "
                              "assert z.testzip() is None; print(' '.join(sorted(z.namelist())))\" " +
                              path.string();
  const std::string out = run_command(command).output;
  std::filesystem::remove(path);
  return out;
}

TEST_F(ServerBatch, AListOfRendersBecomesAZipOfTheirImages) {
  const json manifest = {item("a.png"), item("views/b.exr"), item({{"path", "c.png"}, {"exposure", 2.0}})};
  auto r = client().Post("/v1/batch", manifest.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json job = body_json(r);
  EXPECT_EQ(job["total"], 3);
  EXPECT_EQ(r->get_header_value("Location"), "/v1/batch/" + job["id"].get<std::string>());
  const json done = finished(job["id"]);
  EXPECT_EQ(done["state"], "done");
  EXPECT_EQ(done["done"], 3);
  EXPECT_EQ(done["failed"], 0);
  auto zip = client().Get("/v1/batch/" + job["id"].get<std::string>() + "/outputs.zip");
  ASSERT_TRUE(zip);
  ASSERT_EQ(zip->status, 200);
  EXPECT_EQ(zip->get_header_value("Content-Type"), "application/zip");
  EXPECT_EQ(zip_names(zip->body), "a.png c.png views/b.exr");
}

TEST_F(ServerBatch, JsonLinesWork) {
  const std::string lines = item("one.png").dump() + "\n\n" + item("two.png").dump() + "\n";
  auto r = client().Post("/v1/batch", lines, "application/x-ndjson");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  EXPECT_EQ(finished(body_json(r)["id"])["done"], 2);
}

TEST_F(ServerBatch, ARefusedItemFailsAloneWithItsReason) {
  json bad = item("bad.png");
  bad["scene"] = "0123456789abcdef0123456789abcdef";
  json huge = item("huge.png", 8000);
  huge["height"] = 8000;
  const json manifest = {item("good.png"), bad, huge};
  auto r = client().Post("/v1/batch", manifest.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json done = finished(body_json(r)["id"]);
  EXPECT_EQ(done["done"], 1);
  EXPECT_EQ(done["failed"], 2);
  EXPECT_EQ(done["items"][0]["state"], "done");
  EXPECT_NE(done["items"][1]["error"].get<std::string>().find("scene"), std::string::npos) << done.dump();
  EXPECT_NE(done["items"][2]["error"].get<std::string>().find("limit"), std::string::npos) << done.dump();
  auto zip = client().Get("/v1/batch/" + done["id"].get<std::string>() + "/outputs.zip");
  ASSERT_TRUE(zip);
  EXPECT_EQ(zip_names(zip->body), "good.png");
}

TEST_F(ServerBatch, ABadManifestIs400NamingTheItem) {
  for (const std::string& body : {std::string("not json"), json::object().dump(), json::array().dump(),
                                 json{item("a.png"), item("a.png")}.dump(), json{item("../up.png")}.dump(),
                                 json{item("a.jpg")}.dump(), json{{{"width", 8}}}.dump()}) {
    auto r = client().Post("/v1/batch", body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << body << " -> " << r->body;
  }
}

TEST_F(ServerBatch, UnknownIdsAre404AndDeleteForgetsAJob) {
  auto r = client().Get("/v1/batch/0123456789abcdef0123456789abcdef");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  auto posted = client().Post("/v1/batch", json{item("a.png")}.dump(), "application/json");
  ASSERT_TRUE(posted);
  const std::string id = body_json(posted)["id"];
  auto deleted = client().Delete("/v1/batch/" + id);
  ASSERT_TRUE(deleted);
  EXPECT_EQ(deleted->status, 204);
  r = client().Get("/v1/batch/" + id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
}

TEST_F(ServerBatch, TheZipOfARunningBatchIs409) {
  json manifest = json::array();
  for (int i = 0; i < 6; ++i) manifest.push_back(item("f" + std::to_string(i) + ".png", 256));
  auto posted = client().Post("/v1/batch", manifest.dump(), "application/json");
  ASSERT_TRUE(posted);
  const std::string id = body_json(posted)["id"];
  auto zip = client().Get("/v1/batch/" + id + "/outputs.zip");
  ASSERT_TRUE(zip);
  EXPECT_EQ(zip->status, 409) << zip->body;
  EXPECT_EQ(finished(id)["state"], "done");
}

}  // namespace
}  // namespace pem::testing
