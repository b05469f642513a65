// PNG, PC2 and video output: round trips, and clean failures on truncated / corrupt input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.h"
#include "runtime/frame_output.h"
#include "runtime/image.h"
#include "runtime/point_cache.h"
#include "runtime/texture.h"
#include "runtime/video_writer.h"

namespace boneless::runtime {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("boneless_rt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::vector<Vec3f>> random_frames(std::size_t frames, std::size_t points, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-10, 10);
  std::vector<std::vector<Vec3f>> out(frames, std::vector<Vec3f>(points));
  for (auto& f : out)
    for (auto& p : f) p = Vec3f(u(rng), u(rng), u(rng));
  return out;
}

TEST(PointCache, RoundTripIsBitExactWithHeader) {
  const fs::path dir = temp_dir("pc2");
  const fs::path path = dir / "anim.pc2";
  const auto frames = random_frames(7, 123, 1);
  {
    Pc2Writer w(path, 123, 5.0f, 1.0f);
    for (const auto& f : frames) w.write_frame(f);
    EXPECT_FALSE(fs::exists(path)) << "nothing at the target before close";
    w.close();
  }
  EXPECT_EQ(fs::file_size(path), 32u + 7u * 123u * 12u);
  const PointCache c = read_pc2(path);
  EXPECT_EQ(c.header.point_count, 123u);
  EXPECT_EQ(c.header.sample_count, 7u);
  EXPECT_EQ(c.header.start_frame, 5.0f);
  EXPECT_EQ(c.header.sample_rate, 1.0f);
  ASSERT_EQ(c.frames.size(), frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (std::size_t i = 0; i < 123; ++i) ASSERT_EQ(c.frames[f][i], frames[f][i]);
  // Fixed layout: magic, then little-endian int32 version 1 and the point count.
  std::ifstream in(path, std::ios::binary);
  char h[20];
  in.read(h, 20);
  EXPECT_EQ(std::string(h, 11), "POINTCACHE2");
  EXPECT_EQ(h[11], '\0');
  EXPECT_EQ(h[12], 1);
  EXPECT_EQ(static_cast<unsigned char>(h[16]), 123);
  fs::remove_all(dir);
}

TEST(PointCache, AbandonedWriterLeavesTargetUntouched) {
  const fs::path dir = temp_dir("pc2_abandon");
  const fs::path path = dir / "anim.pc2";
  { std::ofstream(path) << "old"; }
  {
    Pc2Writer w(path, 3);
    w.write_frame(std::vector<Vec3f>(3, Vec3f::Ones()));
    EXPECT_THROW(w.write_frame(std::vector<Vec3f>(2, Vec3f::Ones())), std::invalid_argument);
  }  // no close()
  std::ifstream in(path);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "temporary removed";
  fs::remove_all(dir);
}

TEST(PointCache, EveryTruncationAndBadHeaderFailsCleanly) {
  const fs::path dir = temp_dir("pc2_bad");
  const fs::path good = dir / "good.pc2";
  {
    Pc2Writer w(good, 4);
    for (const auto& f : random_frames(3, 4, 2)) w.write_frame(f);
    w.close();
  }
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const fs::path bad = dir / "bad.pc2";
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    { std::ofstream(bad, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(n)); }
    EXPECT_THROW(read_pc2(bad), InputError) << "truncated to " << n << " bytes";
  }
  auto corrupt = [&](std::size_t at, char value) {
    std::string b = bytes;
    b[at] = value;
    { std::ofstream(bad, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size())); }
    return bad;
  };
  EXPECT_THROW(read_pc2(corrupt(0, 'X')), InputError);     // magic
  EXPECT_THROW(read_pc2(corrupt(12, 2)), InputError);      // version
  EXPECT_THROW(read_pc2(corrupt(19, '\x80')), InputError);  // negative point count
  EXPECT_THROW(read_pc2(corrupt(28, 9)), InputError);      // more samples than the file holds
  try {
    read_pc2(corrupt(0, 'X'));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.pc2"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Png, RoundTripAndBadFiles) {
  const fs::path dir = temp_dir("png");
  RgbaImage im;
  im.width = 5;
  im.height = 3;
  for (int i = 0; i < 15; ++i) im.pixels.insert(im.pixels.end(), {std::uint8_t(i * 17), std::uint8_t(255 - i), 7, 255});
  write_png(im, dir / "a.png");
  const RgbaImage back = read_image(dir / "a.png");
  EXPECT_EQ(back.width, 5u);
  EXPECT_EQ(back.height, 3u);
  EXPECT_EQ(back.pixels, im.pixels);
  { std::ofstream(dir / "junk.png") << "not a png"; }
  EXPECT_THROW(read_image(dir / "junk.png"), InputError);
  EXPECT_THROW(read_image(dir / "missing.png"), InputError);
  RgbaImage empty;
  EXPECT_THROW(write_png(empty, dir / "b.png"), InputError);
  EXPECT_FALSE(fs::exists(dir / "b.png"));
  fs::remove_all(dir);
}

TEST(Texture, LoadsTheMeshTextureRelativeToTheMeshFile) {
  const fs::path dir = temp_dir("texture");
  RgbaImage im;
  im.width = 2;
  im.height = 1;
  im.pixels = {10, 20, 30, 255, 200, 100, 50, 255};
  fs::create_directories(dir / "tex");
  write_png(im, dir / "tex" / "albedo.png");
  Mesh m;
  m.positions = {Vec3f::Zero(), Vec3f::UnitX(), Vec3f::UnitY()};
  m.triangles = {Tri{0, 1, 2}};
  m.base_color_texture = "tex/albedo.png";
  EXPECT_TRUE(load_base_color_texture(m, dir / "mesh.obj").empty()) << "no UVs: no texture";
  m.uvs = {Vec2f::Zero(), Vec2f::UnitX(), Vec2f::UnitY()};
  EXPECT_EQ(load_base_color_texture(m, dir / "mesh.obj").pixels, im.pixels);
  m.base_color_texture = "tex/missing.png";
  EXPECT_THROW(load_base_color_texture(m, dir / "mesh.obj"), InputError);
  fs::remove_all(dir);
}

TEST(FrameOutput, PatternsAndPngSequence) {
  EXPECT_EQ(expand_frame_pattern("out_%05d.png", 42), "out_00042.png");
  EXPECT_EQ(expand_frame_pattern("f%d_100%%.png", 7), "f7_100%.png");
  EXPECT_THROW(expand_frame_pattern("out.png", 1), InputError);
  EXPECT_THROW(expand_frame_pattern("out_%d_%d.png", 1), InputError);
  EXPECT_THROW(expand_frame_pattern("out_%s.png", 1), InputError);
  const fs::path dir = temp_dir("seq");
  EXPECT_THROW(open_frame_output(dir / "out.png", 4, 4, 30), InputError);
  EXPECT_THROW(open_frame_output(dir / "out.gif", 4, 4, 30), InputError);
  auto out = open_frame_output(dir / "out_%03d.png", 4, 4, 30);
  RgbaImage im;
  im.width = im.height = 4;
  im.pixels.assign(64, 200);
  out->write(3, im);
  out->write(4, im);
  out->close();
  EXPECT_TRUE(fs::exists(dir / "out_003.png"));
  EXPECT_EQ(read_image(dir / "out_004.png").pixels, im.pixels);
  fs::remove_all(dir);
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  ::pclose(p);
  return out;
}

TEST(Video, FfprobeReadsFrameCountAndSize) {
  if (find_ffmpeg().empty()) GTEST_SKIP() << "ffmpeg not installed";
  const fs::path dir = temp_dir("video");
  const fs::path path = dir / "clip.mp4";
  {
    VideoWriter w(path, 96, 64, 24.0);
    RgbaImage frame;
    frame.width = 96;
    frame.height = 64;
    for (int f = 0; f < 12; ++f) {
      frame.pixels.assign(96 * 64 * 4, 0);
      for (std::size_t i = 0; i < frame.pixels.size(); i += 4) frame.pixels[i] = std::uint8_t(f * 20), frame.pixels[i + 3] = 255;
      w.write_frame(frame);
    }
    EXPECT_FALSE(fs::exists(path));
    w.close();
  }
  ASSERT_TRUE(fs::exists(path));
  const std::string probe = run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                "stream=nb_read_frames,width,height,pix_fmt -of default=noprint_wrappers=1 '" +
                                path.string() + "'");
  EXPECT_NE(probe.find("width=96"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=64"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=12"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "no temporaries left";
  fs::remove_all(dir);
}

TEST(Video, ClearErrors) {
  const fs::path dir = temp_dir("video_err");
  EXPECT_THROW(VideoWriter(dir / "a.avi", 64, 64, 30), InputError);
  EXPECT_THROW(VideoWriter(dir / "a.mp4", 63, 64, 30), InputError);
  EXPECT_THROW(VideoWriter(dir / "a.mp4", 64, 64, 0), InputError);
  // ffmpeg missing: the message names the package.
  ::setenv("BONELESS_FFMPEG", "/nonexistent/ffmpeg", 1);
  try {
    VideoWriter w(dir / "a.mp4", 64, 64, 30);
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("apt-get install ffmpeg"), std::string::npos) << e.what();
  }
  ::unsetenv("BONELESS_FFMPEG");
  // Abandoned writer: nothing left behind.
  if (!find_ffmpeg().empty()) {
    {
      VideoWriter w(dir / "b.mp4", 64, 64, 30);
      RgbaImage f;
      f.width = f.height = 64;
      f.pixels.assign(64 * 64 * 4, 128);
      w.write_frame(f);
    }
    EXPECT_TRUE(fs::is_empty(dir));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boneless::runtime
