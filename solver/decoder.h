// The per-frame decoder (dissertation chapter 6, "vertex split and optimization"): markers go to
// their targets, the remaining base vertices follow the best rigid fit of the markers, the
// levels below the optimisation level are replayed (each vertex from its stored ring), Gauss-
// Newton with line search runs on the optimisation level's own encoding, and the remaining
// levels are replayed to full resolution. Levels are dispatched on the thread pool.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "solver/internal/gauss_newton.h"
#include "solver/rig.h"

namespace boneless {
class ThreadPool;
}

namespace boneless::solver {

class ArapSolver;

// The energy the optimisation level and the full-resolution pass minimise (issue 15).
// - kArap (the default): as-rigid-as-possible at the optimisation level (factored once, rotations
//   fitted per iteration, warm-started), the mean-value encoding replayed to full resolution
//   for the detail, then ARAP iterations at full resolution (a factored global solve on meshes
//   up to kArapFullMaxVertices; above that the G sweeps below). Rotation-aware: it does not fold
//   where eq. 6.3's G has folds in its own minimum (the camel edit, CMU 85_02).
// - kMeanValue: eq. 6.3's G by Gauss-Newton at the optimisation level and G sweeps at full
//   resolution (the chapter as written; sessions 1-6; the default until issue 15: it folds on the
//   camel edit, CesiumMan and 85_02 where kArap does not, and is about 3x faster).
enum class ShapeEnergy : std::uint8_t { kArap, kMeanValue };

struct DecoderSettings {
  unsigned threads = 1;  // total threads, the caller included (1 = no pool)
  ShapeEnergy energy = ShapeEnergy::kArap;
  // kArap: local-global iterations at the optimisation level per frame (< 0: a budget of
  // kArapBudget vertex steps, 3 to 20) and at full resolution (< 0: kArapFullBudget vertex steps,
  // 2 to 16, on meshes up to kArapFullMaxVertices; 0: none).
  int arap_iterations = -1;
  int arap_full_iterations = -1;
  // kArap: robust markers. A held marker whose target sits farther than this (fraction of the
  // bounding-box diagonal) from where its neighbours at the optimisation level would put it
  // pulls no harder than that (a Huber penalty; see ArapSolver::set_robust_misfit), so a target
  // the character cannot reach (another person's proportions, a marker off the skin) does not
  // stretch it. The report lists such markers. 0: every valid marker held exactly.
  double soft_misfit = 0.0;
  // max_iterations < 0: a fixed budget of kGaussNewtonBudget optimisation-level vertex steps
  // per frame, at least 3 and at most 30 steps: 3 from about 45K vertices up (the cost of a step
  // grows with the level), up to 30 on small characters, where the fixed-Hessian steps converge
  // slowly on large poses and cost little (measured on CesiumMan with 30 % of the markers
  // dropped: mean error 2.56 % with 3 steps, 1.98 % with 20).
  GaussNewtonOptions gauss_newton{.max_iterations = -1, .relative_tolerance = 2e-3};
  bool warm_start = true;    // also try the previous frame's pose as the Gauss-Newton start
  bool full_energy = false;  // compute the full-resolution G for the report (costs about one level pass)
  // Gauss-Seidel sweeps v_i <- F_i(V) with the full-resolution encoding after the last level,
  // over a greedy colouring of the mesh (so parallel and deterministic): they damp the error that
  // vertex splits leave (about one level pass each; each sweep roughly halves G). After each
  // sweep every held marker's own residual is moved onto its neighbourhood (see
  // attach_marker_neighbourhoods), which the sweep itself cannot see. < 0: a fixed budget of
  // kRelaxBudget vertex updates per frame, at least 2 and at most kMaxRelaxSweeps: 2 from 60K
  // vertices up (real time at 100K), 12 at 10K, 32 below 4K. With the markers attached, more
  // sweeps keep helping (CesiumMan mean error 0.236 % with 8, 0.189 % with 32; the camel's limb
  // edit 4 folded triangles with 8, 2 with 32); before, they grew spikes at the markers.
  int relax_sweeps = -1;
  double relax_damping = 1.0;  // 1 = plain Gauss-Seidel
};

inline constexpr double kRelaxBudget = 120000.0;
inline constexpr int kMaxRelaxSweeps = 32;
inline constexpr double kGaussNewtonBudget = 4800.0;
inline constexpr double kArapBudget = 9000.0;
inline constexpr double kArapFullBudget = 20000.0;
inline constexpr std::size_t kArapFullMaxVertices = 40000;

struct FrameReport {
  double energy = -1.0;             // G / diagonal^2 at full resolution; -1 when not computed
  double energy_opt = 0.0;          // G / diagonal^2 at the optimisation level after Gauss-Newton
  double energy_opt_initial = 0.0;  // same, before Gauss-Newton (or ARAP)
  int iterations = 0;               // accepted Gauss-Newton steps, or ARAP iterations at the optimisation level
  int full_iterations = 0;          // ARAP iterations at full resolution
  int line_search_steps = 0;
  double ms_place = 0, ms_coarse = 0, ms_optimise = 0, ms_fine = 0, ms_energy = 0, ms_total = 0;
  std::uint32_t markers_fixed = 0;  // markers held at their targets this frame
  std::uint32_t markers_free = 0;   // markers invalid or non-finite, solved as free vertices
  std::uint32_t markers_soft = 0;   // held markers that gave way (soft_misfit): their targets were not met
  std::vector<float> marker_miss;   // per marker: distance of its vertex from its target (0 when free)
  bool warm_started = false;        // the previous pose was the better start
  bool fell_back = false;           // the solve failed; positions are the last good pose
  std::string reason;               // why it fell back
};

class Decoder {
 public:
  // Builds the per-frame state: factors the optimisation level's fixed Hessian (see
  // gauss_newton.h). The rig must have come from bake_rig or load_rig.
  explicit Decoder(std::shared_ptr<const Rig> rig, DecoderSettings settings = {});
  ~Decoder();
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;

