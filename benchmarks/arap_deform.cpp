// CGAL Surface_mesh_deformation (SRE-ARAP off: the classic ARAP energy of Sorkine & Alexa 2007)
// wrapped for the comparisons with the chapter 6 decoder.
#include "benchmarks/arap_deform.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>

#include <stdexcept>

namespace boneless::bench {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using Arap = CGAL::Surface_mesh_deformation<SurfaceMesh>;
}  // namespace

struct ArapDeformer::Impl {
  SurfaceMesh mesh;
  std::vector<VertexIndex> vertices;
  std::vector<std::uint32_t> controls;
  std::unique_ptr<Arap> arap;
};

ArapDeformer::ArapDeformer(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                           std::span<const std::uint32_t> controls)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  for (const Vec3d& p : positions) m.vertices.push_back(m.mesh.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
  std::size_t refused = 0;
  for (const Tri& t : triangles)
    if (m.mesh.add_face(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) == SurfaceMesh::null_face()) ++refused;
  if (refused) throw std::runtime_error("CGAL refused " + std::to_string(refused) + " non-manifold triangles");
  m.controls.assign(controls.begin(), controls.end());
  m.arap = std::make_unique<Arap>(m.mesh);
  for (VertexIndex v : m.mesh.vertices())
    if (!m.mesh.is_isolated(v)) m.arap->insert_roi_vertex(v);  // isolated vertices would make it singular
  for (std::uint32_t c : m.controls) m.arap->insert_control_vertex(m.vertices[c]);
  if (!m.arap->preprocess()) throw std::runtime_error("CGAL ARAP preprocess failed");
}

ArapDeformer::~ArapDeformer() = default;

std::vector<Vec3d> ArapDeformer::deform(std::span<const Vec3f> targets, unsigned iterations) {
  Impl& m = *impl_;
  for (std::size_t k = 0; k < m.controls.size() && k < targets.size(); ++k)
    m.arap->set_target_position(m.vertices[m.controls[k]], Kernel::Point_3(targets[k].x(), targets[k].y(), targets[k].z()));
  m.arap->deform(iterations, 0.0);
  std::vector<Vec3d> out(m.vertices.size());
  for (std::size_t v = 0; v < out.size(); ++v) {
    const auto& p = m.mesh.point(m.vertices[v]);
    out[v] = Vec3d(p.x(), p.y(), p.z());
  }
  return out;
}

}  // namespace boneless::bench
