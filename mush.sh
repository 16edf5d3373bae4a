#!/usr/bin/env bash
# mush quick start:
#   ./mush.sh demo   install what is missing, build, run the main job on its embedded default
#   ./mush.sh test   install what is missing, build, run every test, then fuzz the input
#                    readers for a bounded time (tests/fuzz/run.sh: clang, ASan + UBSan)
# Also: ./mush.sh build [release|debug], ./mush.sh bench, ./mush.sh fuzz
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
root="$(pwd)"
preset="${MUSH_PRESET:-release}"

install_deps() { bash scripts/install-deps.sh; }

build() {
  local p="${1:-$preset}"
  if [ ! -f "build/$p/build.ninja" ]; then
    cmake --preset "$p" > "build-$p-configure.log" 2>&1 || { cat "build-$p-configure.log"; exit 1; }
    rm -f "build-$p-configure.log"
  fi
  # Quiet when there is nothing to do; the full log on failure.
  local log; log="$(mktemp)"
  if ! cmake --build --preset "$p" > "$log" 2>&1; then cat "$log"; rm -f "$log"; exit 1; fi
  rm -f "$log"
}

cmd="${1:-help}"
shift || true
case "$cmd" in
  demo)
    install_deps
    build
    out="${MUSH_DEMO_OUT:-$root/runs/demo}"
    "build/$preset/bin/mush" run "$root/workflows/demo.ini" --out "$out" "$@"
    echo "mush demo: results in $out (summary.json, *.png, *.xmf for ParaView, log.txt)"
    ;;
  test)
    install_deps
    build
    # Every test gates, except validation cases marked known short (they miss a published
    # reference by a stated margin): those run first and their metric rows are shown, not gating.
    if [ $# -eq 0 ]; then
      echo "== known-short validation cases (reported, not gating; see docs and the issue notes):"
      ctest --preset "$preset" -L known_short --output-on-failure 2>&1 |
        grep -E "^[a-z]+\.[a-z0-9_.]+ +.*(yes|NO)$" || true
      echo "== all other tests (gating):"
    fi
    ctest --preset "$preset" -LE known_short "$@"
    if [ $# -eq 0 ]; then
      echo "== bounded fuzzing of the input readers (tests/fuzz/run.sh):"
      bash tests/fuzz/run.sh
    fi
    ;;
  fuzz)
    install_deps
    bash tests/fuzz/run.sh
    ;;
  build)
    install_deps
    build "${1:-$preset}"
    ;;
  bench)
    install_deps
    build
    bash scripts/run-benchmarks.sh "build/$preset/bin"
    ;;
  *)
    sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
    [ "$cmd" = help ] || exit 2
    ;;
esac
