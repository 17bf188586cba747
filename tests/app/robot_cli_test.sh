#!/usr/bin/env bash
# activeslam_robot refuses bad input before it touches the bus: exit 2 and a message naming
# the file and what is wrong.
# usage: robot_cli_test.sh BUILD_DIR
set -euo pipefail
B=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
expect() {  # expect MESSAGE_PART ARGS...
  local want=$1; shift
  set +e; out=$("$B/activeslam_robot" "$@" 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] || { echo "FAIL: $* exited $rc (want 2): $out"; exit 1; }
  echo "$out" | grep -qF -- "$want" || { echo "FAIL: $*: '$out' does not say '$want'"; exit 1; }
  echo "refused: $out"
}
expect "cannot open" --config "$tmp/none.yaml"
printf 'limits: {max_v_mps: 0.3}\nsafety: {stop_distance: 0.1}\n' > "$tmp/typo.yaml"
expect "$tmp/typo.yaml:2" --config "$tmp/typo.yaml"
expect "unknown key 'stop_distance'" --config "$tmp/typo.yaml"
printf 'planner: {mode: d3qn, model: nets/missing.onnx}\n' > "$tmp/model.yaml"
expect "nets/missing" --config "$tmp/model.yaml"
printf 'planner: {mode: d3qn, model: d3qn_paper}\n' > "$tmp/wrong.yaml"
expect "goal-directed" --config "$tmp/wrong.yaml"
expect "two finite numbers" --config "$tmp/wrong.yaml" --goal nan 1
echo OK
