#!/usr/bin/env bash
# README command 1: installs the packages, builds, and runs the main job on the bundled
# default character (a generated humanoid), writing its outputs to ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
./build/cli/boneless generate humanoid --vertices 50000 -o out/humanoid.glb --markers out/humanoid.markers.json
./build/cli/boneless inspect out/humanoid.glb
