#!/usr/bin/env bash
# Accuracy harness over the skinned glTF samples (issue: measured animation accuracy against
# ground truth). For CesiumMan, Fox and RiggedSimple and K = 20, 40, 80 suggested markers, runs
#   boneless accuracy GLB --markers K --json
# (boneless decode and the Laplacian baseline on every frame at 30 fps), then K = 40 with 10 %
# and 30 % of the markers dropped. Writes one JSON per run and a summary table.
#
# Usage: benchmarks/accuracy.sh [OUT_DIR]   (default: accuracy-results)
#   BONELESS=path/to/boneless   the executable (default: build/cli/boneless)
#   BONELESS_DATA=path          the shared data folder (default: ../shared/data beside the repo)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
exe="${BONELESS:-$here/build/cli/boneless}"
data="${BONELESS_DATA:-$here/../shared/data}"
out="${1:-accuracy-results}"
[ -x "$exe" ] || { echo "accuracy.sh: no boneless executable at $exe (set BONELESS)" >&2; exit 2; }
mkdir -p "$out"

run() {  # name glb markers drop
  local name="$1" glb="$2" k="$3" drop="$4"
  local json="$out/${name}_k${k}_drop${drop}.json"
  "$exe" accuracy "$glb" --markers "$k" --drop "$drop" --json -o "$json" > /dev/null
  python3 - "$json" "$name" "$k" "$drop" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
b, l = j["boneless"], j.get("laplacian", {})
print(f"{sys.argv[2]:<13} K={sys.argv[3]:<3} drop={float(sys.argv[4]):.0%}  frames={j['frames']:<4} "
      f"boneless mean {b['mean_error_pct']:.3f}% max {b['max_error_pct']:.3f}% | "
      f"laplacian mean {l.get('mean_error_pct', float('nan')):.3f}% max {l.get('max_error_pct', float('nan')):.3f}% | "
      f"boneless better on {j.get('frames_boneless_better_than_laplacian', 0)}/{j['frames']} frames, "
      f"{b['ms_per_frame']:.2f} ms/frame")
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
