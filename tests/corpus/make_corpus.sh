#!/bin/sh
# Regenerates the malformed-input corpus in tests/corpus/{ini,exchange,snapshot,lbm,tiff} from
# mush's own writers (tests/corpus/make_corpus.cpp), then keeps what the fuzzers found
# (tests/corpus/found/, copied in by hand from a fuzz run's crash-* / slow-unit-* files, each
# renamed <kind>__<what>.<ext> and moved to its kind's folder).
#   tests/corpus/make_corpus.sh [BUILD_DIR]     (default build/release)
# Also writes the unbroken file of each kind to tests/fuzz/base (the edit fuzzers' bases).
set -e
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build/release}
cmake --build "$build" --target mush-make-corpus
for kind in ini exchange snapshot lbm tiff; do
  rm -f "$root/tests/corpus/$kind"/*__*
done
"$build/bin/mush-make-corpus" "$root/tests/corpus" "$root/tests/fuzz/base"
