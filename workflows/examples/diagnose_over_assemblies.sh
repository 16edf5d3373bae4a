#!/bin/sh
# The grain-liquid fixtures of workflows/experiments/grain_liquid on other experiment assemblies
# and another length of plate travel: for each fixture and each truth seed, a truth file with
# `frames` and `seed` replaced, `mush synth-experiment`, `mush diagnose` (one run cache shared by
# all, so the model's base and signature ensembles run once), and one line per diagnosis:
#   fixture seed | error before -> after (x noise floor) | verdict | added (fitted values)
# docs/diagnose.md ("Session 8: how long an experiment, which assembly") has what it measured.
#   sh workflows/examples/diagnose_over_assemblies.sh [OUT_DIR] [FRAMES] [SEEDS] [FIXTURES]
# defaults: runs/diagnose_assemblies, 11 frames (2 d of travel), seeds "21 22 23",
# fixtures "null gravity side_wall". Extra `mush diagnose` options go in MUSH_DIAGNOSE_ARGS
# (for example --grain_liquid.seeds=11,12,13,14,15 for a larger model ensemble).
set -e
out=${1:-runs/diagnose_assemblies}
frames=${2:-11}
seeds=${3:-21 22 23}
fixtures=${4:-null gravity side_wall}
bin=${MUSH_BIN:-build/release/bin}
src=workflows/experiments/grain_liquid
mkdir -p "$out"
cache="$out/cache"
table="$out/table.md"
printf '| fixture | truth seed | error before -> after (noise floor 1) | verdict | added |\n|---|---|---|---|---|\n' > "$table"
for f in $fixtures; do
    for s in $seeds; do
        name="${f}_seed${s}_frames${frames}"
        sed -e "s/^frames = .*/frames = $frames/" -e "s/^seed = .*/seed = $s/" \
            "$src/truth_$f.ini" > "$out/truth_$name.ini"
        grep -q "^seed = $s\$" "$out/truth_$name.ini" || {
            echo "$src/truth_$f.ini: no 'seed =' line to replace" >&2
            exit 1
        }
        "$bin/mush" synth-experiment --truth "$out/truth_$name.ini" --out "$out/exp_$name" \
            --grain_liquid.cache="$cache" > "$out/synth_$name.log" 2>&1
        # shellcheck disable=SC2086
        "$bin/mush" diagnose --experiment "$out/exp_$name" --out "$out/diag_$name" \
            --grain_liquid.cache="$cache" $MUSH_DIAGNOSE_ARGS > "$out/diag_$name.log" 2>&1
        report="$out/diag_$name/report.md"
        errors=$(grep -E '^\| (base model|\+ [a-z_]+) \|' "$report" | cut -d'|' -f3 | tr -d ' ' |
                     paste -sd' ' | sed 's/ / -> /g')
        verdict=$(sed -n 's/^\*\*Verdict: \([^*]*\)\*\*.*/\1/p' "$report" | head -n 1)
        added=$(sed -n 's/^Added \*\*\([a-z_]*\)\*\*.*/\1/p' "$report" | paste -sd' ' -)
        printf '| %s | %s | %s | %s | %s |\n' "$f" "$s" "$errors" "$verdict" "${added:-nothing}" |
            tee -a "$table"
    done
done
echo "wrote $table"
