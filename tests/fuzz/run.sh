#!/usr/bin/env bash
# Bounded fuzzing of mush's readers of outside input, run by `./mush.sh test` after ctest (and by
# `./mush.sh fuzz`). Builds the libFuzzer harnesses with clang, ASan and UBSan (a separate tree,
# build/fuzz, only the fuzz targets), then for each harness:
#   (a) replays the whole checked-in corpus (tests/corpus, every kind) through it;
#   (b) fuzzes it for MUSH_FUZZ_SECONDS (default 20) s, two at a time: the INI and TIFF readers
#       on raw bytes (seeded from their corpus), the DEM snapshot, LBM checkpoint and exchange
#       readers structure-aware (fuzz_*_edits: edits of a good file, h5_edits.hpp). Raw-byte
#       fuzzing of the three HDF5 readers finds bugs inside libhdf5 1.10 itself within seconds
#       (docs/reliability.md), so it is only replayed here; MUSH_FUZZ_RAW_HDF5=1 fuzzes it too.
# Fails on any crash, sanitizer report (UBSan halts on error), leak, out-of-memory or slow input.
#   tests/fuzz/run.sh               MUSH_FUZZ_SECONDS=60 tests/fuzz/run.sh
# Without clang: fails where CI is set (CI installs it: scripts/debian-packages.txt), skips with a
# message elsewhere. New inputs a run finds go to build/fuzz/work/<harness>/ (not checked in);
# a finding is written to build/fuzz/findings/ and printed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MUSH_FUZZ_BUILD:-$root/build/fuzz}"
seconds="${MUSH_FUZZ_SECONDS:-20}"
jobs="${MUSH_FUZZ_JOBS:-2}" # harnesses fuzzed at once (CI has 2 cores)

if ! command -v clang++ >/dev/null 2>&1 || ! command -v clang >/dev/null 2>&1; then
  if [ -n "${CI:-}" ]; then
    echo "mush fuzz: FAILED: clang/clang++ not found; CI must install clang, libclang-rt-14-dev" \
         "and libomp-dev (scripts/debian-packages.txt)" >&2
    exit 1
  fi
  echo "mush fuzz: skipped: clang not installed (apt-get install clang libclang-rt-14-dev libomp-dev)"
  exit 0
fi

t0=$(date +%s)
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
flags="-O1 -gline-tables-only -fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined"
# (Re)configure a fresh tree, or one configured by hand with other flags.
if [ ! -f "$build/build.ninja" ] || ! grep -q -- "-fno-sanitize-recover=undefined" "$build/CMakeCache.txt"; then
  if ! CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None \
      -DMUSH_FUZZ=ON -DMUSH_SANITIZE=ON "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" \
      >"$log" 2>&1; then
    cat "$log"; echo "mush fuzz: FAILED: configuring $build" >&2; exit 1
  fi
fi
if ! cmake --build "$build" --target mush_fuzzers -j "$jobs" >"$log" 2>&1; then
  cat "$log"; echo "mush fuzz: FAILED: building the fuzz harnesses" >&2; exit 1
fi
t_build=$(( $(date +%s) - t0 ))

export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
export OMP_NUM_THREADS=1
mkdir -p "$build/findings"
# harness:seed corpus kind (none: the edit fuzzers start from their good base file)
harnesses="ini:ini message:exchange snapshot:snapshot lbm_checkpoint:lbm tiff:tiff
  snapshot_edits:none lbm_checkpoint_edits:none message_edits:none"
fuzzed="ini:ini tiff:tiff snapshot_edits:none lbm_checkpoint_edits:none message_edits:none"
[ -n "${MUSH_FUZZ_RAW_HDF5:-}" ] && fuzzed="$fuzzed message:exchange snapshot:snapshot lbm_checkpoint:lbm"
n_harnesses=$(echo $harnesses | wc -w)
mapfile -t corpus < <(find "$root/tests/corpus" -mindepth 2 -type f | sort)
[ ${#corpus[@]} -ge 100 ] || { echo "mush fuzz: FAILED: only ${#corpus[@]} corpus files" >&2; exit 1; }

# (a) Replay: every corpus file through every harness, one run each.
t1=$(date +%s)
for hk in $harnesses; do
  h="${hk%%:*}"
  out="$build/findings/replay-$h.txt"
  if ! "$build/bin/fuzz_$h" -rss_limit_mb=2048 -timeout=20 \
      -artifact_prefix="$build/findings/replay-$h-" "${corpus[@]}" >"$out" 2>&1; then
    tail -n 60 "$out"
    echo "mush fuzz: FAILED: fuzz_$h crashed or reported on a corpus file (log: $out)" >&2
    exit 1
  fi
done
t_replay=$(( $(date +%s) - t1 ))
echo "mush fuzz: corpus replay: ${#corpus[@]} files through each of $n_harnesses harnesses, no finding (${t_replay} s)"

# (b) Bounded fuzzing, `jobs` harnesses at a time.
t2=$(date +%s)
fuzz_one() {
  local h="$1" kind="$2"
  local seeds=()
  [ "$kind" = none ] || seeds=("$root/tests/corpus/$kind")
  mkdir -p "$build/work/$h"
  "$build/bin/fuzz_$h" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 \
      -print_final_stats=1 -artifact_prefix="$build/findings/$h-" \
      "$build/work/$h" "${seeds[@]}" >"$build/findings/fuzz-$h.txt" 2>&1
}
pids=()
names=()
failed=0
for hk in $fuzzed; do
  fuzz_one "${hk%%:*}" "${hk##*:}" &
  pids+=($!)
  names+=("${hk%%:*}")
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 0.5; done
done
for i in "${!pids[@]}"; do
  h="${names[$i]}"
  if ! wait "${pids[$i]}"; then
    tail -n 60 "$build/findings/fuzz-$h.txt"
    echo "mush fuzz: FAILED: fuzz_$h found a crash, sanitizer report, leak, OOM or slow input" \
         "(log: $build/findings/fuzz-$h.txt; input: $build/findings/$h-*)" >&2
    failed=1
    continue
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/findings/fuzz-$h.txt" | tail -1)
  echo "mush fuzz: fuzz_$h: ${seconds} s, ${runs:-?} runs, no finding"
done
t_fuzz=$(( $(date +%s) - t2 ))
echo "mush fuzz: build ${t_build} s, replay ${t_replay} s, fuzzing ${t_fuzz} s, total $(( $(date +%s) - t0 )) s"
exit $failed
