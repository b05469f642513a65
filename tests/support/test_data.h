// Where the real test files live: $BONELESS_DATA, else the ../shared/data beside the checkout.
// Tests on real files carry the ctest label `real` and skip (with the path they looked at)
// when the folder is absent. In CI (CI=true) with the folder present, a missing file is a
// failure, not a skip: a renamed or lost file must not turn a real test into a silent pass.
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

// CI=true and the data folder exists: real tests must run, not skip.
inline bool data_required() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true" && std::filesystem::is_directory(data_dir());
}

}  // namespace boneless::test

// Skips the current test when `relative` (a file or folder under the data dir) is missing; fails
// it instead when data_required() (CI with the data folder present).
#define BONELESS_REQUIRE_DATA(relative)                                                          \
  do {                                                                                           \
    if (!std::filesystem::exists(::boneless::test::data_file(relative))) {                       \
      if (::boneless::test::data_required())                                                     \
        GTEST_FAIL() << "CI=true and " << ::boneless::test::data_dir().string()                  \
                     << " exists, but not " << ::boneless::test::data_file(relative).string();   \
      GTEST_SKIP() << "real data not found: " << ::boneless::test::data_file(relative).string()  \
                   << " (set BONELESS_DATA)";                                                    \
    }                                                                                            \
  } while (0)
