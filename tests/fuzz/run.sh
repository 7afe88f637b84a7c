#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# libFuzzer (Debian's clang) on the image loader, the case parser, the bundle reader and
# merge's shard reader, each for a bounded time, with AddressSanitizer and UBSan. It
# builds outside the source tree, in $HILBENCH_FUZZ_DIR (default ~/.cache/hilbench/fuzz),
# where the corpus grows in corpus-*; a crash is left there as crash-* and fails the run.
#   tests/fuzz/run.sh [SECONDS per target, default 60]
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${HILBENCH_FUZZ_DIR:-$HOME/.cache/hilbench/fuzz}
mkdir -p "$out"
if ! command -v clang++ >/dev/null; then
  echo "run.sh: installing clang (libFuzzer) from Debian's packages" >&2
  apt-get install -y -qq --no-install-recommends clang >/dev/null
fi
cmake -S "$root/tests/fuzz" -B "$out" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DHIL_SOURCE_DIR="$root" >/dev/null
ninja -C "$out" >/dev/null
for t in image case bundle merge; do
  mkdir -p "$out/corpus-$t"
  echo "fuzzing $t for $seconds s"
  (cd "$out" && "$out/fuzz_$t" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
     "$out/corpus-$t" "$root/tests/fuzz/corpus/$t")
done
