// Marker-to-vertex mapping by coarse alignment and scaled ICP against the surface (Besl & McKay
// 1992 with Umeyama's similarity fit, trimmed pairs). The dissertation's chapter 6 pipeline takes
// the marker-to-vertex correspondence as given (placed by hand); this stage produces it.
#include "offline/markers/marker_mapping.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <cctype>
#include <cstring>

#include "core/text_reader.h"
#include "core/error.h"

namespace boneless::markers {

namespace {

struct Target {
  std::vector<Vec3d> pos;                    // welded positions
  std::vector<std::uint32_t> to_file;        // welded -> file
  std::vector<Tri> tris;                     // welded triangles of the target part
  std::vector<std::uint32_t> file_tris;      // their file triangle ids
  std::vector<std::uint32_t> vtx;            // welded ids of the target part
  std::vector<std::uint32_t> tri_offsets, tri_list;  // vertex -> incident target triangles
};

Target build_target(const Mesh& mesh, const std::string& label) {
  const WeldedMesh w = weld(mesh);
  Target t;
  t.pos.reserve(w.positions.size());
  for (const Vec3f& p : w.positions) t.pos.push_back(p.cast<double>());
  t.to_file = w.map.welded_to_file;
  const std::size_t n = w.positions.size();
  // Candidate triangles: the file's, through the weld map, of the chosen label (if any).
  std::uint32_t label_id = kInvalidIndex;
  if (!label.empty()) {
    for (std::size_t i = 0; i < mesh.label_names.size(); ++i)
      if (mesh.label_names[i] == label) label_id = std::uint32_t(i);
    if (label_id == kInvalidIndex || mesh.face_labels.size() != mesh.triangles.size())
      throw InputError("", "", "the mesh has no face group named '" + label + "'");
  }
  std::vector<Tri> cand;
  std::vector<std::uint32_t> cand_file;
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    if (label_id != kInvalidIndex && mesh.face_labels[f] != label_id) continue;
    Tri tr;
    for (int k = 0; k < 3; ++k) tr[k] = w.map.file_to_welded[mesh.triangles[f][k]];
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2]) continue;
    cand.push_back(tr);
    cand_file.push_back(f);
  }
  if (cand.empty()) throw InputError("", "", "the mesh has no usable triangles to map onto");
  // Components by union-find over triangles.
  std::vector<std::uint32_t> parent(n);
  for (std::uint32_t i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Tri& tr : cand)
    for (int k = 1; k < 3; ++k) {
      const std::uint32_t a = find(tr[0]), b = find(tr[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::size_t> count(n, 0);
  for (const Tri& tr : cand) ++count[find(tr[0])];
  const std::uint32_t main = std::uint32_t(std::max_element(count.begin(), count.end()) - count.begin());
  std::vector<std::uint8_t> in(n, 0);
  for (std::size_t i = 0; i < cand.size(); ++i)
    if (const Tri& tr = cand[i]; find(tr[0]) == main) {
      t.tris.push_back(tr);
      t.file_tris.push_back(cand_file[i]);
      for (int k = 0; k < 3; ++k) in[tr[k]] = 1;
    }
  for (std::uint32_t v = 0; v < n; ++v)
    if (in[v]) t.vtx.push_back(v);
  t.tri_offsets.assign(n + 1, 0);
  for (const Tri& tr : t.tris)
    for (int k = 0; k < 3; ++k) ++t.tri_offsets[tr[k] + 1];
  for (std::size_t i = 0; i < n; ++i) t.tri_offsets[i + 1] += t.tri_offsets[i];
  t.tri_list.resize(t.tri_offsets[n]);
  std::vector<std::uint32_t> fill(t.tri_offsets.begin(), t.tri_offsets.end() - 1);
  for (std::uint32_t f = 0; f < t.tris.size(); ++f)
    for (int k = 0; k < 3; ++k) t.tri_list[fill[t.tris[f][k]]++] = f;
  return t;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3d closest_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

// The points x with normal . x > offset.
struct HalfSpace {
  Vec3d normal;
  double offset = 0;
  bool contains(const Vec3d& x) const { return normal.dot(x) > offset; }
};

// Uniform grid over the target vertices for nearest-vertex queries.
class VertexGrid {
 public:
  explicit VertexGrid(const Target& t) : t_(t) {
    BoundingBox b;
    for (std::uint32_t v : t.vtx) b.extend(t.pos[v].cast<float>());
    lo_ = b.min.cast<double>();
    const Vec3d ext = b.extent().cast<double>();
    const double vol = std::max(ext.x(), 1e-12) * std::max(ext.y(), 1e-12) * std::max(ext.z(), 1e-12);
    cell_ = std::max(std::cbrt(vol / std::max<double>(1.0, double(t.vtx.size()) / 4.0)), 1e-9 * (ext.norm() + 1e-30));
    for (int k = 0; k < 3; ++k) dims_[k] = std::clamp(int(ext[k] / cell_) + 1, 1, 512);
    start_.assign(std::size_t(dims_[0]) * dims_[1] * dims_[2] + 1, 0);
    std::vector<std::size_t> key(t.vtx.size());
    for (std::size_t i = 0; i < t.vtx.size(); ++i) ++start_[(key[i] = index(cell_of(t.pos[t.vtx[i]]))) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    ids_.resize(t.vtx.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < t.vtx.size(); ++i) ids_[fill[key[i]]++] = t.vtx[i];
  }

  // Nearest target vertex to p that is not taken (taken may be null) and lies strictly inside
  // `side` (null: anywhere); kInvalidIndex if none.
  std::uint32_t nearest(const Vec3d& p, const std::vector<std::uint8_t>* taken = nullptr,
                        const HalfSpace* side = nullptr) const {
    const std::array<int, 3> c = cell_of(p);
    std::uint32_t best = kInvalidIndex;
    double bd = std::numeric_limits<double>::infinity();
    const int max_r = std::max({dims_[0], dims_[1], dims_[2]});
    for (int r = 0; r <= max_r; ++r) {
      // Every point in shell r is at least (r - 1) cells away from p, and never closer than the
      // grid box (p may lie outside it: its cell is clamped).
      const double shell_min = std::max((r - 1) * cell_, outside_distance(p));
      if (best != kInvalidIndex && shell_min * shell_min > bd) break;
      for (int i = c[0] - r; i <= c[0] + r; ++i)
        for (int j = c[1] - r; j <= c[1] + r; ++j)
          for (int k = c[2] - r; k <= c[2] + r; ++k) {
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r) continue;
            if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) continue;
            const std::size_t cell = index({i, j, k});
            for (std::uint32_t q = start_[cell]; q < start_[cell + 1]; ++q) {
              const std::uint32_t v = ids_[q];
              if (taken && (*taken)[v]) continue;
              if (side && !side->contains(t_.pos[v])) continue;
              const double d = (t_.pos[v] - p).squaredNorm();
              if (d < bd || (d == bd && v < best)) bd = d, best = v;
            }
          }
    }
    return best;
  }

 private:
  std::array<int, 3> cell_of(const Vec3d& p) const {
    std::array<int, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(int(std::floor((p[k] - lo_[k]) / cell_)), 0, dims_[k] - 1);
    return c;
  }
  std::size_t index(std::array<int, 3> c) const { return (std::size_t(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0]; }
  double outside_distance(const Vec3d& p) const {
    Vec3d d = Vec3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const double hi = lo_[k] + dims_[k] * cell_;
      d[k] = p[k] < lo_[k] ? lo_[k] - p[k] : (p[k] > hi ? p[k] - hi : 0.0);
    }
    return d.norm();
  }
  const Target& t_;
  Vec3d lo_;
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> start_, ids_;
};

// Closest point on the triangles around the nearest vertex, and that triangle's unit normal.
Vec3d closest_surface_point(const Target& t, const VertexGrid& grid, const Vec3d& p, Vec3d* normal) {
  const std::uint32_t v = grid.nearest(p);
  Vec3d best = t.pos[v];
  double bd = (best - p).squaredNorm();
  Vec3d n = Vec3d::Zero();
  for (std::uint32_t i = t.tri_offsets[v]; i < t.tri_offsets[v + 1]; ++i) {
    const Tri& tr = t.tris[t.tri_list[i]];
    const Vec3d q = closest_on_triangle(p, t.pos[tr[0]], t.pos[tr[1]], t.pos[tr[2]]);
    const double d = (q - p).squaredNorm();
    const Vec3d fn = (t.pos[tr[1]] - t.pos[tr[0]]).cross(t.pos[tr[2]] - t.pos[tr[0]]);
    if (d < bd || (d == bd && n.isZero())) bd = d, best = q, n = fn;
  }
  if (normal) *normal = n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d::Zero();
  return best;
}

// Step 2b (see the header): a joint inside the surface costs its depth, one outside three times
// its distance plus 5 % of the height, so a limb left in the air is swung into the mesh's limb
// and, of the directions that do that, the one whose joints sit nearest the surface wins (the
// limb's own axis, not deep inside the torso).
double inside_cost(const Target& tg, const VertexGrid& grid, const Vec3d& p, double height) {
  Vec3d n;
  const Vec3d q = closest_surface_point(tg, grid, p, &n);
  const double d = (q - p).norm();
  return !n.isZero() && (p - q).dot(n) < 0 ? d : 3.0 * d + 0.05 * height;
}

// Far enough for a T-pose onto an A-pose (about 45 degrees), not for an arm into the torso.
constexpr double kMaxSwing = std::numbers::pi / 3.0;

// Step 2b on the aligned joints p (parent: per joint, -1 for a root); swings p in place and
// returns the swings in the order made.
std::vector<LimbSwing> swing_limbs(const Target& tg, const VertexGrid& grid, std::vector<Vec3d>& p,
                                   std::span<const int> parent, double height) {
  const std::size_t n = p.size();
  std::vector<std::vector<std::size_t>> kids(n);
  std::vector<int> depth(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (parent[i] >= 0) kids[std::size_t(parent[i])].push_back(i);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = parent[i]; a >= 0 && depth[i] <= int(n); a = parent[std::size_t(a)]) ++depth[i];
  auto subtree = [&](std::size_t j) {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < out.size() + 1 && out.size() <= n; ++k)
      for (std::size_t c : kids[k == 0 ? j : out[k - 1]]) out.push_back(c);
    return out;
  };
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
  // Directions on the unit sphere (Fibonacci lattice).
  std::vector<Vec3d> sphere;
  for (int i = 0; i < 400; ++i) {
    const double z = 1.0 - (i + 0.5) / 200.0, r = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = 2.399963229728653 * i;
    sphere.push_back(Vec3d(r * std::cos(phi), r * std::sin(phi), z));
  }
  std::vector<std::uint8_t> done(n, 0);
  std::vector<LimbSwing> swung;
  for (std::size_t j : order) {
    if (parent[j] < 0 || done[j]) continue;
    const std::vector<std::size_t> limb = subtree(j);
    if (limb.size() < 2 || limb.size() > n / 4) continue;
    // One swing per limb, about whichever of its joints gives the lowest cost over the whole
    // limb: two stacked swings (clavicle, then shoulder) turned an arm into the thighs.
    done[j] = 1;
    for (std::size_t k : limb) done[k] = 1;
    auto cost_of = [&](std::size_t pivot, const std::vector<std::size_t>& moving, const Mat3d& r) {
      double c = 0;
      for (std::size_t k : limb) {
        const bool moves = std::find(moving.begin(), moving.end(), k) != moving.end();
        c += inside_cost(tg, grid, moves ? Vec3d(p[pivot] + r * (p[k] - p[pivot])) : p[k], height);
      }
      return c;
    };
    const double c0 = cost_of(j, {}, Mat3d::Identity());
    double best_cost = c0;
    std::size_t best_pivot = j;
    Mat3d best_r = Mat3d::Identity();
    std::vector<std::size_t> pivots{j};
    pivots.insert(pivots.end(), limb.begin(), limb.end());
    for (std::size_t q : pivots) {
      const std::vector<std::size_t> moving = subtree(q);
      if (moving.empty()) continue;
      Vec3d axis = Vec3d::Zero();
      for (std::size_t k : moving) axis += p[k] - p[q];
      if (!(axis.norm() > 1e-12 * height)) continue;
      axis.normalize();
      // A small swing is preferred: 1 % of the height per radian for each joint it moves.
      const double per_radian = 0.01 * height * double(moving.size());
      auto try_dir = [&](const Vec3d& d) {
        const double angle = std::acos(std::clamp(d.dot(axis), -1.0, 1.0));
        if (angle > kMaxSwing) return false;
        const Mat3d r = Eigen::Quaterniond::FromTwoVectors(axis, d).toRotationMatrix();
        const double c = cost_of(q, moving, r) + per_radian * angle;
        if (!(c < best_cost)) return false;
        best_cost = c, best_pivot = q, best_r = r;
        return true;
      };
      Vec3d dir = axis;
      for (const Vec3d& d : sphere)
        if (try_dir(d)) dir = d;
      if (best_pivot != q) continue;
      for (double step : {0.1, 0.035}) {  // about 6 and 2 degrees around the best
        const Vec3d t1 = dir.unitOrthogonal(), t2 = dir.cross(t1), centre = dir;
        for (int a = 0; a < 8; ++a) {
          const double th = std::numbers::pi * a / 4.0;
          const Vec3d d = (centre + step * (std::cos(th) * t1 + std::sin(th) * t2)).normalized();
          if (try_dir(d)) dir = d;
        }
      }
    }
    if (!(best_cost < 0.8 * c0)) continue;
    for (std::size_t k : subtree(best_pivot)) p[k] = p[best_pivot] + best_r * (p[k] - p[best_pivot]);
    swung.push_back({best_pivot, best_r});
  }
  return swung;
}

struct Similarity {
  double s = 1;
  Mat3d r = Mat3d::Identity();
  Vec3d t = Vec3d::Zero();
  Vec3d apply(const Vec3d& p) const { return s * (r * p) + t; }
};

struct Candidate {
  Similarity sim;
  double score = std::numeric_limits<double>::infinity();
  double rms = 0;
  int iterations = 0;
  double heading = 0;
  std::size_t sides_correct = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}


// "L..."/"Left..."/"l_..." -> ("...", +1), right forms -> ("...", -1), else ("", 0).
std::pair<std::string, int> side_key(const std::string& full) {
  const std::size_t colon = full.rfind(':');
  const std::string name = colon == std::string::npos ? full : full.substr(colon + 1);
  const std::string low = detail::to_lower(name);
  for (auto [prefix, side] : {std::pair<const char*, int>{"left_", 1}, {"right_", -1}, {"left", 1}, {"right", -1},
                              {"l_", 1}, {"r_", -1}})
    if (low.rfind(prefix, 0) == 0 && low.size() > std::strlen(prefix)) return {low.substr(std::strlen(prefix)), side};
  // Single upper-case L / R followed by an upper-case letter (Plug-in Gait, CMU), or a lower-case
  // l / r in an all-lower-case name (CMU BVH: lfemur, rfemur).
  if (name.size() >= 2 && (name[0] == 'L' || name[0] == 'R') && std::isupper(static_cast<unsigned char>(name[1])))
    return {low.substr(1), name[0] == 'L' ? 1 : -1};
  if (name.size() >= 3 && low == name && (name[0] == 'l' || name[0] == 'r')) return {low.substr(1), name[0] == 'l' ? 1 : -1};
  return {"", 0};
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> side_pairs(std::span<const std::string> names) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto [key, side] = side_key(names[i]);
    if (side != 1) continue;
    for (std::size_t j = 0; j < names.size(); ++j) {
      const auto [k2, s2] = side_key(names[j]);
      if (s2 == -1 && k2 == key) {
        out.push_back({i, j});
        break;
      }
    }
  }
  return out;
}

