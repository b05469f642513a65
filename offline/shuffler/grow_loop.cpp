// Chapter 7, section 7.1.1 "Part formation": a modified Lloyd iteration that needs no part
// count. Stage 1 collects unassigned units into connected potential parts and computes their
// hulls; stage 2 picks for every part a seed triangle close to its current hull (and, among
// those, the one deepest inside the part) and the seed hull, the tetrahedron of that triangle
// and the hull's centre; stage 3 grows all parts at once, always adding the unit of least
// insertion cost cost(P + v) (eq. 7.2) whose convexity error dist(P + v, C(P + v)) (eq. 7.1)
// stays under D_max; stage 4 repeats stages 2-3 until the parts stop changing and returns to
// stage 1 while triangles are left unassigned.
//
// Speed (a 100K-triangle mesh in seconds): the distances of eq. 7.1 are taken per unit (its
// area-weighted centroid and normal), hulls ignore points within 10 % of D_max of them (an
// epsilon-hull; the error it hides is at most that), and the queue is lazy: a unit is queued
// with its part's present cost as key and measured exactly only when it reaches the top.
#include "offline/shuffler/grow_loop.h"

#include <algorithm>
#include <memory>
#include <queue>

#include "offline/shuffler/growing_part.h"

namespace boneless::shuffler {
namespace {
// A measured unit is taken when its cost is within this of the best key still queued (the
// keys of unmeasured units are lower bounds); saves most re-measurements, order barely moves.
constexpr double kCostSlack = 0.002;

struct Seed {
  std::uint32_t unit = kInvalidIndex;
  Vec3d apex = Vec3d::Zero();
};

// Stage 2 for one part: `members` are its units, `dist` the distance of each unit to the
// part's current hull, `centre` the hull's centre. Among the units within `tolerance` of the
// closest, the deepest from the part's border wins; a part with no border (a whole closed
// component, the first potential part) starts from its extremity, the unit farthest from the
// hull's centre, so the first part is a limb or an end grown inwards, never a junction.
Seed choose_seed(const std::vector<std::uint32_t>& members, const std::vector<double>& dist, const Units& units,
                 const FaceSamples& us, const std::vector<std::int32_t>& owner, std::int32_t id,
                 const std::vector<bool>& open_unit, const Vec3d& centre, double tolerance,
                 std::vector<int>& depth_scratch) {
  std::vector<std::uint32_t> queue;
  for (std::uint32_t u : members) {
    bool border = open_unit[u];
    for (std::uint32_t v : units.neighbours[u])
      if (owner[v] != id) border = true;
    depth_scratch[u] = border ? 0 : -1;
    if (border) queue.push_back(u);
  }
  bool closed = queue.empty();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    std::uint32_t u = queue[head];
    for (std::uint32_t v : units.neighbours[u])
      if (owner[v] == id && depth_scratch[v] < 0) {
        depth_scratch[v] = depth_scratch[u] + 1;
        queue.push_back(v);
      }
  }
  double dmin = std::numeric_limits<double>::infinity();
  for (std::uint32_t u : members)
    if (us.area[u] > 0) dmin = std::min(dmin, dist[u]);
  Seed best;
  double best_score = -std::numeric_limits<double>::infinity();
  for (std::uint32_t u : members) {
    if (!(us.area[u] > 0) || dist[u] > dmin + tolerance) continue;
    double score = closed ? (us.centroid[u] - centre).squaredNorm() : depth_scratch[u] - dist[u] / tolerance;
    if (score > best_score) best_score = score, best.unit = u;
  }
  if (best.unit == kInvalidIndex) best.unit = members.front();
  best.apex = centre;
  return best;
}

}  // namespace

