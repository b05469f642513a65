// Issue 20's harness: segments every staged Princeton Segmentation Benchmark mesh (Human 1-20,
// Hand 181-200, Fourleg 381-392) with ours (chapter 7, boneless::shuffler) and with CGAL's
// shape-diameter-function segmentation (Surface_mesh_segmentation, default parameters:
// 5 clusters, smoothing 0.26) in the same run, writes both as .seg, and scores each against
// every human segmentation: Rand Index error (mean over the humans, Chen et al. 2009) and cut
// discrepancy, per mesh and per category.
//   shuffler_psb [--out DIR] [--ids 1,2,181] [--no-cgal] [--dmax D]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/mesh_segmentation.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/thread_pool.h"
#include "meshio/mesh_io.h"
#include "offline/shuffler/seg_file.h"
#include "offline/shuffler/seg_scores.h"
#include "offline/shuffler/segment.h"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using namespace boneless;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CGAL's SDF segmentation; labels per face in the mesh's face order.
std::vector<std::uint32_t> cgal_sdf(const Mesh& m) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vs;
  for (const Vec3f& p : m.positions) vs.push_back(sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
  std::vector<SurfaceMesh::Face_index> fs;
  for (const Tri& t : m.triangles) fs.push_back(sm.add_face(vs[t[0]], vs[t[1]], vs[t[2]]));
  auto sdf = sm.add_property_map<SurfaceMesh::Face_index, double>("f:sdf").first;
  CGAL::sdf_values(sm, sdf);
  auto seg = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:seg").first;
  CGAL::segmentation_from_sdf_values(sm, sdf, seg);
  std::vector<std::uint32_t> labels(m.triangles.size(), 0);
  for (std::size_t f = 0; f < fs.size(); ++f)
    if (fs[f] != SurfaceMesh::null_face()) labels[f] = static_cast<std::uint32_t>(seg[fs[f]]);
  return labels;
}

const char* category(int id) { return id <= 20 ? "Human" : id >= 381 ? "Fourleg" : "Hand"; }

struct Sum {
  double ri = 0, cd = 0, parts = 0, secs = 0;
  int n = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"PSB segmentation scores: ours against CGAL's SDF segmentation"};
  std::string out = "shuffler_psb_out", ids_text;
  bool no_cgal = false;
  double dmax = shuffler::SegmentOptions{}.dmax;
  app.add_option("--out", out, "folder for <id>.ours.seg and <id>.sdf.seg");
  app.add_option("--ids", ids_text, "comma-separated mesh ids (default: every staged mesh)");
  app.add_flag("--no-cgal", no_cgal, "ours only");
  app.add_option("--dmax", dmax, "our D_max");
  CLI11_PARSE(app, argc, argv);
  const std::filesystem::path root = std::filesystem::path(BONELESS_DEFAULT_DATA_DIR) / "seg/psb";
  std::vector<int> ids;
  if (!ids_text.empty()) {
    std::stringstream ss(ids_text);
    for (std::string s; std::getline(ss, s, ',');) ids.push_back(std::stoi(s));
  } else {
    for (int i = 1; i <= 400; ++i)
      if (std::filesystem::exists(root / "off" / (std::to_string(i) + ".off"))) ids.push_back(i);
  }
  std::filesystem::create_directories(out);
  ThreadPool pool(2);
  std::map<std::string, Sum> ours_sum, sdf_sum;
  std::printf("| mesh | category | faces | humans | ours parts | ours RI err | ours CD | ours s | SDF parts | SDF RI err | SDF CD | SDF s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int id : ids) {
    const std::string name = std::to_string(id);
    Mesh m = read_mesh(root / "off" / (name + ".off"));
    std::vector<std::vector<std::uint32_t>> humans;
    for (int k = 0;; ++k) {
      auto p = root / "seg" / name / (name + "_" + std::to_string(k) + ".seg");
      if (!std::filesystem::exists(p)) break;
      humans.push_back(shuffler::read_seg(p, m.triangles.size()));
    }
    shuffler::SegmentOptions opt;
    opt.dmax = dmax;
    opt.pool = &pool;
    auto t0 = std::chrono::steady_clock::now();
    shuffler::Segmentation s = shuffler::segment(m.positions, m.triangles, opt);
    double ours_secs = seconds_since(t0);
    shuffler::write_seg(std::filesystem::path(out) / (name + ".ours.seg"), s.labels);
    auto so = shuffler::score_against(m.positions, m.triangles, s.labels, humans);
    Sum& os = ours_sum[category(id)];
    os.ri += so.rand_index_error, os.cd += so.cut_discrepancy, os.parts += s.part_count, os.secs += ours_secs, ++os.n;
    std::printf("| %d | %s | %zu | %zu | %zu | %.3f | %.3f | %.2f |", id, category(id), m.triangles.size(), humans.size(),
                s.part_count, so.rand_index_error, so.cut_discrepancy, ours_secs);
    if (!no_cgal) {
      t0 = std::chrono::steady_clock::now();
      std::vector<std::uint32_t> sdf = cgal_sdf(m);
      double sdf_secs = seconds_since(t0);
      shuffler::write_seg(std::filesystem::path(out) / (name + ".sdf.seg"), sdf);
      auto sc = shuffler::score_against(m.positions, m.triangles, sdf, humans);
      std::size_t parts = 0;
      for (auto l : sdf) parts = std::max<std::size_t>(parts, l + 1);
      Sum& ss = sdf_sum[category(id)];
      ss.ri += sc.rand_index_error, ss.cd += sc.cut_discrepancy, ss.parts += parts, ss.secs += sdf_secs, ++ss.n;
      std::printf(" %zu | %.3f | %.3f | %.2f |\n", parts, sc.rand_index_error, sc.cut_discrepancy, sdf_secs);
    } else {
      std::printf(" - | - | - | - |\n");
    }
    std::fflush(stdout);
  }
  std::printf("\n| category | meshes | ours mean RI err | ours mean CD | ours parts | ours s | SDF mean RI err | SDF mean CD | SDF parts | SDF s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (auto& [cat, o] : ours_sum) {
    std::printf("| %s | %d | %.3f | %.3f | %.1f | %.2f |", cat.c_str(), o.n, o.ri / o.n, o.cd / o.n, o.parts / o.n,
                o.secs / o.n);
    auto it = sdf_sum.find(cat);
    if (it != sdf_sum.end() && it->second.n)
      std::printf(" %.3f | %.3f | %.1f | %.2f |\n", it->second.ri / it->second.n, it->second.cd / it->second.n,
                  it->second.parts / it->second.n, it->second.secs / it->second.n);
    else
      std::printf(" - | - | - | - |\n");
  }
  return 0;
}
