#!/usr/bin/env bash
# Accuracy harness over the skinned glTF samples (issue: measured animation accuracy against
# ground truth). For CesiumMan, Fox and RiggedSimple and K = 20, 40, 80 suggested markers, runs
#   accuracy_arap GLB --markers K --json      (boneless, Laplacian and CGAL ARAP on every frame)
# or, where the ARAP tool was not built (no CGAL),
#   boneless accuracy GLB --markers K --json  (boneless and Laplacian)
# at 30 fps, then K = 40 with 10 % and 30 % of the markers dropped. Writes one JSON per run and a
# summary table. The decoder runs with its default (player) settings; set RELAX=N to rerun with
# N full-resolution relaxation sweeps (a diagnosis of fine-level convergence).
#
# Usage: benchmarks/accuracy.sh [OUT_DIR]   (default: accuracy-results)
#   BONELESS=path/to/boneless        the executable (default: build/cli/boneless)
#   ACCURACY_ARAP=path/to/accuracy_arap  (default: build/benchmarks/accuracy_arap when present)
#   BONELESS_DATA=path               the shared data folder (default: ../shared/data beside the repo)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
exe="${BONELESS:-$here/build/cli/boneless}"
arap="${ACCURACY_ARAP:-$here/build/benchmarks/accuracy_arap}"
data="${BONELESS_DATA:-$here/../shared/data}"
out="${1:-accuracy-results}"
relax=()
[ -n "${RELAX:-}" ] && relax=(--relax-sweeps "$RELAX")
if [ -x "$arap" ]; then
  cmd=("$arap")
else
  [ -x "$exe" ] || { echo "accuracy.sh: no boneless executable at $exe (set BONELESS)" >&2; exit 2; }
  cmd=("$exe" accuracy)
fi
mkdir -p "$out"

run() {  # name glb markers drop
  local name="$1" glb="$2" k="$3" drop="$4"
  local json="$out/${name}_k${k}_drop${drop}.json"
  "${cmd[@]}" "$glb" --markers "$k" --drop "$drop" "${relax[@]}" --json -o "$json" > /dev/null
  python3 - "$json" "$name" "$k" "$drop" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
def m(key):
    x = j.get(key)
    if not x: return f"{key} -"
    return f"{key} mean {x['mean_error_pct']:.3f}% max {x['max_error_pct']:.2f}% folds {x.get('max_folds', 0)}"
n = j['frames']
print(f"{sys.argv[2]:<13} K={sys.argv[3]:<3} drop={float(sys.argv[4]):.0%} frames={n:<4} "
      f"{m('boneless')} | {m('laplacian')} | {m('arap')} | better than lap {j.get('frames_boneless_better_than_laplacian', 0)}/{n}"
      + (f", than arap {j['frames_boneless_better_than_arap']}/{n}" if 'arap' in j else "")
      + f" | {j['boneless']['ms_per_frame']:.2f} ms/frame")
PY
}

{
  for name in CesiumMan Fox RiggedSimple; do
    glb="$data/gltf/$name.glb"
    [ -f "$glb" ] || { echo "skipped $name: $glb not found"; continue; }
    for k in 20 40 80; do
      run "$name" "$glb" "$k" 0
    done
    run "$name" "$glb" 40 0.1
    run "$name" "$glb" 40 0.3
  done
} | tee "$out/summary.txt"
