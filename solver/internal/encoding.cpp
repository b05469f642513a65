// Mean-value encoding: dissertation chapter 6, eq. 6.1 (projection plane normal) and eq. 6.2
// (reconstruction F_i). Mean-value coordinates: Floater, "Mean value coordinates" (2003), in the
// signed-angle form of Hormann & Floater (2006). The boundary variant is ours (see encoding.h).
#include "solver/internal/encoding.h"

#include <Eigen/Dense>
#include <cmath>

namespace boneless::solver {
namespace {

Mat3d skew(const Vec3d& a) {
  Mat3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// Area vector of the closed polygon q (twice the area times the unit normal), computed relative
// to the mean for precision; it does not depend on the origin.
template <class Get>
Vec3d area_vector(std::uint32_t m, const Vec3d& l, Get&& q) {
  Vec3d c = Vec3d::Zero();
  Vec3d prev = q(m - 1) - l;
  for (std::uint32_t k = 0; k < m; ++k) {
    Vec3d cur = q(k) - l;
    c += prev.cross(cur);
    prev = cur;
  }
  return c;
}

bool usable_norm(double len) { return std::isfinite(len) && len > 0.0; }

bool least_norm_affine_weights(const Eigen::Vector2d& x, std::span<const Eigen::Vector2d> poly,
                               std::vector<double>& w) {
  const std::size_t m = poly.size();
  Eigen::Matrix<double, 3, Eigen::Dynamic> c(3, m);
  for (std::size_t j = 0; j < m; ++j) c.col(j) << 1.0, poly[j].x(), poly[j].y();
  Eigen::VectorXd w0 = Eigen::VectorXd::Constant(m, 1.0 / double(m));
  Eigen::Vector3d b(1.0, x.x(), x.y());
  Eigen::Matrix3d cct = c * c.transpose();
  Eigen::FullPivLU<Eigen::Matrix3d> lu(cct);
  if (lu.rank() < 3) return false;
  Eigen::Vector3d lambda = lu.solve(b - c * w0);
  Eigen::VectorXd sol = w0 + c.transpose() * lambda;
  w.assign(sol.data(), sol.data() + m);
  for (double v : w)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

bool mean_value_coordinates_2d(const Eigen::Vector2d& x, std::span<const Eigen::Vector2d> poly,
                               std::vector<double>& w) {
  const std::size_t m = poly.size();
  if (m < 3) return false;
  std::vector<Eigen::Vector2d> d(m);
  std::vector<double> r(m), tan_half(m);
  double scale = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    d[j] = poly[j] - x;
    r[j] = d[j].norm();
    scale = std::max(scale, r[j]);
  }
  if (!(scale > 0.0)) return false;
  for (std::size_t j = 0; j < m; ++j)
    if (r[j] <= 1e-12 * scale) return false;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t k = (j + 1) % m;
    const double a = d[j].x() * d[k].y() - d[j].y() * d[k].x();
    const double dot = d[j].dot(d[k]);
    const double denom = r[j] * r[k] + dot;  // r r (1 + cos alpha)
    if (denom <= 1e-12 * r[j] * r[k]) return false;  // x on the edge (alpha = pi)
    tan_half[j] = a / denom;                           // tan(alpha / 2), signed
  }
  w.resize(m);
  double sum = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    w[j] = (tan_half[(j + m - 1) % m] + tan_half[j]) / r[j];
    sum += w[j];
  }
  if (!std::isfinite(sum) || std::abs(sum) <= 1e-12 / scale) return false;
  for (double& v : w) v /= sum;
  return true;
}

VertexEncoding encode_vertex(const Vec3d& vertex, std::span<const Vec3d> ring, bool boundary) {
  VertexEncoding enc;
  const std::uint32_t m = static_cast<std::uint32_t>(ring.size());
  if (m < 3) return enc;
  Vec3d l = Vec3d::Zero();
  double radius = 0.0;
  for (const Vec3d& q : ring) l += q;
  l /= double(m);
  for (const Vec3d& q : ring) radius = std::max(radius, (q - l).norm());
  if (!(radius > 0.0)) return enc;
  const Vec3d c = area_vector(m, l, [&](std::uint32_t k) { return ring[k]; });
  const double cn = c.norm();
  if (!usable_norm(cn) || cn <= 1e-10 * radius * radius) return enc;
  const Vec3d n = c / cn;
  const Vec3d d = vertex - l;

  if (boundary) {
    const Vec3d e = ring[m - 1] - ring[0];
    const Vec3d te = e - e.dot(n) * n;
    const double tn = te.norm();
    if (!usable_norm(tn) || tn <= 1e-10 * radius) return enc;
    const Vec3d t = te / tn;
    const Vec3d b = n.cross(t);
    enc.kind = EncodingKind::kBoundary;
    enc.coef = Vec3f(float(d.dot(t)), float(d.dot(b)), float(d.dot(n)));
    return enc;
  }

  // In-plane basis.
  Vec3d e1 = Vec3d::Zero();
  for (const Vec3d& q : ring) {
    Vec3d p = (q - l) - (q - l).dot(n) * n;
    if (p.norm() > 1e-6 * radius) {
      e1 = p.normalized();
      break;
    }
  }
  if (e1.isZero()) return enc;
  const Vec3d e2 = n.cross(e1);
  std::vector<Eigen::Vector2d> poly(m);
  for (std::uint32_t j = 0; j < m; ++j) poly[j] = Eigen::Vector2d((ring[j] - l).dot(e1), (ring[j] - l).dot(e2));
  const Eigen::Vector2d x(d.dot(e1), d.dot(e2));
  std::vector<double> w;
  if (!mean_value_coordinates_2d(x, poly, w) && !least_norm_affine_weights(x, poly, w)) return enc;
  enc.kind = EncodingKind::kInterior;
  enc.weights.resize(m);
  for (std::uint32_t j = 0; j < m; ++j) enc.weights[j] = float(w[j]);
  enc.coef = Vec3f(float(d.dot(n)), 0.0f, 0.0f);
  return enc;
}

namespace {

// Shared implementation; Get returns the ring position k, Jac (may be null) receives dF/dq_k.
// Interior decode without the Jacobian, in one pass over the ring (the per-frame hot path).
// Coordinates are taken relative to q_0, which keeps the precision of the mean-relative form:
// the area vector of a closed polygon does not depend on the origin, and
// u = sum w_k (q_k - l) = sum w_k d_k - s (l - q_0) with d_k = q_k - q_0.
template <class Get>
Vec3d decode_interior_fast(const float* weights, double h, std::uint32_t m, Get&& q) {
  const Vec3d o = q(0);
  Vec3d sum_d = Vec3d::Zero(), sum_wd = Vec3d::Zero(), c = Vec3d::Zero();
  double s = double(weights[0]);
  Vec3d prev = Vec3d::Zero();  // d_0
  for (std::uint32_t k = 1; k < m; ++k) {
    const Vec3d d = q(k) - o;
    const double w = double(weights[k]);
    sum_d += d;
    sum_wd += w * d;
    s += w;
    c += prev.cross(d);
    prev = d;
  }
  // The closing term d_{m-1} x d_0 vanishes (d_0 = 0).
  const Vec3d lo = sum_d * (1.0 / double(m));  // l - q_0
  const Vec3d u = sum_wd - s * lo;
  const double cn = c.norm();
  if (!usable_norm(cn)) return o + lo + u;
  const Vec3d n = c / cn;
  return o + lo + u + (h - u.dot(n)) * n;
}

template <class Get>
Vec3d decode_impl(EncodingKind kind, const float* weights, const Vec3f& coef, std::uint32_t m, Get&& q,
                  Mat3d* jac) {
  if (m == 0) return Vec3d::Zero();
  if (!jac && kind == EncodingKind::kInterior && m >= 3) return decode_interior_fast(weights, double(coef.x()), m, q);
  Vec3d l = Vec3d::Zero();
  for (std::uint32_t k = 0; k < m; ++k) l += q(k);
  const double inv_m = 1.0 / double(m);
  l *= inv_m;
  if (kind == EncodingKind::kNone || m < 3) {
    if (jac)
      for (std::uint32_t k = 0; k < m; ++k) jac[k] = Mat3d::Identity() * inv_m;
    return l;
  }
  const Vec3d c = area_vector(m, l, q);
  const double cn = c.norm();
  const bool has_n = usable_norm(cn);
  const Vec3d n = has_n ? Vec3d(c / cn) : Vec3d::Zero();
  // dn/dq_k = (I - n n^T) / |c| * skew(q_{k-1} - q_{k+1}).
  auto dn = [&](std::uint32_t k) -> Mat3d {
    if (!has_n) return Mat3d::Zero();
    const Vec3d a = q((k + m - 1) % m) - q((k + 1) % m);
    return ((Mat3d::Identity() - n * n.transpose()) / cn) * skew(a);
  };

  if (kind == EncodingKind::kInterior) {
    Vec3d u = Vec3d::Zero();
    double s = 0.0;
    for (std::uint32_t k = 0; k < m; ++k) {
      u += double(weights[k]) * (q(k) - l);
      s += double(weights[k]);
    }
    const double h = coef.x();
    const double beta = h - u.dot(n);
    if (jac) {
      const Mat3d nnt = n * n.transpose();
      const Mat3d g = beta * Mat3d::Identity() - n * u.transpose();
      for (std::uint32_t k = 0; k < m; ++k) {
        const double a = double(weights[k]) - s * inv_m;
        jac[k] = (inv_m + a) * Mat3d::Identity() - a * nnt + g * dn(k);
      }
    }
    return l + u + beta * n;
  }

  // Boundary: frame (t, b, n) from the open fan.
  const Vec3d e = q(m - 1) - q(0);
  const Vec3d te = e - e.dot(n) * n;
  const double tn = te.norm();
  const bool has_t = has_n && usable_norm(tn);
  const Vec3d t = has_t ? Vec3d(te / tn) : Vec3d::Zero();
  const Vec3d b = n.cross(t);
  const double ca = coef.x(), cb = coef.y(), ch = coef.z();
  if (jac) {
    const Mat3d pn = Mat3d::Identity() - n * n.transpose();
    const Mat3d pt = has_t ? Mat3d((Mat3d::Identity() - t * t.transpose()) / tn) : Mat3d::Zero();
    for (std::uint32_t k = 0; k < m; ++k) {
      const Mat3d nk = dn(k);
      double de = 0.0;
      if (k == m - 1) de += 1.0;
      if (k == 0) de -= 1.0;
      const Mat3d dte = de * pn - e.dot(n) * nk - n * e.transpose() * nk;
      const Mat3d dt = pt * dte;
      const Mat3d db = skew(n) * dt - skew(t) * nk;
      jac[k] = inv_m * Mat3d::Identity() + ca * dt + cb * db + ch * nk;
    }
  }
  return l + ca * t + cb * b + ch * n;
}

}  // namespace

Vec3d decode_vertex(EncodingKind kind, std::span<const float> weights, const Vec3f& coef,
                    std::span<const Vec3d> ring) {
  return decode_impl(kind, weights.data(), coef, static_cast<std::uint32_t>(ring.size()),
                     [&](std::uint32_t k) -> const Vec3d& { return ring[k]; }, nullptr);
}

Vec3d decode_vertex_indexed(EncodingKind kind, const float* weights, const Vec3f& coef,
                            const std::uint32_t* ring, std::uint32_t m, const Vec3d* positions) {
  return decode_impl(kind, weights, coef, m, [&](std::uint32_t k) -> const Vec3d& { return positions[ring[k]]; },
                     nullptr);
}

Vec3d decode_vertex_jacobian(EncodingKind kind, std::span<const float> weights, const Vec3f& coef,
                             std::span<const Vec3d> ring, std::span<Mat3d> jac) {
  return decode_impl(kind, weights.data(), coef, static_cast<std::uint32_t>(ring.size()),
                     [&](std::uint32_t k) -> const Vec3d& { return ring[k]; }, jac.data());
}

Vec3d decode_vertex_jacobian_indexed(EncodingKind kind, const float* weights, const Vec3f& coef,
                                     const std::uint32_t* ring, std::uint32_t m, const Vec3d* positions,
                                     Mat3d* jac) {
  return decode_impl(kind, weights, coef, m, [&](std::uint32_t k) -> const Vec3d& { return positions[ring[k]]; },
                     jac);
}

Vec3d residual_and_ring_gradient_indexed(EncodingKind kind, const float* weights, const Vec3f& coef,
                                         const std::uint32_t* ring, std::uint32_t m, const Vec3d* positions,
                                         const Vec3d& x, Vec3d* grad) {
  auto q = [&](std::uint32_t k) -> const Vec3d& { return positions[ring[k]]; };
  if (kind != EncodingKind::kInterior || m < 3) {
    // Boundary and degenerate rings are rare: form the Jacobians.
    Mat3d local[64];
    std::vector<Mat3d> big;
    Mat3d* jac = local;
    if (m > 64) {
      big.resize(m);
      jac = big.data();
    }
    const Vec3d r = x - decode_impl(kind, weights, coef, m, q, jac);
    for (std::uint32_t k = 0; k < m; ++k) grad[k] = -(jac[k].transpose() * r);
    return r;
  }
  // Interior: dF/dq_k = (1/m + a_k) I - a_k n n^T + g dn_k with a_k = w_k - s/m,
  // g = beta I - n u^T and dn_k = P skew(e_k) / |c|, P = I - n n^T, e_k = q_{k-1} - q_{k+1}
  // (see decode_impl). Hence (dF/dq_k)^T r = (1/m + a_k) r - a_k (n.r) n - e_k x z with
  // z = P (beta r - u (n.r)) / |c|, one vector per vertex.
  Vec3d l = Vec3d::Zero();
  for (std::uint32_t k = 0; k < m; ++k) l += q(k);
  const double inv_m = 1.0 / double(m);
  l *= inv_m;
  const Vec3d c = area_vector(m, l, q);
  const double cn = c.norm();
  const bool has_n = usable_norm(cn);
  const Vec3d n = has_n ? Vec3d(c / cn) : Vec3d::Zero();
  Vec3d u = Vec3d::Zero();
  double s = 0.0;
  for (std::uint32_t k = 0; k < m; ++k) {
    u += double(weights[k]) * (q(k) - l);
    s += double(weights[k]);
  }
  const double beta = double(coef.x()) - u.dot(n);
  const Vec3d r = x - (l + u + beta * n);
  const double nr = n.dot(r);
  Vec3d z = Vec3d::Zero();
  if (has_n) {
    const Vec3d v = beta * r - nr * u;
    z = (v - n.dot(v) * n) / cn;
  }
  for (std::uint32_t k = 0; k < m; ++k) {
    const double a = double(weights[k]) - s * inv_m;
    const Vec3d e = q((k + m - 1) % m) - q((k + 1) % m);
    grad[k] = -((inv_m + a) * r - (a * nr) * n - e.cross(z));
  }
  return r;
}

double encoding_sensitivity(EncodingKind kind, std::span<const float> weights, const Vec3f& coef,
                            std::span<const Vec3d> ring) {
  std::vector<Mat3d> jac(ring.size());
  decode_vertex_jacobian(kind, weights, coef, ring, jac);
  double s = 0.0;
  for (const Mat3d& j : jac) s += j.norm();
  return s / std::sqrt(3.0);
}

}  // namespace boneless::solver
