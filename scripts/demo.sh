#!/usr/bin/env bash
# README command 1: installs the packages, builds, and runs the main job on the bundled
# default: the bundled MakeHuman body driven by the CMU 85_02 marker capture, baked and played in a window
# when a display exists, else rendered to out/demo.mp4. Extra arguments go to `boneless demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d /tmp/boneless-xdg.XXXXXX)}
chmod 700 "$XDG_RUNTIME_DIR"
./build/cli/boneless demo -o out "$@"
