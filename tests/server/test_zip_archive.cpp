#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "command_output.hpp"
#include "zip_archive.hpp"

namespace pem::testing {
namespace {

// Python's zipfile is the independent reader: it checks every entry's CRC-32.
std::string python_listing(const std::string& archive) {
  const auto path = std::filesystem::temp_directory_path() / ("pem-zip-" + std::to_string(::getpid()) + ".zip");
  std::ofstream(path, std::ios::binary) << archive;
  const std::string command = "/usr/bin/python3 -c \"import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); "
                              "bad = z.testzip(); print('bad' if bad else ';'.join(i.filename + '=' + "
                              "z.read(i).decode() for i in z.infolist()))\" " +
                              path.string();
  const std::string out = run_command(command).output;
  std::filesystem::remove(path);
  return out;
}

TEST(ZipArchive, PythonsZipfileReadsEveryEntryBack) {
  auto zip = server::zip_stored({{"a.png", "first"}, {"views/b.exr", "second"}, {"empty.txt", ""}});
  ASSERT_TRUE(zip.ok()) << zip.error().message;
  EXPECT_EQ(python_listing(*zip), "a.png=first;views/b.exr=second;empty.txt=");
}

TEST(ZipArchive, AnEmptyArchiveIsValid) {
  auto zip = server::zip_stored({});
  ASSERT_TRUE(zip.ok());
  EXPECT_EQ(zip->size(), 22u);  // the end-of-central-directory record alone
  EXPECT_EQ(python_listing(*zip), "");
}

TEST(ZipArchive, NamesThatLeaveTheArchiveAreRefused) {
  for (const char* name : {"", "/etc/passwd", "../up.png", "a/../../b", "a//b", "a\\b"}) {
    auto zip = server::zip_stored({{name, "x"}});
    ASSERT_FALSE(zip.ok()) << name;
    EXPECT_EQ(zip.error().code, ErrorCode::InvalidArgument) << name;
  }
}

TEST(ZipArchive, TheSameEntriesGiveTheSameBytes) {
  EXPECT_EQ(*server::zip_stored({{"a", "1"}}), *server::zip_stored({{"a", "1"}}));
}

}  // namespace
}  // namespace pem::testing
