// Every truncation and a set of byte corruptions of small OBJ / PLY / OFF / glTF files either
// fail with an InputError that names the file and where (line or byte), or give a valid mesh
// where the damaged file is itself valid. Never a crash, hang or silent partial mesh.
//
// What "valid where the damaged file is itself valid" means per format:
//  - OBJ has no declared counts: a file cut at a line end is a smaller valid OBJ, so a cut
//    may load, but the result must pass validate_mesh.
//  - ASCII PLY / OFF declare their counts: a cut must fail, except inside the file's last
//    number ("... 3 0 1 23" cut to "... 3 0 1 2" is a valid file); then the counts match.
//  - Binary PLY / OFF and GLB: every cut fails.
//  - .gltf (JSON): every cut fails except one that only removes trailing whitespace.
// Corruptions (one byte replaced) may load when the result is a valid file (a digit changed);
// they must never give an error without a location or anything but InputError.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "meshio/mesh_io.h"
#include "meshio/obj_io.h"
#include "meshio/off_io.h"
#include "meshio/ply_io.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;

enum class Kind { kObj, kCountedText, kBinary, kGltfText };

struct Sample {
  std::string name;
  std::string bytes;
  Kind kind;
};

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& p, std::string_view b) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(b.data(), std::streamsize(b.size()));
}

Mesh small_mesh() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {4, 3, 2}, {1, 2, 3}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}, {0.25f, 0.125f}};
  m.normals = vertex_normals(m.positions, m.triangles);
  return m;
}

template <class T>
std::string be(T v) {
  std::string s(reinterpret_cast<const char*>(&v), sizeof v);
  std::reverse(s.begin(), s.end());
  return s;
}

