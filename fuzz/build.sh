#!/bin/sh
# Builds the libFuzzer targets (clang, not part of the default build):
#   fuzz/build.sh [OUT_DIR]         -> OUT_DIR/c3d_fuzz, OUT_DIR/bvh_fuzz (default build-fuzz/)
# Run, with a corpus copied outside the repository, e.g.:
#   mkdir -p /tmp/c3d_corpus && find ../shared/data/c3d -iname '*.c3d' -size -400k -exec cp {} /tmp/c3d_corpus/ \;
#   build-fuzz/c3d_fuzz -max_total_time=240 -max_len=65536 -rss_limit_mb=2048 /tmp/c3d_corpus
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-"$ROOT/build-fuzz"}
mkdir -p "$OUT"
CXX=${CXX:-clang++}
FLAGS="-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -I$ROOT -I/usr/include/eigen3"
COMMON="$ROOT/core/error.cpp $ROOT/mocap_io/byte_source.cpp"
$CXX $FLAGS "$ROOT/fuzz/c3d_fuzz.cpp" "$ROOT/mocap_io/c3d_reader.cpp" $COMMON -o "$OUT/c3d_fuzz"
$CXX $FLAGS "$ROOT/fuzz/bvh_fuzz.cpp" "$ROOT/mocap_io/bvh_reader.cpp" "$ROOT/mocap_io/bvh_kinematics.cpp" $COMMON -o "$OUT/bvh_fuzz"
echo "built $OUT/c3d_fuzz $OUT/bvh_fuzz"
