// The table of issue 21 (contour fitting, dissertation chapter 8) on the Sumner & Popovic cat and
// lion poses: for each pose, the reference fitted to the pose's side-view contours at 512 px
// with the HMM correspondence, the same with nearest-point matching, and with the HMM from two
// cameras (side and front). Prints one Markdown row per pose and matcher, then the means.
//   contours_table [DATA_DIR] [first_pose last_pose]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "meshio/mesh_io.h"
#include "offline/contours/pose_case.h"

using namespace boneless;
using namespace boneless::contours;

namespace {

std::vector<Vec3d> positions_of(const Mesh& m) {
  std::vector<Vec3d> p;
  for (const Vec3f& v : m.positions) p.push_back(v.cast<double>());
  return p;
}

struct Sum {
  double n = 0, px = 0, within = 0, before = 0, after = 0, seconds = 0, max_seconds = 0;
  void add(const PoseCaseResult& r) {
    n += 1;
    px += r.views[0].distance.mean_px;
    within += r.views[0].correspondence.fraction_within;
    before += r.error_before;
    after += r.error_after;
    seconds += r.seconds;
    max_seconds = std::max(max_seconds, r.seconds);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path data = argc > 1 ? argv[1] : BONELESS_DEFAULT_DATA_DIR;
  const int first = argc > 3 ? std::atoi(argv[2]) : 1, last = argc > 3 ? std::atoi(argv[3]) : 9;
  std::printf("| animal | pose | setup | contour px mean / max | HMM within 2 %% | 3D error before -> after | after / before | rounds | s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string animal : {"cat", "lion"}) {
    const auto dir = data / "poses/sumner" / (animal + "-poses");
    const Mesh ref = read_mesh(dir / (animal + "-reference.obj"));
    const auto rest = positions_of(ref);
    Sum sums[3];
    const char* names[3] = {"HMM, 1 camera", "nearest, 1 camera", "HMM, 2 cameras"};
    for (int k = first; k <= last; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "%s-%02d.obj", animal.c_str(), k);
      const Mesh pose = read_mesh(dir / name);
      for (int setup = 0; setup < 3; ++setup) {
        PoseCaseOptions options;
        if (setup == 2) options.azimuths_deg = {0.0, 90.0};
        FitOptions fit;
        fit.matcher = setup == 1 ? Matcher::kNearest : Matcher::kHmm;
        const PoseCaseResult r = run_pose_case(rest, positions_of(pose), ref.triangles, options, fit);
        sums[setup].add(r);
        std::printf("| %s | %02d | %s | %.2f / %.1f | %.1f %% | %.4f -> %.4f | %.2f | %zu | %.1f |\n", animal.c_str(), k,
                    names[setup], r.views[0].distance.mean_px, r.views[0].distance.max_px,
                    100.0 * r.views[0].correspondence.fraction_within, r.error_before, r.error_after,
                    r.error_after / r.error_before, r.rounds, r.seconds);
        std::fflush(stdout);
      }
    }
    for (int setup = 0; setup < 3; ++setup) {
      const Sum& s = sums[setup];
      if (s.n == 0) continue;
      std::printf("| %s | mean | %s | %.2f | %.1f %% | %.4f -> %.4f | %.2f | | %.1f (max %.1f) |\n", animal.c_str(),
                  names[setup], s.px / s.n, 100.0 * s.within / s.n, s.before / s.n, s.after / s.n, s.after / s.before,
                  s.seconds / s.n, s.max_seconds);
    }
  }
  return 0;
}