class Corruption : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boneless_corrupt_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const Mesh m = small_mesh();
    for (const char* ext : {".ply", ".glb", ".gltf"}) {
      write_mesh(m, dir_ / (std::string("w") + ext));
    }
    samples_.push_back({"quads.obj",
                        "# test\nmtllib none.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"
                        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                        "g base\nf 1/1/1 2/2/1 3/3/1 4/4/1\ng roof\nf 1/1 2/2 5/3\nf -4//1 -3//1 -1//1\nf 3 4 5\n",
                        Kind::kObj});
    samples_.push_back({"ascii.ply",
                        "ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\n"
                        "property float z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
                        "element other 1\nproperty list uchar float values\nend_header\n"
                        "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1.5 0 4\n3 0 1 2\n4 0 1 2 3\n2 0.5 0.25\n",
                        Kind::kCountedText});
    samples_.push_back({"le.ply", read_bytes(dir_ / "w.ply"), Kind::kBinary});
    {
      std::string b = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty double x\nproperty short y\n"
                      "property float z\nelement face 1\nproperty list ushort uint vertex_indices\nend_header\n";
      for (int v = 0; v < 4; ++v) b += be(double(v)) + be(std::int16_t(v % 2)) + be(1.0f);
      b += be(std::uint16_t(4)) + be(0u) + be(1u) + be(3u) + be(2u);
      samples_.push_back({"be.ply", b, Kind::kBinary});
    }
    samples_.push_back({"ngon.off", "OFF\n# c\n6 2 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n6 0 1 2 3 4 5\n3 0 1 3\n",
                        Kind::kCountedText});
    samples_.push_back({"colour.off", "COFF\n3 1 3\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n",
                        Kind::kCountedText});
    {
      std::string b = "OFF BINARY\n";
      auto i32 = [](std::int32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
      auto f32 = [](float v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
      b += i32(4) + i32(2) + i32(0);
      for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) b += f32(f);
      b += i32(3) + i32(0) + i32(1) + i32(2) + i32(3) + i32(0) + i32(2) + i32(3);
      samples_.push_back({"bin.off", b, Kind::kBinary});
    }
    samples_.push_back({"w.glb", read_bytes(dir_ / "w.glb"), Kind::kBinary});
    samples_.push_back({"w.gltf", read_bytes(dir_ / "w.gltf"), Kind::kGltfText});
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Parses `bytes` as file `name` with the reader behind read_mesh (from memory: thousands
  // of variants are tried and writing files is slow on some disks). Returns true when it
  // loaded; on InputError checks the message; any other exception fails the test.
  bool load(const std::string& name, std::string_view bytes, Mesh* out, std::string* error) {
    const fs::path p = dir_ / ("t_" + name);
    const std::string ext = p.extension().string();
    try {
      Mesh m = ext == ".obj"   ? parse_obj(bytes, p.string(), {})
               : ext == ".ply" ? parse_ply(bytes, p.string())
               : ext == ".off" ? parse_off(bytes, p.string())
                               : parse_gltf(bytes, p.string(), dir_, ext == ".glb").mesh;
      validate_mesh(m, p.string());
      if (out) *out = std::move(m);
      return true;
    } catch (const InputError& e) {
      if (error) *error = e.what();
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      const bool gltf = name.find(".gl") != std::string::npos;
      if (gltf) {
        EXPECT_FALSE(e.where().empty()) << e.what();
      } else {
        EXPECT_TRUE(e.where().rfind("line ", 0) == 0 || e.where().rfind("byte ", 0) == 0) << e.what();
      }
      return false;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": not an InputError: " << e.what();
      return false;
    }
  }

  fs::path dir_;
  std::vector<Sample> samples_;
};

bool only_whitespace(std::string_view s) {
  return s.find_first_not_of(" \t\r\n") == std::string_view::npos;
}

// True when `rest` (what a cut removed) is the tail of the file's last number plus whitespace.
bool inside_last_number(std::string_view rest) {
  std::size_t i = 0;
  while (i < rest.size() && std::string_view("0123456789.eE+-").find(rest[i]) != std::string_view::npos) ++i;
  return i > 0 && only_whitespace(rest.substr(i));
}

TEST_F(Corruption, SamplesAreValid) {
  for (const Sample& s : samples_) {
    Mesh m;
    std::string err;
    ASSERT_TRUE(load(s.name, s.bytes, &m, &err)) << s.name << ": " << err;
    EXPECT_GT(m.triangle_count(), 0u) << s.name;
    // The in-memory parse is what read_mesh does with the file.
    write_bytes(dir_ / s.name, s.bytes);
    EXPECT_EQ(read_mesh(dir_ / s.name).triangles, m.triangles) << s.name;
  }
}

TEST_F(Corruption, EveryTruncationFailsCleanly) {
  for (const Sample& s : samples_) {
    SCOPED_TRACE(s.name);
    Mesh full;
    ASSERT_TRUE(load(s.name, s.bytes, &full, nullptr));
    const std::size_t n = s.bytes.size();
    const std::size_t step = n < 2048 ? 1 : n / 1024;
    std::size_t loaded = 0;
    for (std::size_t len = 0; len < n; len += step) {
      Mesh m;
      std::string err;
      const std::string_view cut = std::string_view(s.bytes).substr(0, len);
      const std::string_view rest = std::string_view(s.bytes).substr(len);
      if (!load(s.name, cut, &m, &err)) continue;
      ++loaded;
      switch (s.kind) {
        case Kind::kObj:
          EXPECT_LE(m.triangle_count(), full.triangle_count()) << "cut at " << len;
          break;
        case Kind::kCountedText:
          EXPECT_TRUE(only_whitespace(rest) || inside_last_number(rest)) << "cut at " << len << " loaded";
          EXPECT_EQ(m.vertex_count(), full.vertex_count());
          EXPECT_EQ(m.triangle_count(), full.triangle_count());
          break;
        case Kind::kBinary:
          ADD_FAILURE() << "cut at " << len << " of " << n << " bytes loaded";
          break;
        case Kind::kGltfText:
          EXPECT_TRUE(only_whitespace(rest)) << "cut at " << len << " loaded";
          break;
      }
    }
    if (s.kind == Kind::kObj) {
      EXPECT_GT(loaded, 0u);  // line-boundary cuts are valid OBJ files
    }
  }
}

TEST_F(Corruption, ByteReplacementsNeverCrash) {
  const char replacements[] = {'\0', '\xff', ' ', '\n', '-', '9', 'e', '#', '/', '\x80'};
  for (const Sample& s : samples_) {
    SCOPED_TRACE(s.name);
    const std::size_t n = s.bytes.size();
    const std::size_t step = n < 2048 ? 1 : n / 1024;
    std::size_t failed = 0, tried = 0;
    for (std::size_t i = 0; i < n; i += step)
      for (char r : replacements) {
        if (s.bytes[i] == r) continue;
        std::string b = s.bytes;
        b[i] = r;
        ++tried;
        failed += !load(s.name, b, nullptr, nullptr);
      }
    EXPECT_GT(failed, 0u);
    EXPECT_GT(tried, failed);
  }
}

TEST_F(Corruption, HugeDeclaredCountsFailFast) {
  const std::pair<const char*, std::string> files[] = {
      {"huge.off", "OFF\n4000000000 4000000000 0\n0 0 0\n"},
      {"huge2.off", "OFF\n3 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"huge.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n0 0 0\n"},
      {"huge.obj", "v 0 0 0\nf 1 1 99999999999\n"},
  };
  for (const auto& [name, bytes] : files) {
    std::string err;
    EXPECT_FALSE(load(name, std::string_view(bytes.data(), bytes.size()), nullptr, &err)) << name;
    EXPECT_TRUE(err.find("fit") != std::string::npos || err.find("ends") != std::string::npos ||
                err.find("precede") != std::string::npos)
        << err;
  }
  // A binary face list claiming 2^31 corners in a file of a few bytes.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n";
  bin += std::string(12, '\0') + std::string("\xff\xff\xff\x7f", 4);
  std::string err;
  EXPECT_FALSE(load("huge3.ply", bin, nullptr, &err));
  EXPECT_NE(err.find("byte "), std::string::npos) << err;
}

TEST_F(Corruption, GltfAccessorAndContainerDefects) {
  const Sample* glb = nullptr;
  const Sample* gltf = nullptr;
  for (const Sample& s : samples_) {
    if (s.name == "w.glb") glb = &s;
    if (s.name == "w.gltf") gltf = &s;
  }
  ASSERT_TRUE(glb && gltf);
  std::string err;
  {  // an accessor larger than its buffer view
    std::string t = gltf->bytes;
    const std::size_t at = t.find("\"count\": 5");
    ASSERT_NE(at, std::string::npos);
    t.replace(at, 10, "\"count\": 5000000");
    EXPECT_FALSE(load("acc.gltf", t, nullptr, &err));
    EXPECT_NE(err.find("accessor 0"), std::string::npos) << err;
    EXPECT_NE(err.find("do not fit"), std::string::npos) << err;
  }
  {  // a GLB whose header length disagrees with the file
    std::string b = glb->bytes;
    b[8] = char(b[8] + 4);
    EXPECT_FALSE(load("len.glb", b, nullptr, &err));
    EXPECT_NE(err.find("byte 8"), std::string::npos) << err;
  }
  {  // an index past the vertex count (the last uint32 of the BIN chunk)
    std::string b = glb->bytes;
    b[b.size() - 2] = '\x7f';
    EXPECT_FALSE(load("idx.glb", b, nullptr, &err));
    EXPECT_NE(err.find("primitive 0"), std::string::npos) << err;
  }
  {  // broken JSON syntax is located
    std::string t = gltf->bytes;
    t[t.find('{', 1)] = '%';
    EXPECT_FALSE(load("syntax.gltf", t, nullptr, &err));
    EXPECT_NE(err.find("line "), std::string::npos) << err;
  }
}

}  // namespace
}  // namespace boneless
