#!/usr/bin/env bash
# docs/results.md, generated from the measurements in results/ and the model cards in models/.
#   bash tools/results.sh [render]             write docs/results.md from the JSON (default)
#   bash tools/results.sh check                exit 1 when docs/results.md differs from what
#                                              render would write
#   bash tools/results.sh run [--episodes N] [--suite-episodes N]
#                                              measure, then render: every planner mode on the
#                                              paper worlds (and camera mode), N episodes each
#                                              (default 100), on worlds/benchmark (default
#                                              N per world) and on the generator's 200 random
#                                              test worlds; the benchmarks; OpenCV-vs-PyTorch
#                                              parity of every model; the stamp
#   bash tools/results.sh rerun --mode M [--episodes N] [--suite-episodes N]
#                                              measure mode M's evaluations, suite and random
#                                              runs again (defaults as run), each file stamped
#                                              with its own "commit" and "machine", then render
#   bash tools/results.sh parity               OpenCV-vs-PyTorch parity of every model card
#                                              again into results/parity.json, then render
#   bash tools/results.sh bench                measure the benchmarks again into
#                                              results/bench.json, stamped with its own
#                                              "commit" and "machine", then render
# What it reads and writes (tools/results.py lists the same):
#   results/stamp.json                  {"commit": "<git rev-parse --short HEAD>[-dirty]",
#                                        "machine": "<CPU model name>, <nproc> cores"}
#   results/headline/<world>-<mode>.json  activeslam_eval --world W --mode M --seed 1 (eval.json)
#   results/camera/<world>-d3qn.json    the same with --sensor camera
#   results/suite/<mode>.json           activeslam_eval --suite worlds/benchmark --mode M --seed 1
#   results/random/<mode>.json          activeslam_eval --random 200 --mode M (the generator's
#                                        held-out test worlds, from seed 2^62 on)
#   results/bench.json                  Google Benchmark's JSON, 5 repetitions, aggregates only
#                                        ("commit" and "machine" added by `bench`)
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

# stamp_json SRC DST: SRC's JSON with "commit" and "machine" (tools/stamp.sh's) set, into DST.
stamp_json() {
  COMMIT="$commit" MACHINE="$machine" "$PY" -c \
      'import json, os, sys; j = json.load(open(sys.argv[1])); j["commit"], j["machine"] = os.environ["COMMIT"], os.environ["MACHINE"]; json.dump(j, open(sys.argv[2], "w"), indent=2)' \
      "$1" "$2"
}

# benchmarks FILE: every benchmark, 5 repetitions on one pinned core, Google Benchmark's JSON.
benchmarks() {
  echo "results.sh: benchmarks (one pinned core)" >&2
  taskset -c 0 "$BUILD/activeslam_bench" --benchmark_repetitions=5 \
      --benchmark_report_aggregates_only=true \
      --benchmark_out="$1" --benchmark_out_format=json
}

# measure STAGE EPISODES SUITE_EPISODES [MODE]: every evaluation and suite run (of MODE only,
# when given) into STAGE/results/..., with the commands `run` documents.
measure() {
  local stage=$1 episodes=$2 suite_episodes=$3 only=${4:-} rel world mode sensor out
  mkdir -p "$stage/results/headline" "$stage/results/camera" "$stage/results/suite"
  while read -r rel world mode sensor; do
    [ -z "$only" ] || [ "$mode" = "$only" ] || continue
    echo "results.sh: $world $mode $sensor, $episodes episodes" >&2
    out="$stage/eval-$world-$mode-$sensor"
    "$BUILD/activeslam_eval" --world "$world" --mode "$mode" --sensor "$sensor" \
        --episodes "$episodes" --seed 1 --out "$out" 2>/dev/null | tail -n 1
    cp "$out/eval.json" "$stage/$rel"
  done < <("$PY" tools/results.py --list-evals)
  while read -r rel mode; do
    [ -z "$only" ] || [ "$mode" = "$only" ] || continue
    echo "results.sh: worlds/benchmark $mode, $suite_episodes episodes per world" >&2
    out="$stage/suite-$mode"
    "$BUILD/activeslam_eval" --suite worlds/benchmark --mode "$mode" --episodes "$suite_episodes" \
        --seed 1 --out "$out" 2>/dev/null | tail -n 1
    cp "$out/suite.json" "$stage/$rel"
  done < <("$PY" tools/results.py --list-suites)
  mkdir -p "$stage/results/random"
  while read -r rel mode worlds; do
    [ -z "$only" ] || [ "$mode" = "$only" ] || continue
    echo "results.sh: $worlds random test worlds, $mode" >&2
    out="$stage/random-$mode"
    "$BUILD/activeslam_eval" --random "$worlds" --mode "$mode" --out "$out" 2>/dev/null | tail -n 1
    cp "$out/suite.json" "$stage/$rel"
  done < <("$PY" tools/results.py --list-randoms)
}

