// `accuracy_arap GLB [--markers K] [--drop F] [--seed S] [--fps N] [--iterations I] [--arap-decoder | --mean-value-decoder] [--json] [-o OUT]`:
// the accuracy harness of `boneless accuracy` (prep/accuracy.h) with CGAL's ARAP as a further
// baseline on the same frames and the same markers: boneless, the linear Laplacian baseline and
// ARAP (whole mesh as region of interest, the valid markers as control vertices, warm-started
// from the previous frame, I iterations per frame) in one run. Built only where CGAL is found
// (benchmarks/arap.cmake). The JSON has "boneless", "laplacian" and "arap" objects with
// mean_error_pct and max_error_pct over all frames.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "benchmarks/arap_deform.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "meshio/gltf_io.h"
#include "eval/accuracy.h"
#include "solver/rig.h"

int main(int argc, char** argv) {
  using namespace boneless;
  CLI::App app{"accuracy harness with CGAL ARAP as a further baseline"};
  std::string file, output;
  eval::AccuracyOptions opt;
  unsigned iterations = 10;
  bool json = false, per_frame = false;
  app.add_option("glb", file, "skinned, animated .glb / .gltf")->required();
  app.add_option("--markers,-k", opt.markers, "markers chosen by the suggester (default 40)");
  app.add_option("--drop", opt.drop_fraction, "fraction of markers lost for the whole run, in [0, 1)");
  app.add_option("--seed", opt.seed, "seed of the dropped subset");
  app.add_option("--fps", opt.fps, "frames sampled per second of animation (default 30)");
  app.add_option("--animation", opt.animation, "glTF animation index (default 0)");
  app.add_option("--iterations", iterations, "ARAP iterations per frame (default 10, warm-started)");
  app.add_option("--relax-sweeps", opt.relax_sweeps, "diagnosis: decoder relaxation sweeps (default: the decoder's)");
  app.add_option("--arap-iterations", opt.arap_iterations, "decoder ARAP iterations at the optimisation level");
  app.add_option("--arap-full-iterations", opt.arap_full_iterations, "decoder ARAP iterations at full resolution");
  app.add_option("--soft-misfit", opt.soft_misfit, "decoder robust-marker misfit, fraction of the diagonal (0: hard)");
  app.add_flag("--arap-decoder", opt.arap, "decode with the ARAP energy (ShapeEnergy::kArap, issue 15; the default)");
  app.add_flag("--mean-value-decoder", opt.mean_value, "decode with eq. 6.3's G (ShapeEnergy::kMeanValue, the default before)");
  app.add_option("--worst", opt.worst, "also report the N worst boneless vertices");
  app.add_flag("--json", json, "print JSON");
  app.add_flag("--per-frame", per_frame, "per-frame errors in the JSON");
  app.add_option("-o,--output", output, "also write the JSON here (atomically)");
  CLI11_PARSE(app, argc, argv);
  try {
    const GltfAsset asset = read_gltf(file);
    opt.extra.name = "arap";
    opt.extra.make = [iterations](const solver::Rig& rig, std::span<const std::uint8_t> valid) -> eval::BaselineSolve {
      std::vector<std::uint32_t> controls;
      std::vector<std::size_t> which;
      for (std::size_t k = 0; k < rig.hierarchy.markers.size(); ++k)
        if (valid[k]) controls.push_back(rig.hierarchy.markers[k]), which.push_back(k);
      auto arap = std::make_shared<bench::ArapDeformer>(rig.welded_positions, rig.welded_triangles, controls);
      return [arap, which, iterations](std::span<const Vec3f> targets) {
        std::vector<Vec3f> t;
        for (std::size_t k : which) t.push_back(targets[k]);
        return arap->deform(t, iterations);
      };
    };
    const eval::AccuracyReport r = eval::run_accuracy(asset, opt, file);
    const std::string text = eval::accuracy_json(r, per_frame);
    if (!output.empty()) write_file_atomically(output, text);
    std::cout << (json ? text : eval::accuracy_text(r));
    return 0;
  } catch (const InputError& e) {
    std::cerr << "accuracy_arap: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "accuracy_arap: " << e.what() << "\n";
    return 1;
  }
}
