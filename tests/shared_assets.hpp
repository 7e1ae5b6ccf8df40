#pragma once
// Locates ../shared (spec, assets, reference images) beside the repository. Tests that
// need it call PEM_REQUIRE_SHARED() and are skipped, saying so, where it is absent.
#include <filesystem>

#include <gtest/gtest.h>

namespace pem::testing {

inline std::filesystem::path shared_dir() {
  return std::filesystem::path(PEM_SOURCE_DIR).parent_path() / "shared";
}

inline bool have_shared() { return std::filesystem::is_directory(shared_dir() / "assets"); }

}  // namespace pem::testing

#define PEM_REQUIRE_SHARED()                                                              \
  do {                                                                                    \
    if (!::pem::testing::have_shared())                                                   \
      GTEST_SKIP() << "../shared is absent (" << ::pem::testing::shared_dir() << "); skipped"; \
  } while (0)