std::vector<std::uint32_t> grow_loop(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                     const FaceGraph& g, const Units& units, const SegmentOptions& opt,
                                     int* rounds_out, double progress_share) {
  const std::size_t nu = units.size();
  const double diag = g.diagonal > 0 ? g.diagonal : 1.0;
  const double dmax = opt.dmax;
  const double hull_tol = std::max(1e-7, 0.1 * dmax) * diag;
  const double seed_tolerance = 0.1 * dmax * diag;

  // One sample per unit: area-weighted centroid and normal; its largest triangle seeds it.
  FaceSamples us;
  us.centroid.resize(nu);
  us.normal.resize(nu);
  us.area.resize(nu);
  std::vector<std::uint32_t> seed_face(nu);
  std::vector<bool> open_unit(nu, false);
  for (std::uint32_t u = 0; u < nu; ++u) {
    Vec3d c = Vec3d::Zero(), n = Vec3d::Zero();
    double a = 0, best = -1;
    for (std::uint32_t f : units.faces[u]) {
      double fa = g.samples.area[f];
      c += fa * g.samples.centroid[f];
      n += fa * g.samples.normal[f];
      a += fa;
      if (!g.degenerate[f] && fa > best) best = fa, seed_face[u] = f;
      for (int k = 0; k < 3; ++k)
        if (g.neighbour[3 * f + k] == kInvalidIndex) open_unit[u] = true;
    }
    if (best < 0) seed_face[u] = units.faces[u].front();
    us.centroid[u] = a > 0 ? Vec3d(c / a) : g.samples.centroid[units.faces[u].front()];
    double len = n.norm();
    us.normal[u] = len > 0 ? Vec3d(n / len) : Vec3d::Zero();
    us.area[u] = len > 0 ? a : 0.0;
  }

  SharedFaceState state;
  state.part.assign(nu, -1);
  state.dist.assign(nu, 0.0);
  state.exit.assign(nu, kInvalidIndex);
  std::vector<std::int32_t> owner(nu, -1);
  std::vector<std::unique_ptr<GrowingPart>> parts;
  std::vector<Seed> seeds;
  std::vector<double> potential_dist(nu, 0.0);
  std::vector<int> depth(nu, -1);
  int rounds = 0;
  std::size_t assigned_units = 0;

  for (; rounds < opt.max_rounds; ++rounds) {
    // Stage 1: potential parts = connected components of unassigned units, with their hulls.
    std::vector<std::vector<std::uint32_t>> comps;
    std::vector<std::int32_t> comp_of(nu, -1);
    for (std::uint32_t s = 0; s < nu; ++s) {
      if (owner[s] >= 0 || comp_of[s] >= 0) continue;
      comps.emplace_back();
      auto& c = comps.back();
      comp_of[s] = static_cast<std::int32_t>(comps.size() - 1);
      c.push_back(s);
      for (std::size_t h = 0; h < c.size(); ++h)
        for (std::uint32_t v : units.neighbours[c[h]])
          if (owner[v] < 0 && comp_of[v] < 0) {
            comp_of[v] = comp_of[s];
            c.push_back(v);
          }
    }
    // Components too small to become a component of the result (merge.cpp absorbs those
    // anyway) are not made potential parts: they are flooded from their neighbours at the end.
    double total_area = 0;
    for (std::uint32_t u = 0; u < nu; ++u) total_area += us.area[u];
    comps.erase(std::remove_if(comps.begin(), comps.end(),
                               [&](const std::vector<std::uint32_t>& c) {
                                 double a = 0;
                                 for (std::uint32_t u : c) a += us.area[u];
                                 return parts.size() > 0 && a < opt.min_part_area * total_area;
                               }),
                comps.end());
    if (comps.empty() || parts.size() >= opt.max_parts) break;
    std::vector<Seed> new_seeds;
    for (std::size_t ci = 0; ci < comps.size() && parts.size() + new_seeds.size() < opt.max_parts; ++ci) {
      const auto& c = comps[ci];
      std::vector<Vec3d> pts;
      for (std::uint32_t u : c) pts.insert(pts.end(), units.points[u].begin(), units.points[u].end());
      ConvexHull hull(hull_tol);
      Vec3d centre = Vec3d::Zero();
      bool ok = hull.build(pts);
      if (ok) {
        centre = hull.centroid();
      } else {
        for (const Vec3d& p : pts) centre += p;
        centre /= static_cast<double>(std::max<std::size_t>(pts.size(), 1));
      }
      for (std::uint32_t u : c)
        potential_dist[u] = ok ? hull.exit_distance(us.centroid[u], us.normal[u], nullptr) : 0.0;
      new_seeds.push_back(choose_seed(c, potential_dist, units, us, comp_of, static_cast<std::int32_t>(ci), open_unit,
                                      centre, seed_tolerance, depth));
    }
    const std::size_t first_new = parts.size();
    for (const Seed& s : new_seeds) {
      parts.push_back(std::make_unique<GrowingPart>(static_cast<std::int32_t>(parts.size()), us, state, hull_tol, diag,
                                                    opt.alpha));
      seeds.push_back(s);
    }

    std::vector<std::int32_t> previous = owner;
    for (int it = 0; it < opt.max_reseeds; ++it) {
      // Stage 2: seeds of the grown parts from their own hulls (new parts have theirs).
      const std::size_t reseed = it > 0 ? parts.size() : first_new;
      std::vector<std::vector<std::uint32_t>> members(reseed);
      for (std::uint32_t u = 0; u < nu; ++u)
        if (owner[u] >= 0 && static_cast<std::size_t>(owner[u]) < reseed) members[owner[u]].push_back(u);
      for (std::size_t p = 0; p < reseed; ++p)
        if (!members[p].empty())
          seeds[p] = choose_seed(members[p], state.dist, units, us, owner, static_cast<std::int32_t>(p), open_unit,
                                 parts[p]->hull().centroid(), seed_tolerance, depth);
      // Reset all parts, then plant every seed.
      std::fill(owner.begin(), owner.end(), -1);
      std::fill(state.part.begin(), state.part.end(), -1);
      assigned_units = 0;
      std::vector<std::uint32_t> version(parts.size(), 0);
      struct Entry {
        double key;
        std::uint32_t part, unit, version;
        bool exact;
        bool operator<(const Entry& o) const { return key > o.key; }
      };
      std::priority_queue<Entry> queue;
      for (std::size_t p = 0; p < parts.size(); ++p) {
        std::uint32_t u = seeds[p].unit;
        if (u == kInvalidIndex || owner[u] >= 0) continue;  // two seeds in one unit: the later part stays empty
        Vec3d c[3];
        for (int k = 0; k < 3; ++k) c[k] = positions[triangles[seed_face[u]][k]].cast<double>();
        if (!parts[p]->seed(c, seeds[p].apex, std::span<const std::uint32_t>(&u, 1), units.points[u])) continue;
        owner[u] = static_cast<std::int32_t>(p);
        ++assigned_units;
        double key = parts[p]->cost();
        for (std::uint32_t v : units.neighbours[u])
          if (owner[v] < 0) queue.push({key, static_cast<std::uint32_t>(p), v, 0, false});
      }
      // Stage 3: grow, least insertion cost first.
      while (!queue.empty()) {
        Entry e = queue.top();
        queue.pop();
        if (owner[e.unit] >= 0) continue;
        GrowingPart& part = *parts[e.part];
        if (e.exact && e.version == version[e.part]) {
          // Measured on the part as it still is: take it.
        } else {
          auto ev = part.try_add(std::span<const std::uint32_t>(&e.unit, 1), units.points[e.unit]);
          part.rollback();
          if (ev.error > dmax) continue;
          if (!queue.empty() && ev.cost > queue.top().key + kCostSlack) {
            queue.push({ev.cost, e.part, e.unit, version[e.part], true});
            continue;
          }
        }
        auto ev = part.try_add(std::span<const std::uint32_t>(&e.unit, 1), units.points[e.unit]);
        if (ev.error > dmax) {
          part.rollback();
          continue;
        }
        part.commit();
        owner[e.unit] = static_cast<std::int32_t>(e.part);
        ++version[e.part];
        ++assigned_units;
        double key = ev.cost;
        for (std::uint32_t v : units.neighbours[e.unit])
          if (owner[v] < 0) queue.push({key, e.part, v, version[e.part], false});
      }
      if (opt.progress)
        opt.progress(progress_share * std::min(0.99, (rounds + static_cast<double>(assigned_units) / nu) /
                                                         std::max(1.0, rounds + 2.0)));
      // Stage 4: stop re-seeding once the parts no longer change (fewer than 1 % of the units
      // moved: with thousands of units, exact equality is rarely reached and buys nothing).
      std::size_t moved = 0;
      for (std::uint32_t u = 0; u < nu; ++u) moved += owner[u] != previous[u];
      previous = owner;
      if (moved * 100 <= nu) break;
    }
    if (assigned_units == nu) break;
  }
  ++rounds;
  // Past the part limit, flood what is left from the assigned neighbours.
  std::vector<std::uint32_t> queue;
  for (std::uint32_t u = 0; u < nu; ++u)
    if (owner[u] >= 0) queue.push_back(u);
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (std::uint32_t v : units.neighbours[queue[h]])
      if (owner[v] < 0) {
        owner[v] = owner[queue[h]];
        queue.push_back(v);
      }
  std::int32_t next = static_cast<std::int32_t>(parts.size());
  for (std::uint32_t u = 0; u < nu; ++u)
    if (owner[u] < 0) {
      owner[u] = next;
      std::vector<std::uint32_t> q(1, u);
      for (std::size_t h = 0; h < q.size(); ++h)
        for (std::uint32_t v : units.neighbours[q[h]])
          if (owner[v] < 0) {
            owner[v] = next;
            q.push_back(v);
          }
      ++next;
    }
  if (rounds_out) *rounds_out = rounds;
  std::vector<std::int32_t> remap(static_cast<std::size_t>(next), -1);
  std::vector<std::uint32_t> out(nu);
  std::uint32_t count = 0;
  for (std::uint32_t u = 0; u < nu; ++u) {
    auto& r = remap[owner[u]];
    if (r < 0) r = static_cast<std::int32_t>(count++);
    out[u] = static_cast<std::uint32_t>(r);
  }
  return out;
}

}  // namespace boneless::shuffler
