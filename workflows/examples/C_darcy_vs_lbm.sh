#!/bin/sh
# Paper case C at scale 0.3 (workflows/demo.ini at 0.3: 455 grains, push plate to 5 d) run
# twice through the real paper workflow, once with the LBM liquid and once with the Darcy liquid swapped in for
# it (`--components.lbm=mush-darcy`, passed by `mush run` to mush-couple's shear stage; the
# generate stage is the same deterministic mush-dem run in both), then the two analyses side by
# side with their differences:
#   compare/difference.png            plate stress, eps_vol, mean dp (curves above, darcy - lbm below)
#   compare/difference_<q>.dat, .gp   the data and the gnuplot script (gnuplot difference.gp redraws)
#   compare/compare.md                headline table + the difference table (rms, max, finals)
#   compare/summary.json              "difference": the metrics per quantity
# Each run's wall time per stage is in <run>/summary.json ("stages").
#   sh workflows/examples/C_darcy_vs_lbm.sh [OUT_DIR] [extra mush run options...]
set -e
out=${1:-runs/C_darcy_vs_lbm}
[ $# -gt 0 ] && shift
bin=${MUSH_BIN:-build/release/bin}
"$bin/mush" run workflows/demo.ini --out "$out/lbm" --dem:sample.scale=0.3 "$@"
"$bin/mush" run workflows/demo.ini --out "$out/darcy" --dem:sample.scale=0.3 --components.lbm=mush-darcy "$@"
"$bin/mush-analyze" paper-compare "$out/lbm/analyse" "$out/darcy/analyse" --names lbm,darcy \
    --difference --out "$out/compare"
