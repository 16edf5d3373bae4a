#!/bin/sh
# A shear run continued from one of its snapshots ends where the run left alone ends: the same
# last step, time and plate displacement (the restart shears what is left of
# shear.displacement, and its plate displacement columns go on from the snapshot's), to the
# bit, since a snapshot holds the whole state.
# usage: cli_restart.sh MUSH_DEM SAMPLE_H5 OUT_DIR
set -eu
dem="$1" sample="$2" out="$3"
rm -rf "$out"
common="--run.mode=shear --shear.displacement=0.0137 --output.series_every=7"
"$dem" $common --run.input="$sample" --output.snapshot_every=4000 --out="$out/whole" > /dev/null
snap="$(ls "$out/whole"/snapshot_*.h5 | head -1)"
"$dem" $common --restart="$snap" --out="$out/continued" > /dev/null
whole="$(tail -1 "$out/whole/timeseries.csv")"
continued="$(tail -1 "$out/continued/timeseries.csv")"
echo "whole:     $whole"
echo "continued: $continued"
[ "$whole" = "$continued" ] || { echo "the continued run does not end where the whole run ends"; exit 1; }
# The continued run's first row counts the displacement from where the plate was placed.
first_d="$(sed -n 2p "$out/continued/timeseries.csv" | cut -d, -f4)"
awk -v d="$first_d" 'BEGIN { exit !(d > 0.003) }' ||
  { echo "the continued run's first row has the plate at $first_d d: counted from the restart"; exit 1; }
grep -q "the plate has moved" "$out/continued/log.txt"