  // Decodes one frame. targets: one model-space position per marker (rig order); valid: one
  // flag per marker, or empty for all valid. Markers flagged invalid or with a non-finite target
  // are free vertices this frame. Never throws and never produces NaN: on failure (wrong counts,
  // no usable marker, a non-finite result) the last good pose is kept and the report says
  // fell_back. The returned report stays valid until the next decode.
  const FrameReport& decode(std::span<const Vec3f> targets, std::span<const std::uint8_t> valid = {});

  // The current pose in the file mesh's vertex order (rig mesh vertex count).
  std::span<const Vec3f> positions() const { return out_; }
  // The current pose on the welded vertices (double precision).
  std::span<const Vec3d> welded_positions() const { return last_good_; }
  const FrameReport& report() const { return report_; }
  const Rig& rig() const { return *rig_; }

  // Forgets the previous frame (warm start) and returns to the rest pose.
  void reset();
  // Changes DecoderSettings::soft_misfit from the next frame on (kArap; no effect on kMeanValue).
  void set_soft_misfit(double fraction_of_diagonal);
  const DecoderSettings& settings() const { return settings_; }

  // Normalised full-resolution G of welded positions (every vertex's term, markers' included).
  double full_energy(std::span<const Vec3d> welded);

 private:
  void replay(const EncodedSet& level);
  int relax_sweeps() const;         // the sweeps this decoder runs (settings or the budget)
  int gauss_newton_steps() const;   // the most Gauss-Newton steps per frame (settings or the budget)
  int arap_iterations() const;
  int arap_full_iterations() const;
  bool optimise_arap(const Mat3d& dr, const Vec3d& dt, std::span<const Vec3d> goal);
  void run_split(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body);
  void relax(int sweeps);
  void build_marker_neighbourhoods();
  void attach_marker_neighbourhoods();  // after each sweep
  const EncodedSet& full_encoding();
  void fall_back(const std::string& reason);

  std::shared_ptr<const Rig> rig_;
  DecoderSettings settings_;
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<GaussNewtonSolver> gn_;
  std::unique_ptr<ArapSolver> arap_, arap_full_;  // kArap: optimisation level, full resolution
  std::unique_ptr<EncodedSet> full_;
  std::vector<float> relax_weight_;  // per full-resolution entry: 1 / max(1, sensitivity)
  struct RelaxSet {
    EncodedSet set;             // full-resolution encodings of one colour, by vertex id
    std::vector<float> weight;  // relax weight per entry
  };
  std::vector<RelaxSet> relax_sets_;  // Gauss-Seidel colours (see full_encoding)
  // The vertices a held marker's residual is moved onto: per vertex (CSR over attach_vertices_),
  // (marker index, weight) pairs; and this sweep's residual per marker.
  std::vector<std::uint32_t> attach_vertices_, attach_offsets_;
  std::vector<std::pair<std::uint32_t, float>> attach_;
  std::vector<Vec3d> marker_residual_;
  // x_: the pose being decoded; last_good_: the last good (shown) pose, kept for a fall-back and
  // the warm start; trial_: the warm-start candidate (optimisation-level vertices only).
  std::vector<Vec3d> x_, last_good_, trial_;
  std::vector<std::uint8_t> vertex_fixed_;  // per welded vertex, this frame
  std::vector<std::vector<std::uint32_t>> base_nearest_;  // per base vertex: markers by rest distance
  Mat3d prev_r_ = Mat3d::Identity();
  Vec3d prev_t_ = Vec3d::Zero();
  std::vector<Vec3f> out_;
  std::vector<std::uint8_t> fixed_;
  bool have_previous_ = false;
  FrameReport report_;
};

}  // namespace boneless::solver
