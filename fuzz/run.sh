#!/bin/sh
# One libFuzzer run: fuzz/run.sh FUZZER SECONDS [CORPUS_DIR]
# The corpus (default: a folder beside the fuzzer, kept between runs) is seeded from
# fuzz/seeds/<reader>/ and, when the data folder exists ($BONELESS_DATA or ../shared/data), from
# its files of that format under 64 KB. Prints libFuzzer's final line (executions, coverage);
# exits non-zero on a finding (the crashing input is left in the corpus folder's parent).
set -eu
FUZZER=$1
SECONDS_=$2
NAME=$(basename "$FUZZER" _fuzz)
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CORPUS=${3:-"$(dirname "$FUZZER")/corpus_$NAME"}
mkdir -p "$CORPUS"
CORPUS=$(cd "$CORPUS" && pwd)
FUZZER=$(cd "$(dirname "$FUZZER")" && pwd)/$(basename "$FUZZER")
if [ -d "$ROOT/fuzz/seeds/$NAME" ]; then cp -n "$ROOT/fuzz/seeds/$NAME"/* "$CORPUS"/ 2>/dev/null || true; fi
DATA=${BONELESS_DATA:-"$ROOT/../shared/data"}
case "$NAME" in
  c3d) EXT=c3d ;; bvh) EXT=bvh ;; obj) EXT=obj ;; ply) EXT=ply ;; off) EXT=off ;; gltf) EXT=gl* ;;
  *) EXT="" ;;
esac
if [ -n "$EXT" ] && [ -d "$DATA" ]; then
  find "$DATA" -iname "*.$EXT" -size -64k -type f -exec cp -n {} "$CORPUS"/ \; 2>/dev/null || true
fi
cd "$(dirname "$CORPUS")"
exec "$FUZZER" -max_total_time="$SECONDS_" -max_len=65536 -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 \
  -artifact_prefix="$(pwd)/${NAME}_" "$CORPUS"
