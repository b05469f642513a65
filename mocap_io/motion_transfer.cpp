// Deformation transfer of a marker cloud (see motion_transfer.h): R. W. Sumner and J. Popovic,
// "Deformation transfer for triangle meshes", SIGGRAPH 2004, on the markers' rigidity graph, with
// the rotation fit of O. Sorkine and M. Alexa, "As-rigid-as-possible surface modeling", SGP 2007
// (their eq. 5-6: a weighted Kabsch fit per vertex, then one linear solve). It retargets the
// subject's motion before the solver of dissertation chapter 6 pins the marker vertices to it.
#include "mocap_io/motion_transfer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace boneless::mocap {
namespace {

// The rotation closest to H's polar factor (Kabsch): maps the a's onto the b's for H = sum a b^T.
// false when the frame is degenerate (fewer than two independent directions).
bool kabsch(const Mat3d& h, Mat3d& r) {
  const Eigen::JacobiSVD<Mat3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3d s = svd.singularValues();
  if (!(s[0] > 0) || !(s[1] > 1e-3 * s[0])) return false;
  Mat3d d = Mat3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  r = svd.matrixV() * d * svd.matrixU().transpose();
  return r.allFinite();
}

}  // namespace

MotionTransfer::MotionTransfer(std::span<const Vec3f> rest, const MarkerSample& calibration,
                               std::span<const MarkerSample> samples, MotionTransferOptions options) {
  const std::size_t n = rest.size();
  if (calibration.positions.size() != n || calibration.valid.size() != n)
    throw std::invalid_argument("motion transfer: calibration frame has a different marker count");
  for (const MarkerSample& s : samples)
    if (s.positions.size() != n || s.valid.size() != n)
      throw std::invalid_argument("motion transfer: sample frame has a different marker count");
  rest_.resize(n);
  calib_.resize(n);
  calib_valid_.resize(n);
  BoundingBox box;
  for (std::size_t i = 0; i < n; ++i) {
    rest_[i] = rest[i].cast<double>();
    calib_[i] = calibration.positions[i].cast<double>();
    calib_valid_[i] = calibration.valid[i] && calibration.positions[i].allFinite();
    box.extend(rest[i]);
  }
  const double extent = std::max(1e-12, double(box.diagonal()));
  // Rigidity: the std of each pair's distance over the samples where both are valid.
  std::vector<double> sum(n * n, 0.0), sq(n * n, 0.0), count(n * n, 0.0);
  for (const MarkerSample& s : samples)
    for (std::size_t i = 0; i < n; ++i) {
      if (!s.valid[i] || !s.positions[i].allFinite()) continue;
      for (std::size_t j = i + 1; j < n; ++j) {
        if (!s.valid[j] || !s.positions[j].allFinite()) continue;
        const double d = (s.positions[i] - s.positions[j]).cast<double>().norm();
        sum[i * n + j] += d;
        sq[i * n + j] += d * d;
        count[i * n + j] += 1;
      }
    }
  // First pass: each ordered pair's misfit is the std of its distance (a pair on one bone keeps
  // it). Pairs never seen together get an infinite misfit.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> misfit(n * n, inf);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const std::size_t k = i * n + j;
      if (count[k] < 3) continue;
      const double m = sum[k] / count[k];
      misfit[i * n + j] = misfit[j * n + i] = std::sqrt(std::max(0.0, sq[k] / count[k] - m * m));
    }
  const double floor = options.rigid_floor * extent;
  choose_neighbours(misfit, options, floor);
  // Refinement: a constant distance does not make a pair move together (two markers either side
  // of a joint, close to it, keep their distance while the joint bends). The misfit that matters
  // is the transfer's own residual, |(p_j - p_i) - R_i (c_j - c_i)|, RMS over the samples, with
  // R_i fitted by the current neighbours. Measured on 85_02 (BENCHMARKS.md, issue 15): more
  // folded frames (22 of 81 against 10) and more stretch, so refine_rounds is 0 by default; the
  // wrong rotations of the first pass feed the residual it is judged by.
  for (int round = 0; round < options.refine_rounds; ++round) {
    std::vector<double> sum2(n * n, 0.0), cnt(n * n, 0.0);
    std::vector<Vec3d> p(n);
    std::vector<std::uint8_t> ok(n);
    std::vector<Mat3d> rot;
    for (const MarkerSample& s : samples) {
      std::size_t nv = 0;
      for (std::size_t i = 0; i < n; ++i) {
        ok[i] = s.valid[i] && s.positions[i].allFinite();
        p[i] = s.positions[i].cast<double>();
        nv += ok[i] && calib_valid_[i];
      }
      if (nv < 3) continue;
      fit_rotations(p, ok, rot);
      for (std::size_t i = 0; i < n; ++i) {
        if (!ok[i] || !calib_valid_[i]) continue;
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i || !ok[j] || !calib_valid_[j]) continue;
          sum2[i * n + j] += ((p[j] - p[i]) - rot[i] * (calib_[j] - calib_[i])).squaredNorm();
          cnt[i * n + j] += 1;
        }
      }
    }
    for (std::size_t k = 0; k < n * n; ++k) misfit[k] = cnt[k] >= 3 ? std::sqrt(sum2[k] / cnt[k]) : inf;
    choose_neighbours(misfit, options, floor);
  }
}

