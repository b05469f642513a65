// Bad input to the cross-parameterization: each case is one InputError naming what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "offline/crossparam/crossparam.h"
#include "tests/offline/crossparam/test_meshes.h"

namespace boneless::crossparam {
namespace {

std::string error_of(const Mesh& a, const Mesh& b, const std::vector<FeaturePair>& pairs) {
  try {
    validate_input(a, b, pairs, {"a.obj", "b.obj"});
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.what();
  }
  return "";
}

Mesh torus(int n = 16, int m = 8) {
  Mesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const float u = 2 * float(M_PI) * i / n, v = 2 * float(M_PI) * j / m;
      t.positions.push_back({(2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v)});
    }
  const auto id = [&](int i, int j) { return std::uint32_t(((i + n) % n) * m + (j + m) % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

class InputCheckTest : public ::testing::Test {
 protected:
  Mesh a_ = test::deformed_sphere_a(), b_ = test::deformed_sphere_b();
  std::vector<FeaturePair> pairs_ = test::icosahedron_pairs(6);
};

TEST_F(InputCheckTest, GoodInputPasses) { EXPECT_EQ(error_of(a_, b_, pairs_), ""); }

TEST_F(InputCheckTest, OpenMesh) {
  a_.triangles.pop_back();
  const std::string e = error_of(a_, b_, pairs_);
  EXPECT_NE(e.find("a.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("not closed"), std::string::npos) << e;
  EXPECT_NE(e.find("vertex"), std::string::npos) << e;
}

TEST_F(InputCheckTest, NonManifoldMesh) {
  // A second sphere glued to B at one vertex: that vertex has two fans.
  Mesh extra = make_icosphere(1);
  const std::uint32_t base = std::uint32_t(b_.vertex_count());
  for (std::size_t k = 1; k < extra.vertex_count(); ++k) b_.positions.push_back(extra.positions[k] + Vec3f(3, 0, 0));
  for (Tri t : extra.triangles) {
    for (auto& v : t) v = v == 0 ? 1 : base + v - 1;  // extra's vertex 0 is B's vertex 1
    b_.triangles.push_back(t);
  }
  const std::string e = error_of(a_, b_, pairs_);
  EXPECT_NE(e.find("b.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("not manifold"), std::string::npos) << e;
}

TEST_F(InputCheckTest, GenusOne) {
  const std::string e = error_of(a_, torus(), pairs_);
  EXPECT_NE(e.find("not genus 0"), std::string::npos) << e;
  EXPECT_NE(e.find("genus 1"), std::string::npos) << e;
}

TEST_F(InputCheckTest, FeatureOutOfRange) {
  pairs_[2].b = std::uint32_t(b_.vertex_count());
  const std::string e = error_of(a_, b_, pairs_);
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("feature 2"), std::string::npos) << e;
}

TEST_F(InputCheckTest, DuplicateFeature) {
  pairs_[4].a = pairs_[1].a;
  const std::string e = error_of(a_, b_, pairs_);
  EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
  EXPECT_NE(e.find("feature 4"), std::string::npos) << e;
}

TEST_F(InputCheckTest, TooFewPairs) {
  pairs_.resize(3);
  EXPECT_NE(error_of(a_, b_, pairs_).find("at least 4"), std::string::npos);
}

TEST_F(InputCheckTest, CrossParameterizeValidatesFirst) {
  pairs_.resize(2);
  EXPECT_THROW(cross_parameterize(a_, b_, pairs_, {}, {"a", "b"}), InputError);
}

// Feature files: malformed JSON, a bad pair, .vts files of different lengths, a bad id line.
TEST(FeatureFiles, ReadAndReject) {
  const auto dir = std::filesystem::temp_directory_path() / ("crossparam_features_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const char* name, const char* text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const auto good = read_features_json(write("good.json", "{\"pairs\": [[1, 2], [3, 4]]}"));
  ASSERT_EQ(good.size(), 2u);
  EXPECT_EQ(good[1].a, 3u);
  EXPECT_EQ(good[1].b, 4u);
  EXPECT_THROW(read_features_json(write("bad.json", "{\"pairs\": [[1, 2], [3")), InputError);
  EXPECT_THROW(read_features_json(write("neg.json", "{\"pairs\": [[1, -2]]}")), InputError);
  EXPECT_THROW(read_features_json(write("shape.json", "{\"points\": []}")), InputError);
  const auto a = write("a.vts", "5 0.1 0.2 0.3\n7 0 0 0\n");
  const auto b = write("b.vts", "9\n11\n");
  const auto pairs = read_features_vts(a, b);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].a, 5u);
  EXPECT_EQ(pairs[1].b, 11u);
  EXPECT_EQ(read_features_vts(a, b, 1)[0].a, 4u);
  EXPECT_THROW(read_features_vts(a, write("c.vts", "9\n")), InputError);
  try {
    read_features_vts(a, write("d.vts", "9\nx7\n"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boneless::crossparam
