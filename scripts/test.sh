#!/usr/bin/env bash
# README command 2: installs the packages, builds (Release), runs the whole test suite.
#   --sanitize   also builds ./build-asan with ASan+UBSan and runs the suite there
# Tests on ../shared/data (label `real`) skip themselves when that folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
for a in "$@"; do
  case "$a" in
    --sanitize) sanitize=1 ;;
    *) echo "test.sh: unknown option $a" >&2; exit 2 ;;
  esac
done
scripts/install-deps.sh
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d /tmp/boneless-xdg.XXXXXX)}
chmod 700 "$XDG_RUNTIME_DIR"
scripts/build.sh
(cd build && ctest --output-on-failure -j2 --timeout 900)
if [ "$sanitize" -eq 1 ]; then
  BONELESS_BUILD_DIR=build-asan BONELESS_BUILD_TYPE=RelWithDebInfo scripts/build.sh -DBONELESS_SANITIZE=ON -DBONELESS_BUILD_BENCHMARKS=OFF
  (cd build-asan && ctest --output-on-failure -j2 --timeout 1800)
fi
