// Boundary settling after the chapter-7 segmentation (see refine.h): iterated conditional
// modes on the cut cost, then one connected region per label.
#include "offline/shuffler/refine.h"

#include <algorithm>
#include <unordered_map>

namespace boneless::shuffler {

std::vector<std::uint32_t> renumber(const std::vector<std::uint32_t>& labels, std::size_t* count) {
  std::unordered_map<std::uint32_t, std::uint32_t> map;
  std::vector<std::uint32_t> out(labels.size());
  for (std::size_t f = 0; f < labels.size(); ++f) {
    auto [it, fresh] = map.try_emplace(labels[f], static_cast<std::uint32_t>(map.size()));
    out[f] = it->second;
  }
  if (count) *count = map.size();
  return out;
}

std::vector<std::uint32_t> refine_boundaries(const FaceGraph& g, const std::vector<double>& w,
                                             std::vector<std::uint32_t> labels, int passes,
                                             double min_area_fraction) {
  const std::size_t n = g.face_count;
  for (int pass = 0; pass < passes; ++pass) {
    std::size_t moved = 0;
    for (std::uint32_t f = 0; f < n; ++f) {
      std::uint32_t cand[4];
      int nc = 0;
      cand[nc++] = labels[f];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t h = g.neighbour[3 * f + k];
        if (h == kInvalidIndex) continue;
        std::uint32_t l = labels[h];
        if (std::find(cand, cand + nc, l) == cand + nc) cand[nc++] = l;
      }
      if (nc == 1) continue;
      double best = 0;
      std::uint32_t pick = labels[f];
      for (int c = 0; c < nc; ++c) {
        double cost = 0;
        for (int k = 0; k < 3; ++k) {
          std::uint32_t h = g.neighbour[3 * f + k];
          if (h != kInvalidIndex && labels[h] != cand[c]) cost += w[3 * f + k];
        }
        if (c == 0 || cost < best - 1e-12 * (best + 1e-30)) best = cost, pick = cand[c];
      }
      if (pick != labels[f]) {
        labels[f] = pick;
        ++moved;
      }
    }
    if (moved == 0) break;
  }
  // One connected region per label: split, then absorb small islands.
  std::vector<std::uint32_t> comp(n, kInvalidIndex);
  std::vector<double> comp_area;
  std::vector<std::uint32_t> comp_label;
  double total = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    total += g.samples.area[s];
    if (comp[s] != kInvalidIndex) continue;
    auto id = static_cast<std::uint32_t>(comp_area.size());
    comp_area.push_back(0);
    comp_label.push_back(labels[s]);
    std::vector<std::uint32_t> q(1, s);
    comp[s] = id;
    for (std::size_t h = 0; h < q.size(); ++h) {
      std::uint32_t f = q[h];
      comp_area[id] += g.samples.area[f];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t o = g.neighbour[3 * f + k];
        if (o != kInvalidIndex && comp[o] == kInvalidIndex && labels[o] == labels[f]) {
          comp[o] = id;
          q.push_back(o);
        }
      }
    }
  }
  // Largest region of each label keeps it; other regions of a label become labels of their own
  // unless small, in which case they join their longest-border neighbour (repeated until stable).
  std::unordered_map<std::uint32_t, std::uint32_t> largest;
  for (std::uint32_t c = 0; c < comp_area.size(); ++c) {
    auto it = largest.find(comp_label[c]);
    if (it == largest.end() || comp_area[c] > comp_area[it->second]) largest[comp_label[c]] = c;
  }
  std::vector<std::uint32_t> region(comp_area.size());
  for (std::uint32_t c = 0; c < comp_area.size(); ++c) region[c] = c;
  auto find = [&](std::uint32_t c) {
    while (region[c] != c) c = region[c] = region[region[c]];
    return c;
  };
  std::vector<double> region_area = comp_area;
  for (int round = 0; round < 8; ++round) {
    std::unordered_map<std::uint64_t, double> border;
    for (std::uint32_t f = 0; f < n; ++f)
      for (int k = 0; k < 3; ++k) {
        std::uint32_t h = g.neighbour[3 * f + k];
        if (h == kInvalidIndex) continue;
        std::uint32_t a = find(comp[f]), b = find(comp[h]);
        if (a != b) border[(std::uint64_t(a) << 32) | b] += g.edge_length[3 * f + k];
      }
    std::unordered_map<std::uint32_t, std::pair<std::uint32_t, double>> best;
    for (auto& [key, len] : border) {
      auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
      bool stray = largest[comp_label[a]] != a;
      if (!(region_area[a] < min_area_fraction * total || (stray && region_area[a] < 0.25 * min_area_fraction * total)))
        continue;
      auto& bb = best[a];
      if (len > bb.second) bb = {b, len};
    }
    if (best.empty()) break;
    std::vector<std::uint32_t> order;
    for (auto& [a, bb] : best) order.push_back(a);
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return region_area[x] < region_area[y]; });
    bool changed = false;
    for (std::uint32_t a : order) {
      std::uint32_t ra = find(a), rb = find(best[a].first);
      if (ra == rb || ra != a) continue;
      region[ra] = rb;
      region_area[rb] += region_area[ra];
      changed = true;
    }
    if (!changed) break;
  }
  std::vector<std::uint32_t> out(n);
  for (std::uint32_t f = 0; f < n; ++f) out[f] = find(comp[f]);
  return renumber(out);
}

}  // namespace boneless::shuffler
