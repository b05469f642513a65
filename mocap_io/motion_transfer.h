// Motion transfer of a marker cloud onto a character's proportions (issue 15, "Retargeting").
//
// Pinning a character's skin to another person's raw markers forces the difference in proportions
// into the mesh (on CMU 85_02 played on the MakeHuman body, one edge stretched 42x whatever the
// energy). Production solvers retarget motion, not positions; this does so by deformation transfer
// of the markers' own graph (Sumner & Popovic 2004 on a point graph, with ARAP's rotation fit):
//
//   calibration  the subject's markers in the alignment frame c (model space, after the
//                Retargeter's similarity) and, over `samples` frames of the clip, how rigidly each
//                pair of markers moves: markers on one bone keep their distance. Each marker's
//                neighbours are the pairs that moved most rigidly (std of the distance, ties broken
//                by distance); each edge is weighted 1 / (std + floor)^2.
//   per frame    each marker's rotation R_i is the weighted Kabsch fit of its neighbours' offsets
//                p_j(c) - p_i(c) onto p_j(t) - p_i(t); the character's markers then solve
//                   min_q  sum_i sum_{j in N(i)} w_ij |(q_j - q_i) - R_i (r_j - r_i)|^2
//                        + mu sum_{valid i} |q_i - p_i(t)|^2
//                with r the character's rest anchors (its proportions) and a weak pull mu to the
//                subject's positions that fixes the translation (the first term does not see it).
//
// In the alignment frame the targets are the rest anchors exactly (R_i = I); elsewhere the
// character's marker graph moves as the subject's did since frame c, with the character's edge
// lengths, so the targets are reachable up to the joints' bending. A marker invalid this frame
// gets no pull and a rotation from its neighbours; it stays invalid for the solver.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::mocap {

struct MotionTransferOptions {
  int neighbours = 6;              // per marker, the most rigidly moving partners
  int samples = 64;                // clip frames (evenly spaced) the rigidity is measured on
  double rigid_floor = 0.004;      // std floor in the weights, fraction of the anchors' extent
  double distance_tiebreak = 0.02; // rest distance's share of the neighbour score
  double pull = 1e-3;              // mu, relative to the mean weighted degree
  int refine_rounds = 0;           // neighbours re-chosen by the transfer's own residual (see the .cpp)
};

// One frame of subject markers in model space.
struct MarkerSample {
  std::vector<Vec3f> positions;
  std::vector<std::uint8_t> valid;
};

class MotionTransfer {
 public:
  // rest: the character's anchors (one per marker, model space); calibration: the subject in the
  // alignment frame (same order; markers invalid there take no part in rotation fits); samples:
  // frames for the rigidity statistics (may include the calibration frame). Throws
  // std::invalid_argument when the sizes differ.
  MotionTransfer(std::span<const Vec3f> rest, const MarkerSample& calibration, std::span<const MarkerSample> samples,
                 MotionTransferOptions options = {});

  // Replaces `targets` (the subject's markers this frame, model space, flagged by `valid`) by the
  // character's. With fewer than 3 valid calibrated markers the targets are left as they are
  // (returns false). Never produces a non-finite target from finite input.
  bool apply(std::span<Vec3f> targets, std::span<const std::uint8_t> valid);

  std::size_t marker_count() const { return rest_.size(); }
  // Neighbours of marker i (indices), and the edges' weights, as calibrated.
  const std::vector<std::uint32_t>& neighbours(std::size_t i) const { return nbr_[i]; }
  const std::vector<double>& weights(std::size_t i) const { return w_[i]; }

 private:
  // Per marker, its rotation since calibration (ok: valid this frame); see the header comment.
  void fit_rotations(std::span<const Vec3d> p, std::span<const std::uint8_t> ok, std::vector<Mat3d>& rot) const;
  // Neighbours and weights from a non-rigidity per ordered pair (n x n, row i: marker i's view).
  void choose_neighbours(const std::vector<double>& misfit, const MotionTransferOptions& options, double floor);

  std::vector<Vec3d> rest_, calib_;
  std::vector<std::uint8_t> calib_valid_;
  std::vector<std::vector<std::uint32_t>> nbr_;
  std::vector<std::vector<double>> w_;
  double pull_ = 0.0;
};

}  // namespace boneless::mocap
