// `boneless contours MESH --camera CAM.json -o C.json [--png P.png]`: the visible silhouette
// contours of a mesh seen from a camera (dissertation chapter 8 traces them over an image; with a
// reference model they come from here), each point the projection of a mesh vertex, which the
// file keeps in "vertices" (file vertex ids) so benchmarks know the truth.
#include <cstdio>

#include "cli/command.h"
#include "core/error.h"
#include "core/halfedge.h"
#include "core/mesh.h"
#include "meshio/mesh_io.h"
#include "offline/contours/overlay.h"
#include "offline/contours/silhouette.h"

namespace boneless::cli {
namespace {

struct ContoursArgs {
  std::string mesh, camera, output, png;
  std::size_t min_points = 3;
};

int run_contours(const ContoursArgs& a) {
  const contours::Camera camera = contours::read_camera(a.camera);
  const Mesh mesh = read_mesh(a.mesh);
  const WeldedMesh welded = weld(mesh);
  std::vector<Vec3d> positions(welded.positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) positions[i] = welded.positions[i].cast<double>();
  const HalfedgeMesh halfedges(positions.size(), welded.triangles);
  contours::SilhouetteOptions options;
  options.min_chain_vertices = std::max<std::size_t>(3, a.min_points);
  const contours::ContourSet set = contours::silhouette_contours(positions, welded.triangles, halfedges, camera,
                                                                 options, welded.map.welded_to_file);
  std::size_t points = 0;
  for (const auto& contour : set.contours) points += contour.points.size();
  if (set.contours.empty()) throw InputError(a.mesh, "", "the camera sees nothing of the mesh");
  contours::write_contours(a.output, set);
  if (!a.png.empty()) contours::write_overlay_png(positions, welded.triangles, set, {}, a.png);
  std::printf("%s: %zu contours, %zu points\n", a.output.c_str(), set.contours.size(), points);
  return kExitOk;
}

Registration reg{{"contours", "the visible silhouette contours of a mesh seen from a camera", [](CLI::App& sub) {
                    auto a = std::make_shared<ContoursArgs>();
                    sub.add_option("mesh", a->mesh, "mesh (.obj .ply .off .gltf .glb)")->required();
                    sub.add_option("--camera", a->camera,
                                   "camera JSON {\"width\", \"height\", \"fov_y_deg\", \"eye\", \"target\", \"up\"}")
                        ->required();
                    sub.add_option("-o,--output", a->output, "contours JSON")->required();
                    sub.add_option("--png", a->png, "picture: the mesh, its silhouette and the contours");
                    sub.add_option("--min-points", a->min_points, "drop contours with fewer points (3)");
                    return std::function<int()>([a] { return run_contours(*a); });
                  }}};

}  // namespace
}  // namespace boneless::cli
