#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace boneless {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, ReplacesOnSuccessKeepsOldOnFailure) {
  auto dir = std::filesystem::temp_directory_path() / ("boneless_atomic_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto path = dir / "out.txt";
  write_file_atomically(path, "first");
  EXPECT_EQ(slurp(path), "first");
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw std::runtime_error("writer failed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "first");
  // No temporary is left behind.
  std::size_t files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++files;
  EXPECT_EQ(files, 1u);
  write_file_atomically(path, "second");
  EXPECT_EQ(slurp(path), "second");
  EXPECT_THROW(write_file_atomically(dir / "no_such_dir" / "x.txt", "x"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boneless
