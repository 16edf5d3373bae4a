#!/usr/bin/env bash
# Runs every benchmark that was built; each prints its own figure and its same-run baseline.
set -uo pipefail
bin="${1:?usage: run-benchmarks.sh BIN_DIR}"
for b in "$bin"/bench_*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  OMP_NUM_THREADS=2 "$b" || echo "(failed: $?)"
done