Vec3f detect_markers_up(std::span<const Vec3f> points) {
  BONELESS_ASSERT(points.size() >= 3, "up detection needs 3 points");
  BoundingBox b = bounding_box(points);
  const Vec3f e = b.extent();
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (e[k] > e[axis]) axis = k;
  double mean = 0;
  for (const Vec3f& p : points) mean += p[axis];
  mean /= double(points.size());
  Vec3f up = Vec3f::Zero();
  up[axis] = mean >= 0.5 * (double(b.min[axis]) + b.max[axis]) ? 1.0f : -1.0f;
  return up;
}

MappingResult map_markers(const Mesh& mesh, std::span<const std::string> names, std::span<const Vec3f> points,
                          std::span<const std::uint8_t> valid, const MappingOptions& opt) {
  if (names.size() != points.size() || (!valid.empty() && valid.size() != points.size()))
    throw InputError("", "", "marker names, positions and flags differ in count");
  if (mesh.triangles.empty()) throw InputError("", "", "the mesh has no triangles");
  std::vector<std::size_t> used;
  std::vector<Vec3f> used_pts;
  for (std::size_t k = 0; k < points.size(); ++k)
    if ((valid.empty() || valid[k]) && points[k].allFinite()) used.push_back(k), used_pts.push_back(points[k]);
  if (used.size() < 3) throw InputError("", "", "fewer than 3 valid markers in the frame");
  const Target tg = build_target(mesh, opt.target_label);
  const VertexGrid grid(tg);
  if (tg.vtx.size() < used.size())
    throw InputError("", "", "the mesh's largest part has fewer vertices than there are markers");

  MappingResult res;
  const Vec3d up = opt.mesh_up.cast<double>().normalized();
  const Vec3d mup = (opt.markers_up ? *opt.markers_up : detect_markers_up(used_pts)).cast<double>().normalized();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  Vec3d mesh_c = Vec3d::Zero();
  BoundingBox mbox;
  for (std::uint32_t v : tg.vtx) {
    lo = std::min(lo, tg.pos[v].dot(up));
    hi = std::max(hi, tg.pos[v].dot(up));
    mbox.extend(tg.pos[v].cast<float>());
  }
  mesh_c = mbox.center().cast<double>();
  res.height = hi - lo;
  const Mat3d r_up = Eigen::Quaterniond::FromTwoVectors(mup, up).toRotationMatrix();
  double plo = std::numeric_limits<double>::infinity(), phi = -plo;
  for (const Vec3f& p : used_pts) {
    const double h = (r_up * p.cast<double>()).dot(up);
    plo = std::min(plo, h), phi = std::max(phi, h);
  }
  if (!(phi - plo > 0) || !(res.height > 0)) throw InputError("", "", "markers or mesh have no extent along up");
  const double s0 = res.height / (phi - plo);

  std::vector<Vec3d> x(used_pts.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = used_pts[i].cast<double>();

  // Left/right pairs among the used markers, and the mesh's left direction.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (opt.use_side_labels) {
    std::vector<std::string> used_names;
    for (std::size_t k : used) used_names.push_back(std::string(names[k]));
    pairs = side_pairs(used_names);
  }
  Vec3d front = opt.mesh_front.cast<double>();
  front -= front.dot(up) * up;
  const Vec3d mesh_left = front.norm() > 1e-9 ? Vec3d(up.cross(front.normalized())) : Vec3d::Zero();
  if (mesh_left.isZero()) pairs.clear();

  Candidate best;
  bool best_sided = false;
  const int nh = std::max(1, opt.headings);
  for (int h = 0; h < nh; ++h) {
    Candidate c;
    int c_iterations = 0;
    c.heading = 360.0 * h / nh;
    Similarity sim;
    sim.s = s0;
    sim.r = Eigen::AngleAxisd(c.heading * std::numbers::pi / 180.0, up).toRotationMatrix() * r_up;
    BoundingBox pb;
    for (const Vec3d& p : x) pb.extend((sim.s * (sim.r * p)).cast<float>());
    Vec3d d = mesh_c - pb.center().cast<double>();
    d -= d.dot(up) * up;  // horizontal centres
    double pmin = std::numeric_limits<double>::infinity();
    for (const Vec3d& p : x) pmin = std::min(pmin, (sim.s * (sim.r * p)).dot(up));
    sim.t = d + (lo - pmin) * up;  // floors
    std::vector<Vec3d> q(x.size()), nq(x.size());
    std::vector<double> dist(x.size());
    auto pair_up = [&] {
      for (std::size_t i = 0; i < x.size(); ++i) {
        const Vec3d p = sim.apply(x[i]);
        q[i] = closest_surface_point(tg, grid, p, &nq[i]);
        dist[i] = (q[i] - p).norm();
      }
    };
    pair_up();
    const bool with_scale = opt.scale && !opt.interior_points;
    for (int it = 0; opt.icp && it < opt.icp_iterations; ++it) {
      // Point-to-plane step, linearised about the current pose around the markers' centroid c:
      // p' = c + (1 + sigma) exp(omega) (p - ctr) + tau; residual n . (p' - q).
      const double cut = std::max(3.0 * median(dist), 1e-3 * res.height);
      Vec3d ctr = Vec3d::Zero();
      std::vector<std::size_t> keep;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (dist[i] <= cut && !nq[i].isZero()) keep.push_back(i), ctr += sim.apply(x[i]);
      if (keep.size() < 6) break;
      ctr /= double(keep.size());
      Eigen::Matrix<double, 7, 7> ata = Eigen::Matrix<double, 7, 7>::Zero();
      Eigen::Matrix<double, 7, 1> atb = Eigen::Matrix<double, 7, 1>::Zero();
      const double lever = res.height;  // scales the rotation and scale columns to lengths
      for (std::size_t i : keep) {
        const Vec3d p = sim.apply(x[i]) - ctr;
        Eigen::Matrix<double, 7, 1> row;
        row.head<3>() = p.cross(nq[i]) / lever;
        row.segment<3>(3) = nq[i];
        row[6] = with_scale ? nq[i].dot(p) / lever : 0.0;
        const double r = nq[i].dot(sim.apply(x[i]) - q[i]);
        ata += row * row.transpose();
        atb -= row * r;
      }
      ata.diagonal().array() += 1e-9 * ata.trace() + 1e-12;
      if (!with_scale) ata(6, 6) += 1.0;
      const Eigen::Matrix<double, 7, 1> d = ata.ldlt().solve(atb);
      if (!d.allFinite()) break;
      Vec3d omega = d.head<3>() / lever;
      if (omega.norm() > 0.2) omega *= 0.2 / omega.norm();  // a linearised step is trusted to ~11 degrees
      const Vec3d tau = d.segment<3>(3);
      const double sigma = with_scale ? d[6] / lever : 0.0;
      Mat3d rw = Mat3d::Identity();
      if (omega.norm() > 0) rw = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
      Similarity next;
      next.s = sim.s * (1 + sigma);
      next.r = rw * sim.r;
      next.t = ctr + (1 + sigma) * (rw * (sim.t - ctr)) + tau;
      if (next.s < 0.8 * s0 || next.s > 1.25 * s0) {
        const double f = std::clamp(next.s, 0.8 * s0, 1.25 * s0) / next.s;
        next.s *= f;
        next.t = ctr + f * (next.t - ctr);
      }
      double move = 0;
      for (const Vec3d& p : x) move = std::max(move, (next.apply(p) - sim.apply(p)).norm());
      sim = next;
      pair_up();
      c_iterations = it + 1;
      if (move < 1e-6 * res.height) break;
    }
    // Robust score: distances capped at 10 % of the height.
    double score = 0, ss = 0;
    for (double di : dist) {
      const double capped = std::min(di, 0.1 * res.height);
      score += capped * capped;
      ss += di * di;
    }
    c.sim = sim;
    c.iterations = c_iterations;
    c.score = score;
    c.rms = std::sqrt(ss / double(dist.size()));
    // A candidate whose left markers lie to the mesh's left beats any that has them mirrored or
    // turned sideways: the summed left-minus-right direction must be within 45 degrees of the
    // mesh's left. A majority vote alone accepted a quarter turn when the clip's arms were in a
    // different pose (a T-posed BVH on an A-posed mesh put the hands on the face and the back).
    Vec3d side_dir = Vec3d::Zero();
    for (auto [l, r] : pairs) {
      const Vec3d lr = sim.r * (x[l] - x[r]);
      c.sides_correct += lr.dot(mesh_left) > 0;
      side_dir += lr - lr.dot(up) * up;
    }
    const bool sided = pairs.empty() || (2 * c.sides_correct > pairs.size() && side_dir.norm() > 0 &&
                                         side_dir.normalized().dot(mesh_left) > std::cos(std::numbers::pi / 4));
    if ((sided && !best_sided) || (sided == best_sided && c.score < best.score - 1e-12 * res.height * res.height)) {
      best = c;
      best_sided = sided;
    }
  }
  res.scale = best.sim.s;
  res.rotation = best.sim.r;
  res.translation = best.sim.t;
  res.rms = best.rms;
  res.heading_deg = best.heading;
  res.side_pairs = pairs.size();
  res.side_pairs_correct = best.sides_correct;
  if (!pairs.empty() && !best_sided)
    res.warnings.push_back("no heading put the left markers on the mesh's left: check --mesh-front");
  res.iterations = best.iterations;

  // Snap, nearest first; a marker whose nearest vertex is taken gets the nearest free one.
  // Once the heading is sided, a marker named left (right) snaps onto the mesh's left (right)
  // half: a clip standing with its feet together, on a mesh with its legs apart, otherwise puts
  // both legs' markers on one leg.
  res.target_triangles = tg.file_tris;
  res.markers.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) res.markers[k].name = names[k];
  std::vector<std::optional<HalfSpace>> side(used.size());
  if (!pairs.empty() && best_sided) {
    const double mid = mesh_c.dot(mesh_left);
    for (std::size_t i = 0; i < used.size(); ++i) {
      const int s = side_key(std::string(names[used[i]])).second;
      if (s != 0) side[i] = HalfSpace{s * mesh_left, s * mid};
    }
  }
  std::vector<Vec3d> placed(used.size());
  for (std::size_t i = 0; i < used.size(); ++i) placed[i] = best.sim.apply(x[i]);
  if (opt.interior_points && opt.parents.size() == points.size()) {
    // The skeleton among the used markers: an unused parent hands over to its nearest used ancestor.
    std::vector<int> used_of(points.size(), -1);
    for (std::size_t i = 0; i < used.size(); ++i) used_of[used[i]] = int(i);
    std::vector<int> parent(used.size(), -1);
    for (std::size_t i = 0; i < used.size(); ++i) {
      auto in_range = [&](int a) { return a >= 0 && std::size_t(a) < points.size(); };
      int a = opt.parents[used[i]];
      for (std::size_t hops = 0; in_range(a) && used_of[std::size_t(a)] < 0 && hops < points.size(); ++hops)
        a = opt.parents[std::size_t(a)];
      parent[i] = in_range(a) ? used_of[std::size_t(a)] : -1;
    }
    for (const LimbSwing& w : swing_limbs(tg, grid, placed, parent, res.height))
      res.swings.push_back({used[w.joint], w.rotation});
  }
  std::vector<std::pair<double, std::size_t>> order;
  std::vector<std::uint32_t> nearest(used.size());
  for (std::size_t i = 0; i < used.size(); ++i) {
    const Vec3d& p = placed[i];
    nearest[i] = grid.nearest(p, nullptr, side[i] ? &*side[i] : nullptr);
    if (nearest[i] == kInvalidIndex) side[i].reset(), nearest[i] = grid.nearest(p);  // a one-sided mesh
    order.push_back({(tg.pos[nearest[i]] - p).norm(), i});
  }
  std::sort(order.begin(), order.end());
  std::vector<std::uint8_t> taken(tg.pos.size(), 0);
  const double too_far = opt.too_far_fraction * res.height;
  for (auto [d0, i] : order) {
    MappedMarker& m = res.markers[used[i]];
    const Vec3d& p = placed[i];
    std::uint32_t v = nearest[i];
    if (taken[v]) {
      m.shared_vertex = true;
      v = grid.nearest(p, &taken, side[i] ? &*side[i] : nullptr);
      if (v == kInvalidIndex) v = grid.nearest(p, &taken);
    }
    taken[v] = 1;
    m.used = true;
    m.aligned = p.cast<float>();
    m.vertex = tg.to_file[v];
    m.distance = float((tg.pos[v] - p).norm());
    m.too_far = m.distance > too_far;
  }
  for (const MappedMarker& m : res.markers) {
    if (!m.used) res.warnings.push_back(m.name + ": not valid in the frame, left out of the map");
    if (m.shared_vertex) res.warnings.push_back(m.name + ": its nearest vertex went to another marker");
    if (m.too_far) res.warnings.push_back(m.name + ": " + std::to_string(m.distance) + " from the surface (too far)");
  }
  return res;
}

}  // namespace boneless::markers
