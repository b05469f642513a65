// `boneless bench` on shared data (label `real`): MakeHuman's body mapped onto CMU 85_02, baked
// and benched at 1 and 2 threads with the ARAP baseline, as BENCHMARKS.md's figures are made.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include "support/test_data.h"

namespace boneless {
namespace {

using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;

// MakeHuman's body on CMU 85_02, 1 and 2 threads with the ARAP baseline, a few frames: every
// frame is counted in every configuration and the baseline says which ARAP it is.
TEST(BenchCliReal, MakeHumanOn85_02WithArap) {
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  const auto dir = std::filesystem::temp_directory_path() / ("boneless_bench_real_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string mesh = test::data_file("human/makehuman_base.obj").string();
  const std::string clip = test::data_file("c3d/cmu/85_02.c3d").string();
  const auto map = dir / "mh.json", rig = dir / "mh.rig", json = dir / "mh_bench.json";
  auto m = run_command(kExe + " map " + quote(mesh) + " " + quote(clip) + " -o " + quote(map));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  auto b = run_command(kExe + " bake " + quote(mesh) + " --markers " + quote(map) + " -o " + quote(rig));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  auto r = run_command(kExe + " bench " + quote(rig) + " " + quote(clip) +
                       " --frames 300:330 --threads 1,2 --baseline arap --warmup 3 -o " + quote(json));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(json));
  EXPECT_EQ(j["frames"]["count"], 30);
  ASSERT_EQ(j["configs"].size(), 3u);
  EXPECT_EQ(j["configs"][2]["method"], "arap");
  EXPECT_NE(j["baseline"]["implementation"].get<std::string>().find("not CGAL"), std::string::npos);
  for (const auto& c : j["configs"]) {
    EXPECT_EQ(c["per_frame"]["folds"].size(), 30u);
    EXPECT_GE(c["decode_ms"]["p99"].get<double>(), c["decode_ms"]["p95"].get<double>());
    EXPECT_GE(c["shape"]["max_stretch"].get<double>(), 1.0);
  }
  EXPECT_GT(j["mesh"]["vertices"].get<int>(), 10000);
  std::printf("85_02 frames 300:330 on MakeHuman: boneless median %.2f ms (1 thread), %.2f ms (2); folds max %d / arap %d\n",
              j["configs"][0]["decode_ms"]["median"].get<double>(), j["configs"][1]["decode_ms"]["median"].get<double>(),
              j["configs"][0]["shape"]["max_folds"].get<int>(), j["configs"][2]["shape"]["max_folds"].get<int>());
}

}  // namespace
}  // namespace boneless