void MotionTransfer::choose_neighbours(const std::vector<double>& misfit, const MotionTransferOptions& options,
                                       double floor) {
  const std::size_t n = rest_.size();
  nbr_.assign(n, {});
  w_.assign(n, {});
  double degree = 0;
  const double extent_proxy = floor / std::max(options.rigid_floor, 1e-12);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::pair<double, std::uint32_t>> score;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double sd = misfit[i * n + j];
      // Pairs never seen together rank last, by distance alone.
      const double rd = (rest_[i] - rest_[j]).norm();
      score.push_back({std::isfinite(sd) ? sd + options.distance_tiebreak * rd : 1e6 * extent_proxy + rd, std::uint32_t(j)});
    }
    std::sort(score.begin(), score.end());
    const std::size_t k = std::min<std::size_t>(score.size(), std::size_t(std::max(1, options.neighbours)));
    for (std::size_t a = 0; a < k; ++a) {
      const std::uint32_t j = score[a].second;
      const double sd = misfit[i * n + j];
      // Dimensionless: 1 for a perfectly rigid pair.
      const double w = std::isfinite(sd) ? (floor / (sd + floor)) * (floor / (sd + floor)) : 1e-2;
      nbr_[i].push_back(j);
      w_[i].push_back(w);
      degree += w;
    }
  }
  pull_ = options.pull * degree / double(std::max<std::size_t>(n, 1));
}

void MotionTransfer::fit_rotations(std::span<const Vec3d> p, std::span<const std::uint8_t> ok, std::vector<Mat3d>& rot) const {
  const std::size_t n = rest_.size();
  std::size_t nvalid = 0;
  for (std::size_t i = 0; i < n; ++i) nvalid += ok[i] && calib_valid_[i];
  // The whole cloud's rotation since calibration: the fallback of a marker whose own fit is
  // degenerate.
  Mat3d global = Mat3d::Identity();
  {
    Vec3d ca = Vec3d::Zero(), cb = Vec3d::Zero();
    for (std::size_t i = 0; i < n; ++i)
      if (ok[i] && calib_valid_[i]) ca += calib_[i], cb += p[i];
    ca /= double(nvalid);
    cb /= double(nvalid);
    Mat3d h = Mat3d::Zero();
    for (std::size_t i = 0; i < n; ++i)
      if (ok[i] && calib_valid_[i]) h += (calib_[i] - ca) * (p[i] - cb).transpose();
    if (!kabsch(h, global)) global = Mat3d::Identity();
  }
  rot.assign(n, global);
  std::vector<std::uint8_t> fitted(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok[i] || !calib_valid_[i]) continue;
    Mat3d h = Mat3d::Zero();
    int used = 0;
    for (std::size_t a = 0; a < nbr_[i].size(); ++a) {
      const std::uint32_t j = nbr_[i][a];
      if (!ok[j] || !calib_valid_[j]) continue;
      h += w_[i][a] * (calib_[j] - calib_[i]) * (p[j] - p[i]).transpose();
      ++used;
    }
    if (used >= 2 && kabsch(h, rot[i])) fitted[i] = 1;
  }
  // Markers without a fit of their own: the mean of their fitted neighbours' rotations (projected
  // back onto a rotation), else the whole cloud's.
  for (std::size_t i = 0; i < n; ++i) {
    if (fitted[i]) continue;
    Mat3d m = Mat3d::Zero();
    for (std::uint32_t j : nbr_[i])
      if (fitted[j]) m += rot[j];
    Mat3d r;
    if (m != Mat3d::Zero() && kabsch(m.transpose(), r)) rot[i] = r;
  }
}

bool MotionTransfer::apply(std::span<Vec3f> targets, std::span<const std::uint8_t> valid) {
  const std::size_t n = rest_.size();
  if (targets.size() != n || valid.size() != n) return false;
  std::vector<std::uint8_t> ok(n);
  std::vector<Vec3d> p(n);
  std::size_t nvalid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ok[i] = valid[i] && targets[i].allFinite();
    p[i] = targets[i].cast<double>();
    nvalid += ok[i] && calib_valid_[i];
  }
  if (nvalid < 3) return false;
  std::vector<Mat3d> rot;
  fit_rotations(p, ok, rot);
  // The linear solve: L q + mu D q = b + mu D p (dense; a marker set is tens of markers).
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(Eigen::Index(n), Eigen::Index(n));
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(Eigen::Index(n), 3);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < nbr_[i].size(); ++k) {
      const std::uint32_t j = nbr_[i][k];
      const double w = w_[i][k];
      const auto ii = Eigen::Index(i), jj = Eigen::Index(j);
      a(ii, ii) += w;
      a(jj, jj) += w;
      a(ii, jj) -= w;
      a(jj, ii) -= w;
      const Vec3d e = w * (rot[i] * (rest_[j] - rest_[i]));
      b.row(jj) += e.transpose();
      b.row(ii) -= e.transpose();
    }
  for (std::size_t i = 0; i < n; ++i)
    if (ok[i]) {
      a(Eigen::Index(i), Eigen::Index(i)) += pull_;
      b.row(Eigen::Index(i)) += pull_ * p[i].transpose();
    }
  // Markers in a component with no valid marker have no pull: a tiny one to their own raw
  // (or rest) position keeps the matrix definite without moving anything measurably.
  const double tiny = 1e-9 * std::max(pull_, 1e-300);
  for (std::size_t i = 0; i < n; ++i) {
    a(Eigen::Index(i), Eigen::Index(i)) += tiny;
    b.row(Eigen::Index(i)) += tiny * (ok[i] ? p[i] : rest_[i]).transpose();
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd q = ldlt.solve(b);
  if (!q.allFinite()) return false;
  for (std::size_t i = 0; i < n; ++i) targets[i] = q.row(Eigen::Index(i)).transpose().cast<float>();
  return true;
}

}  // namespace boneless::mocap
