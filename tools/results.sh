#!/usr/bin/env bash
# docs/results.md, generated from the measurements in results/ and the model cards in models/.
#   bash tools/results.sh [render]             write docs/results.md from the JSON (default)
#   bash tools/results.sh check                exit 1 when docs/results.md differs from what
#                                              render would write
#   bash tools/results.sh run [--episodes N] [--suite-episodes N]
#                                              measure, then render: every planner mode on the
#                                              paper worlds (and camera mode), N episodes each
#                                              (default 100), and on worlds/benchmark (default
#                                              N per world); the benchmarks; OpenCV-vs-PyTorch
#                                              parity of every model; the stamp
# What it reads and writes (tools/results.py lists the same):
#   results/stamp.json                  {"commit": "<git rev-parse --short HEAD>[-dirty]",
#                                        "machine": "<CPU model name>, <nproc> cores"}
#   results/headline/<world>-<mode>.json  activeslam_eval --world W --mode M --seed 1 (eval.json)
#   results/camera/<world>-d3qn.json    the same with --sensor camera
#   results/suite/<mode>.json           activeslam_eval --suite worlds/benchmark --mode M --seed 1
#   results/bench.json                  Google Benchmark's JSON, 5 repetitions, aggregates only
#   results/parity.json                 {"policy": {NAME: {"reference_rows", "max_abs_diff"}},
#                                        "depth": {NAME: {"max_abs_diff_m"}}}
#   models/*.yaml                       the model cards (training, export, evaluation)
# ACTIVESLAM_BUILD_DIR picks the build folder (default build/).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=/usr/bin/python3
BUILD=${ACTIVESLAM_BUILD_DIR:-build}
cmd=${1:-render}
[ $# -gt 0 ] && shift

render() { "$PY" tools/results.py --out "${1:-docs/results.md}"; }

case $cmd in
  render)
    [ $# -eq 0 ] || { echo "results.sh: render takes no options" >&2; exit 2; }
    render
    echo "results.sh: wrote docs/results.md" ;;
  check)
    [ $# -eq 0 ] || { echo "results.sh: check takes no options" >&2; exit 2; }
    tmp=$(mktemp)
    trap 'rm -f "$tmp"' EXIT
    render "$tmp"
    if [ ! -f docs/results.md ]; then
      echo "results.sh check: docs/results.md is missing; write it with: bash tools/results.sh" >&2
      exit 1
    fi
    if ! diff -u docs/results.md "$tmp" --label docs/results.md --label "rendered from results/ and models/"; then
      echo "results.sh check: docs/results.md is stale (it differs from what results/*.json and" \
           "models/*.yaml give); rewrite it with: bash tools/results.sh" >&2
      exit 1
    fi
    echo "results.sh check: docs/results.md is current" ;;
  run)
    episodes=100 suite_episodes=""
    while [ $# -gt 0 ]; do
      case $1 in
        --episodes|--suite-episodes)
          [ $# -ge 2 ] || { echo "results.sh: $1 needs a number" >&2; exit 2; }
          if [ "$1" = --episodes ]; then episodes=$2; else suite_episodes=$2; fi
          shift 2 ;;
        --episodes=*) episodes=${1#*=}; shift ;;
        --suite-episodes=*) suite_episodes=${1#*=}; shift ;;
        *) echo "results.sh: unknown option '$1' (run takes --episodes N, --suite-episodes N)" >&2; exit 2 ;;
      esac
    done
    suite_episodes=${suite_episodes:-$episodes}
    for n in "$episodes" "$suite_episodes"; do
      [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "results.sh: episodes '$n' is not a positive number" >&2; exit 2; }
    done
    for exe in activeslam_eval activeslam_bench activeslam_policy_eval activeslam_depth_eval; do
      [ -x "$BUILD/$exe" ] || { echo "results.sh: $BUILD/$exe is missing; build first: bash tools/build.sh" >&2; exit 2; }
    done
    # The stamp names the tree that was measured.
    source tools/stamp.sh
    # Everything goes to a staging folder first, so a failed run leaves results/ as it was.
    stage=$(mktemp -d)
    trap 'rm -rf "$stage"' EXIT
    mkdir -p "$stage/results/headline" "$stage/results/camera" "$stage/results/suite"
    while read -r rel world mode sensor; do
      echo "results.sh: $world $mode $sensor, $episodes episodes" >&2
      out="$stage/eval-$world-$mode-$sensor"
      "$BUILD/activeslam_eval" --world "$world" --mode "$mode" --sensor "$sensor" \
          --episodes "$episodes" --seed 1 --out "$out" 2>/dev/null | tail -n 1
      cp "$out/eval.json" "$stage/$rel"
    done < <("$PY" tools/results.py --list-evals)
    while read -r rel mode; do
      echo "results.sh: worlds/benchmark $mode, $suite_episodes episodes per world" >&2
      out="$stage/suite-$mode"
      "$BUILD/activeslam_eval" --suite worlds/benchmark --mode "$mode" --episodes "$suite_episodes" \
          --seed 1 --out "$out" 2>/dev/null | tail -n 1
      cp "$out/suite.json" "$stage/$rel"
    done < <("$PY" tools/results.py --list-suites)
    echo "results.sh: parity" >&2
    # parity FORMAT EXE FIELD SED: one json entry per card of FORMAT, '"NAME": {"FIELD": X}',
    # X read by SED from EXE's --parity line (extra fields may come before it, as SED gives).
    parity() {
      local format=$1 exe=$2 sed_expr=$3 sep="" card line name fields
      for card in models/*.yaml; do
        grep -q "^format: $format" "$card" || continue
        line=$("$BUILD/$exe" --model "$card" --parity)
        name=${line%%:*}
        fields=$(sed -n "$sed_expr" <<< "$line")
        [ -n "$fields" ] || { echo "results.sh: cannot read '$line'" >&2; exit 1; }
        printf '%s  "%s": {%s}' "$sep" "$name" "$fields"
        sep=$',\n'
      done
    }
    {
      echo '{"policy": {'
      # "NAME: 64 reference rows, max |Q_opencv - Q_torch| = X, within 1e-4"
      parity activeslam-policy activeslam_policy_eval \
          's/^[^:]*: \([0-9]*\) reference rows.*= \([-0-9.eE+]*\),.*/"reference_rows": \1, "max_abs_diff": \2/p'
      printf '\n}, "depth": {\n'
      # "NAME: OpenCV DNN vs PyTorch on FILE: max |difference| X m"
      parity activeslam-depth activeslam_depth_eval 's/.*max |difference| \([-0-9.eE+]*\) m$/"max_abs_diff_m": \1/p'
      printf '\n}}\n'
    } > "$stage/results/parity.json"
    "$PY" -m json.tool "$stage/results/parity.json" > /dev/null
    echo "results.sh: benchmarks (one pinned core)" >&2
    taskset -c 0 "$BUILD/activeslam_bench" --benchmark_repetitions=5 \
        --benchmark_report_aggregates_only=true \
        --benchmark_out="$stage/results/bench.json" --benchmark_out_format=json
    COMMIT="$commit" MACHINE="$machine" "$PY" -c \
        'import json, os; print(json.dumps({"commit": os.environ["COMMIT"], "machine": os.environ["MACHINE"]}, indent=2))' \
        > "$stage/results/stamp.json"
    rm -rf results/headline results/camera results/suite
    mkdir -p results
    cp -r "$stage/results/." results/
    render
    echo "results.sh: wrote results/ and docs/results.md (commit $commit, $machine)" ;;
  *)
    echo "results.sh: unknown command '$cmd' (render, check or run [--episodes N])" >&2
    exit 2 ;;
esac
