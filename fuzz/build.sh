#!/bin/sh
# Builds the libFuzzer targets, one per reader (C3D, BVH, OBJ, PLY, OFF, glTF, rig file, marker
# map, live QTM packets), with clang, ASan and UBSan (findings abort):
#   fuzz/build.sh [OUT_DIR]     -> OUT_DIR/{c3d,bvh,obj,ply,off,gltf,rig,marker_map,qtm}_fuzz (default build-fuzz/)
# The same project (fuzz/CMakeLists.txt) is built by the test suite, whose `fuzz` label runs each
# for BONELESS_FUZZ_SECONDS (60 s by default; tests/fuzz/CMakeLists.txt). Needs clang and libclang-rt-14-dev (scripts/install-deps.sh installs them).
# A long run, e.g. an hour on the C3D reader (the corpus folder is kept and grows):
#   fuzz/run.sh build-fuzz/c3d_fuzz 3600 /tmp/c3d_corpus
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-"$ROOT/build-fuzz"}
cmake -S "$ROOT/fuzz" -B "$OUT" -DCMAKE_CXX_COMPILER="${CXX:-clang++}" -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$OUT" -j"$(nproc)"
echo "built $OUT/{c3d,bvh,obj,ply,off,gltf,rig,marker_map,qtm}_fuzz"
