#!/usr/bin/env bash
# bench/coupled: a paper-size coupled case (sample D of the paper at scale 1: ~8300 grains,
# ~16,600 circles, 40 um lattice over the sample) for a few hundred coupling steps. Reports the
# share of wall time that is coupling overhead (mapping + encoding/copying/checking; not the
# solvers' work and not the time blocked waiting for them), and the wall time an in-process
# coupling with the same mapping and no exchange would take (total - exchange), from the same run.
set -euo pipefail
bin="${1:?usage: run.sh BIN_DIR [STEPS]}"
steps="${2:-200}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${MUSH_BENCH_OUT:-/tmp/mush-bench-coupled}"
sample="${MUSH_BENCH_SAMPLE:-/tmp/mush-bench-coupled-sample.h5}"
rm -rf "$out"
# The sample is generated once (minutes) and reused; delete it to regenerate.
input=()
[ -f "$sample" ] && input=(--dem:run.input="$sample")
# Sample D at scale 1 is 7.5 mm x 10.3 mm (Table 1); the generation box is ~1.4x larger.
"$bin/mush" run "$root/workflows/examples/coupled_C_small.ini" --out "$out" \
  --dem:sample.preset=D --dem:sample.scale=1 --dem:sample.seed=1 \
  --lattice.nx=290 --lattice.ny=370 --lattice.origin_x=-8e-4 --lattice.origin_y=-8e-4 \
  --coupling.steps="$steps" --lbm:run.output_every=100000 "${input[@]}" > "$out.log" 2>&1
[ -f "$sample" ] || cp "$out/dem/sample.h5" "$sample"
python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f, w = s["figures"], s["wall_s"]
total, mapping, exch, wait = w["total"], w["mapping"], w["exchange"], w["waiting_for_solvers"]
print(f"bench/coupled: {f['bodies']} grains, {f['circles']} circles, {f['lattice_nodes']} nodes, "
      f"{f['coupling_steps']} coupling steps")
print(f"  wall {total:.2f} s: solvers (waited for) {wait:.2f} s, mapping {mapping:.2f} s, "
      f"exchange {exch:.2f} s")
print(f"  coupling overhead (mapping + exchange) / wall: {100*(mapping+exch)/total:.1f} %  "
      f"(floor < 10 %, goal < 3 %)")
print(f"  exchange alone / wall: {100*exch/total:.1f} %")
print(f"  in-process estimate (same mapping, no exchange): {total-exch:.2f} s "
      f"-> separate processes cost x{total/(total-exch):.3f}")
PY
# The mapping alone on a step recorded from the same case (bench_mapping), 1 and 2 threads.
if [ -x "$bin/bench_mapping" ]; then
  rec="$out-record"
  rm -rf "$rec"
  "$bin/mush-couple" "$root/workflows/examples/coupled_C_small.ini" --out="$rec" \
    --dem:run.input="$sample" --lattice.nx=290 --lattice.ny=370 --lattice.origin_x=-8e-4 \
    --lattice.origin_y=-8e-4 --coupling.steps=2 --record="$rec/record" > "$rec.log" 2>&1
  for t in 1 2; do
    OMP_NUM_THREADS=$t "$bin/bench_mapping" "$rec/record" 290 370 40e-6 -8e-4 -8e-4 50
  done
fi
# The two coupling schemes at the workflows' 5 DEM substeps, on the same sample, in this run:
# the parallel scheme's wall time as a ratio of the serial one's (docs/coupling.md, "The parallel
# scheme"). Each process takes OMP_NUM_THREADS as given; unset, the parallel run gives each one.
scheme_steps="${MUSH_BENCH_SCHEME_STEPS:-600}"
for scheme in serial parallel; do
  "$bin/mush" run "$root/workflows/examples/coupled_C_small.ini" --out "$out-$scheme" \
    --dem:run.input="$sample" --lattice.nx=290 --lattice.ny=370 --lattice.origin_x=-8e-4 \
    --lattice.origin_y=-8e-4 --coupling.n_sub=5 --coupling.steps="$scheme_steps" \
    --coupling.scheme="$scheme" --lbm:run.output_every=100000 > "$out-$scheme.log" 2>&1 ||
    { echo "bench/coupled: the $scheme run failed (see $out-$scheme.log)"; exit 1; }
done
python3 - "$out-serial/summary.json" "$out-parallel/summary.json" <<'PY'
import json, sys
s, p = (json.load(open(f))["wall_s"]["total"] for f in sys.argv[1:3])
print(f"bench/coupled: schemes at 5 DEM substeps: serial {s:.2f} s, parallel {p:.2f} s "
      f"-> parallel / serial = {p/s:.3f}")
PY
