// Triangle adjacency, samples and cut weights for the chapter-7 segmentation.
#include "offline/shuffler/face_graph.h"

#include <cmath>

#include "core/halfedge.h"
#include "core/mesh.h"

namespace boneless::shuffler {

FaceGraph build_face_graph(std::span<const Vec3f> positions, std::span<const Tri> triangles) {
  FaceGraph g;
  const std::size_t n = triangles.size();
  g.face_count = n;
  g.neighbour.assign(3 * n, kInvalidIndex);
  g.edge_length.assign(3 * n, 0.0);
  g.degenerate.assign(n, false);
  g.samples.centroid.resize(n);
  g.samples.normal.resize(n);
  g.samples.area.resize(n);
  BoundingBox box;
  std::vector<Tri> valid;
  std::vector<std::uint32_t> valid_to_face;
  valid.reserve(n);
  for (std::uint32_t f = 0; f < n; ++f) {
    const Tri& t = triangles[f];
    Vec3d a = positions[t[0]].cast<double>(), b = positions[t[1]].cast<double>(), c = positions[t[2]].cast<double>();
    box.extend(positions[t[0]]);
    box.extend(positions[t[1]]);
    box.extend(positions[t[2]]);
    Vec3d cr = (b - a).cross(c - a);
    double len = cr.norm();
    g.samples.centroid[f] = (a + b + c) / 3.0;
    g.samples.normal[f] = len > 0 ? Vec3d(cr / len) : Vec3d::Zero();
    g.samples.area[f] = 0.5 * len;
    for (int k = 0; k < 3; ++k)
      g.edge_length[3 * f + k] = (positions[t[(k + 1) % 3]] - positions[t[k]]).cast<double>().norm();
    bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    g.degenerate[f] = repeated || !(len > 0);
    if (!repeated) {
      valid.push_back(t);
      valid_to_face.push_back(f);
    }
  }
  g.diagonal = box.diagonal();
  HalfedgeMesh he(positions.size(), valid);
  for (std::uint32_t i = 0; i < valid.size(); ++i) {
    std::uint32_t f = valid_to_face[i];
    for (int k = 0; k < 3; ++k) {
      std::uint32_t o = he.opposite(3 * i + k);
      if (o == kInvalidIndex) continue;
      std::uint32_t of = he.face(o);
      if (of != kInvalidIndex) g.neighbour[3 * f + k] = valid_to_face[of];
    }
  }
  return g;
}

std::vector<double> cut_weights(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                const FaceGraph& g) {
  const std::size_t n = g.face_count;
  std::vector<double> ang(3 * n, 0.0);
  double sum = 0;
  std::size_t count = 0;
  for (std::uint32_t f = 0; f < n; ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t h = g.neighbour[3 * f + k];
      if (h == kInvalidIndex) continue;
      const Vec3d& nf = g.samples.normal[f];
      const Vec3d& nh = g.samples.normal[h];
      double cosb = std::clamp(nf.dot(nh), -1.0, 1.0);
      bool concave = (g.samples.centroid[h] - g.samples.centroid[f]).dot(nf) > 1e-12 * g.diagonal;
      double d = (concave ? 1.0 : 0.1) * (1.0 - cosb);
      ang[3 * f + k] = d;
      sum += d;
      ++count;
    }
  double mean = count && sum > 0 ? sum / count : 1.0;
  std::vector<double> w(3 * n, 0.0);
  for (std::size_t e = 0; e < 3 * n; ++e)
    if (g.neighbour[e] != kInvalidIndex) w[e] = g.edge_length[e] * std::exp(-ang[e] / mean);
  (void)positions;
  (void)triangles;
  return w;
}

}  // namespace boneless::shuffler