# parity_json FILE: OpenCV DNN against PyTorch on every model card's reference, into FILE.
parity_json() {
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
  } > "$1.tmp"
  "$PY" -m json.tool "$1.tmp" > /dev/null
  mv "$1.tmp" "$1"
}

# episode_options ARGS...: sets episodes, suite_episodes (and mode, for rerun) from the options.
episode_options() {
  episodes=100 suite_episodes="" mode=""
  while [ $# -gt 0 ]; do
    case $1 in
      --episodes|--suite-episodes|--mode)
        [ $# -ge 2 ] || { echo "results.sh: $1 needs a value" >&2; exit 2; }
        case $1 in --episodes) episodes=$2 ;; --suite-episodes) suite_episodes=$2 ;; --mode) mode=$2 ;; esac
        shift 2 ;;
      --episodes=*) episodes=${1#*=}; shift ;;
      --suite-episodes=*) suite_episodes=${1#*=}; shift ;;
      *) echo "results.sh: unknown option '$1' (--episodes N, --suite-episodes N, and --mode M for rerun)" >&2; exit 2 ;;
    esac
  done
  suite_episodes=${suite_episodes:-$episodes}
  for n in "$episodes" "$suite_episodes"; do
    [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "results.sh: episodes '$n' is not a positive number" >&2; exit 2; }
  done
}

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
    episode_options "$@"
    [ -z "$mode" ] || { echo "results.sh: run measures every mode; rerun --mode $mode measures one" >&2; exit 2; }
    for exe in activeslam_eval activeslam_bench activeslam_policy_eval activeslam_depth_eval; do
      [ -x "$BUILD/$exe" ] || { echo "results.sh: $BUILD/$exe is missing; build first: bash tools/build.sh" >&2; exit 2; }
    done
    # The stamp names the tree that was measured.
    source tools/stamp.sh
    # Everything goes to a staging folder first, so a failed run leaves results/ as it was.
    stage=$(mktemp -d)
    trap 'rm -rf "$stage"' EXIT
    measure "$stage" "$episodes" "$suite_episodes"
    parity_json "$stage/results/parity.json"
    benchmarks "$stage/results/bench.json"
    COMMIT="$commit" MACHINE="$machine" "$PY" -c \
        'import json, os; print(json.dumps({"commit": os.environ["COMMIT"], "machine": os.environ["MACHINE"]}, indent=2))' \
        > "$stage/results/stamp.json"
    rm -rf results/headline results/camera results/suite results/random
    mkdir -p results
    cp -r "$stage/results/." results/
    render
    echo "results.sh: wrote results/ and docs/results.md (commit $commit, $machine)" ;;
  rerun)
    episode_options "$@"
    [ -n "$mode" ] || { echo "results.sh: rerun needs --mode M" >&2; exit 2; }
    # grep reads the whole list: -q stops at the first match, and with PYTHONUNBUFFERED the
    # writer then dies of the closed pipe, which pipefail reports as no match.
    "$PY" tools/results.py --list-evals | grep " $mode " > /dev/null \
      || { echo "results.sh: rerun --mode $mode: no evaluation shows that mode" >&2; exit 2; }
    [ -x "$BUILD/activeslam_eval" ] || { echo "results.sh: $BUILD/activeslam_eval is missing; build first: bash tools/build.sh" >&2; exit 2; }
    source tools/stamp.sh
    stage=$(mktemp -d)
    trap 'rm -rf "$stage"' EXIT
    measure "$stage" "$episodes" "$suite_episodes" "$mode"
    for f in $(cd "$stage" && find results -name '*.json'); do
      mkdir -p "$(dirname "$f")"
      stamp_json "$stage/$f" "$f"
      echo "results.sh: wrote $f" >&2
    done
    render
    echo "results.sh: measured $mode again (commit $commit, $machine)" ;;
  parity)
    [ $# -eq 0 ] || { echo "results.sh: parity takes no options" >&2; exit 2; }
    for exe in activeslam_policy_eval activeslam_depth_eval; do
      [ -x "$BUILD/$exe" ] || { echo "results.sh: $BUILD/$exe is missing; build first: bash tools/build.sh" >&2; exit 2; }
    done
    parity_json results/parity.json
    render
    echo "results.sh: wrote results/parity.json" ;;
  bench)
    [ $# -eq 0 ] || { echo "results.sh: bench takes no options" >&2; exit 2; }
    [ -x "$BUILD/activeslam_bench" ] || { echo "results.sh: $BUILD/activeslam_bench is missing; build first: bash tools/build.sh" >&2; exit 2; }
    source tools/stamp.sh
    stage=$(mktemp -d)
    trap 'rm -rf "$stage"' EXIT
    benchmarks "$stage/bench.json"
    stamp_json "$stage/bench.json" results/bench.json
    render
    echo "results.sh: measured the benchmarks again (commit $commit, $machine)" ;;
  *)
    echo "results.sh: unknown command '$cmd' (render, check, run [--episodes N], rerun --mode M, parity or bench)" >&2
    exit 2 ;;
esac
