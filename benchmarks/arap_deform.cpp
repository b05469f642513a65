// CGAL Surface_mesh_deformation wrapped for the comparisons with the chapter 6 decoder: the
// classic ARAP energy of Sorkine & Alexa 2007 (spokes and rims) or SRE-ARAP (Levi & Gotsman 2015).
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
using SreArap = CGAL::Surface_mesh_deformation<SurfaceMesh, CGAL::Default, CGAL::Default, CGAL::SRE_ARAP>;

template <class D>
void set_up(D& d, SurfaceMesh& mesh, const std::vector<VertexIndex>& vertices, const std::vector<std::uint32_t>& controls) {
  for (VertexIndex v : mesh.vertices())
    if (!mesh.is_isolated(v)) d.insert_roi_vertex(v);  // isolated vertices would make it singular
  for (std::uint32_t c : controls) d.insert_control_vertex(vertices[c]);
  if (!d.preprocess()) throw std::runtime_error("CGAL ARAP preprocess failed");
}

template <class D>
void run(D& d, const std::vector<VertexIndex>& vertices, const std::vector<std::uint32_t>& controls,
         std::span<const Vec3f> targets, unsigned iterations) {
  for (std::size_t k = 0; k < controls.size() && k < targets.size(); ++k)
    d.set_target_position(vertices[controls[k]], Kernel::Point_3(targets[k].x(), targets[k].y(), targets[k].z()));
  d.deform(iterations, 0.0);
}
}  // namespace

struct ArapDeformer::Impl {
  SurfaceMesh mesh;
  std::vector<VertexIndex> vertices;
  std::vector<std::uint32_t> controls;
  std::unique_ptr<Arap> arap;
  std::unique_ptr<SreArap> sre;
};

ArapDeformer::ArapDeformer(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                           std::span<const std::uint32_t> controls, ArapVariant variant, double sre_alpha)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  for (const Vec3d& p : positions) m.vertices.push_back(m.mesh.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
  std::size_t refused = 0;
  for (const Tri& t : triangles)
    if (m.mesh.add_face(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) == SurfaceMesh::null_face()) ++refused;
  if (refused) throw std::runtime_error("CGAL refused " + std::to_string(refused) + " non-manifold triangles");
  m.controls.assign(controls.begin(), controls.end());
  if (variant == ArapVariant::kSre) {
    m.sre = std::make_unique<SreArap>(m.mesh);
    m.sre->set_sre_arap_alpha(sre_alpha);
    set_up(*m.sre, m.mesh, m.vertices, m.controls);
  } else {
    m.arap = std::make_unique<Arap>(m.mesh);
    set_up(*m.arap, m.mesh, m.vertices, m.controls);
  }
}

ArapDeformer::~ArapDeformer() = default;

std::vector<Vec3d> ArapDeformer::deform(std::span<const Vec3f> targets, unsigned iterations) {
  Impl& m = *impl_;
  if (m.sre)
    run(*m.sre, m.vertices, m.controls, targets, iterations);
  else
    run(*m.arap, m.vertices, m.controls, targets, iterations);
  std::vector<Vec3d> out(m.vertices.size());
  for (std::size_t v = 0; v < out.size(); ++v) {
    const auto& p = m.mesh.point(m.vertices[v]);
    out[v] = Vec3d(p.x(), p.y(), p.z());
  }
  return out;
}

}  // namespace boneless::bench
