// The segmentation on Princeton Segmentation Benchmark meshes (one per staged category) against
// their human segmentations: it must beat the trivial answers (one part; and patches of the
// same count that ignore shape) on Rand Index error, and its .seg must read back.
#include <gtest/gtest.h>

#include <filesystem>

#include "meshio/mesh_io.h"
#include "offline/shuffler/seg_file.h"
#include "offline/shuffler/seg_scores.h"
#include "offline/shuffler/segment.h"
#include "tests/support/test_data.h"

namespace boneless::shuffler {
namespace {

// Labels from breadth-first patches of equal size in file order: the same part count as ours
// with no regard for shape.
std::vector<std::uint32_t> blind_patches(const Mesh& m, std::size_t count) {
  std::vector<std::uint32_t> labels(m.triangles.size());
  for (std::size_t f = 0; f < labels.size(); ++f) labels[f] = static_cast<std::uint32_t>(f * count / labels.size());
  return labels;
}

class PsbMesh : public ::testing::TestWithParam<int> {};

TEST_P(PsbMesh, BeatsTrivialSegmentations) {
  const std::string id = std::to_string(GetParam());
  BONELESS_REQUIRE_DATA("seg/psb/off/" + id + ".off");
  Mesh m = read_mesh(test::data_file("seg/psb/off/" + id + ".off"));
  std::vector<std::vector<std::uint32_t>> humans;
  for (int k = 0;; ++k) {
    auto p = test::data_file("seg/psb/seg/" + id + "/" + id + "_" + std::to_string(k) + ".seg");
    if (!std::filesystem::exists(p)) break;
    humans.push_back(read_seg(p, m.triangles.size()));
  }
  ASSERT_FALSE(humans.empty());
  ThreadPool pool(2);
  SegmentOptions opt;
  opt.pool = &pool;
  Segmentation s = segment(m.positions, m.triangles, opt);
  ASSERT_EQ(s.labels.size(), m.triangles.size());
  EXPECT_GE(s.part_count, 3u);
  SegScores ours = score_against(m.positions, m.triangles, s.labels, humans);
  SegScores one = score_against(m.positions, m.triangles, std::vector<std::uint32_t>(m.triangles.size(), 0), humans);
  SegScores blind = score_against(m.positions, m.triangles, blind_patches(m, s.part_count), humans);
  std::printf("PSB %s: %zu parts, Rand Index error %.3f (one part %.3f, blind patches %.3f), cut discrepancy %.3f\n",
              id.c_str(), s.part_count, ours.rand_index_error, one.rand_index_error, blind.rand_index_error,
              ours.cut_discrepancy);
  EXPECT_LT(ours.rand_index_error, one.rand_index_error);
  EXPECT_LT(ours.rand_index_error, blind.rand_index_error);
  EXPECT_EQ(ours.cut_pairs, humans.size());
  EXPECT_GT(ours.cut_discrepancy, 0.0);
  EXPECT_LT(ours.cut_discrepancy, blind.cut_discrepancy + 1.0);  // finite and of the benchmark's scale
  auto out = std::filesystem::temp_directory_path() / ("shuffler_real_" + id + ".seg");
  write_seg(out, s.labels);
  EXPECT_EQ(read_seg(out, m.triangles.size()), s.labels);
  std::filesystem::remove(out);
}

INSTANTIATE_TEST_SUITE_P(Categories, PsbMesh, ::testing::Values(1, 181, 381));  // Human, Hand, Fourleg

}  // namespace
}  // namespace boneless::shuffler
