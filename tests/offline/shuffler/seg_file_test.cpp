// PSB .seg files: round trip, and bad files fail with the file and line named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "offline/shuffler/seg_file.h"

namespace boneless::shuffler {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("shuffler_" + std::to_string(::getpid()) + "_" + name);
}

TEST(SegFile, RoundTrip) {
  std::vector<std::uint32_t> labels = {0, 0, 1, 2, 1, 7, 0};
  auto p = temp("round.seg");
  write_seg(p, labels);
  EXPECT_EQ(read_seg(p, labels.size()), labels);
  EXPECT_EQ(read_seg(p), labels);
  std::filesystem::remove(p);
}

TEST(SegFile, BadFilesThrowWithTheLine) {
  auto p = temp("bad.seg");
  {
    std::ofstream(p) << "0\n1\nx\n";
  }
  try {
    read_seg(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 3");
  }
  {
    std::ofstream(p) << "0\n-1\n";
  }
  EXPECT_THROW(read_seg(p), InputError);
  {
    std::ofstream(p) << "0\n1\n2\n\n";
  }
  EXPECT_EQ(read_seg(p, 3).size(), 3u);
  EXPECT_THROW(read_seg(p, 4), InputError);  // wrong face count
  EXPECT_THROW(read_seg(temp("missing.seg")), InputError);
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace boneless::shuffler
