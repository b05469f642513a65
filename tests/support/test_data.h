// Where the real test files live: $BONELESS_DATA, else the ../shared/data beside the checkout.
// Tests on real files carry the ctest label `real` and skip (with the path they looked at)
// when the folder is absent.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace boneless::test {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("BONELESS_DATA"); env && *env) return env;
  return BONELESS_DEFAULT_DATA_DIR;
}

// Full path of a file under the data folder.
inline std::filesystem::path data_file(const std::string& relative) { return data_dir() / relative; }

}  // namespace boneless::test

// Skips the current test when `relative` (a file or folder under the data dir) is missing.
#define BONELESS_REQUIRE_DATA(relative)                                                        \
  do {                                                                                         \
    if (!std::filesystem::exists(::boneless::test::data_file(relative)))                       \
      GTEST_SKIP() << "real data not found: " << ::boneless::test::data_file(relative).string() \
                   << " (set BONELESS_DATA)";                                                  \
  } while (0)
