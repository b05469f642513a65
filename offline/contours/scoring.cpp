// Benchmark scores of contour fitting (issue 21, "What it must show"): 3D vertex error after a
// similarity alignment (Umeyama 1991, least-squares rotation, scale and translation) and the
// accuracy of contour correspondences against the truth pose.
#include "offline/contours/scoring.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>

#include "core/error.h"

namespace boneless::contours {
namespace {

double diagonal_of(std::span<const Vec3d> p) {
  BoundingBox box;
  for (const Vec3d& v : p) box.extend(v.cast<float>());
  return std::max(1e-30, double(box.diagonal()));
}

}  // namespace

double aligned_vertex_error(std::span<const Vec3d> a, std::span<const Vec3d> b) {
  BONELESS_ASSERT(a.size() == b.size() && !a.empty(), "aligned_vertex_error needs matching, non-empty sets");
  const double n = double(a.size());
  Vec3d ma = Vec3d::Zero(), mb = Vec3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  Mat3d cov = Mat3d::Zero();
  double var_a = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    cov += (b[i] - mb) * (a[i] - ma).transpose();
    var_a += (a[i] - ma).squaredNorm();
  }
  cov /= n;
  var_a /= n;
  Eigen::JacobiSVD<Mat3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3d s = Mat3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2, 2) = -1;
  const Mat3d r = svd.matrixU() * s * svd.matrixV().transpose();
  const double scale = var_a > 0 ? (svd.singularValues().asDiagonal() * s).trace() / var_a : 1.0;
  const Vec3d t = mb - scale * r * ma;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (scale * r * a[i] + t - b[i]).norm();
  return sum / n / diagonal_of(b);
}

CorrespondenceScore score_correspondence(const ContourSet& set, const std::vector<std::vector<ContourSample>>& samples,
                                         const std::vector<std::vector<std::uint32_t>>& matches,
                                         std::span<const Vec3d> truth, double tolerance_fraction) {
  CorrespondenceScore score;
  const double diag = diagonal_of(truth);
  double sum = 0.0;
  for (std::size_t c = 0; c < samples.size(); ++c) {
    const Contour& contour = set.contours[c];
    if (contour.vertices.empty()) continue;
    for (std::size_t k = 0; k < samples[c].size(); ++k) {
      const ContourSample& s = samples[c][k];
      const std::int64_t va = contour.vertices[s.segment];
      const std::int64_t vb = contour.vertices[(s.segment + 1) % contour.vertices.size()];
      if (va < 0 || vb < 0 || std::size_t(va) >= truth.size() || std::size_t(vb) >= truth.size()) continue;
      ++score.points;
      const std::uint32_t m = matches[c][k];
      if (m == kInvalidIndex) continue;
      ++score.matched;
      const Vec3d p = (1.0 - s.t) * truth[std::size_t(va)] + s.t * truth[std::size_t(vb)];
      const double e = (truth[m] - p).norm() / diag;
      sum += e;
      if (e <= tolerance_fraction) ++score.within;
    }
  }
  score.fraction_within = score.points ? double(score.within) / double(score.points) : 0.0;
  score.mean_error = score.matched ? sum / double(score.matched) : 0.0;
  return score;
}

}  // namespace boneless::contours
