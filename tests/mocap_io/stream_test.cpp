// Marker streams: opening by extension, C3D and BVH streams on generated files, and memory that
// stays flat while streaming a long clip (no allocation per frame after the first frames).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <new>

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include "core/error.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/c3d_stream.h"
#include "mocap_io/c3d_writer.h"
#include "test_util.h"

// Counts every allocation of this test binary.
static std::atomic<std::int64_t> g_allocations{0};
// NOLINTNEXTLINE: replaced global allocation functions (malloc/free pairs)
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace boneless::mocap {
namespace {

void write_long_bvh(const std::filesystem::path& path, int frames) {
  std::ofstream o(path, std::ios::binary);
  o << "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
       " JOINT Spine\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  JOINT Head\n  {\n   OFFSET 0 5 0\n"
       "   CHANNELS 3 Zrotation Xrotation Yrotation\n   End Site\n   {\n    OFFSET 0 2 0\n   }\n  }\n }\n}\nMOTION\n";
  o << "Frames: " << frames << "\nFrame Time: 0.01\n";
  for (int k = 0; k < frames; ++k) o << k * 0.01 << " 90 0 " << (k % 360) << " 1.5 -2 3 4 5 6 7 8\n";
}

TEST(MarkerStreams, OpenByExtension) {
  test_util::TempDir dir;
  C3dWriteSpec s;
  s.labels = {"A", "", "C"};
  s.rate = 250;
  write_c3d(dir / "x.C3D", s, 10, test_util::generated_source(s));
  write_long_bvh(dir / "y.Bvh", 5);
  auto c = open_marker_stream(dir / "x.C3D");
  EXPECT_EQ(c->labels(), (std::vector<std::string>{"A", "point2", "C"}));
  EXPECT_EQ(c->rate(), 250);
  EXPECT_EQ(c->units(), "mm");
  EXPECT_EQ(c->frame_count(), 10);
  const MarkerFrame f = c->read(4);
  EXPECT_DOUBLE_EQ(f.time, 4.0 / 250.0);
  EXPECT_EQ(f.valid[0] != 0, !test_util::invalid_at(4, 0));
  auto b = open_marker_stream(dir / "y.Bvh");
  EXPECT_EQ(b->labels(), (std::vector<std::string>{"Hips", "Spine", "Head"}));
  EXPECT_NEAR(b->rate(), 100.0, 1e-9);
  // Root at (k*0.01, 90, 0) and Spine 10 above it after rotations: position check of frame 3.
  const MarkerFrame g = b->read(3);
  EXPECT_LE((g.positions[0] - Vec3f(0.03f, 90, 0)).norm(), 1e-5);
  EXPECT_THROW(open_marker_stream(dir / "z.txt"), InputError);
  EXPECT_THROW(open_marker_stream(dir / "missing.c3d"), InputError);
  EXPECT_THROW(c->read(10), InputError);
  EXPECT_THROW(b->read(-1), InputError);
}

template <class Stream>
std::int64_t allocations_while_streaming(Stream& s) {
  MarkerFrame f;
  for (std::int64_t k = 0; k < 100; ++k) s.read(k, f);  // warm up: buffers reach their size
  const std::int64_t before = g_allocations.load();
  for (std::int64_t k = 100; k < s.frame_count(); ++k) s.read(k, f);
  for (std::int64_t k = s.frame_count() - 1; k >= 100; k -= 97) s.read(k, f);  // seeks backwards too
  return g_allocations.load() - before;
}

TEST(MarkerStreams, MemoryStaysFlatWhileStreamingALongClip) {
  test_util::TempDir dir;
  C3dWriteSpec s;
  s.storage = C3dStorage::kInteger;
  s.labels = test_util::make_labels(20);
  s.analog_channels = 2;
  s.analog_samples_per_frame = 5;
  write_c3d(dir / "long.c3d", s, 100000, test_util::generated_source(s));
  C3dMarkerStream c(dir / "long.c3d");
  ASSERT_EQ(c.frame_count(), 100000);
  EXPECT_EQ(allocations_while_streaming(c), 0);
  write_long_bvh(dir / "long.bvh", 30000);
  BvhMarkerStream b(dir / "long.bvh");
  b.add_skin_point("Head", Vec3d(1, 0, 0), "ear");
  ASSERT_EQ(b.frame_count(), 30000);
  EXPECT_EQ(allocations_while_streaming(b), 0);
}

}  // namespace
}  // namespace boneless::mocap
