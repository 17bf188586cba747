#!/usr/bin/env bash
# Camera mode from the command line: a run with --sensor camera leaves camera.png (RGB, true
# and predicted depth) beside the usual outputs; mismatched or broken models are refused
# with exit 2 and a message naming the file and the problem, before any run starts.
# usage: camera_cli_test.sh ACTIVESLAM_RUN MODELS_DIR
set -u
run_bin=$1; models=$2
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
"$run_bin" --world four_static --sensor camera --seed 3 --quiet --out "$T/cam"
rc=$?
[ $rc -eq 0 ] || { echo "FAIL: camera run exited $rc"; fail=1; }
if [ "$(head -c 8 "$T/cam/camera.png" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then
  echo "FAIL: no camera.png"; fail=1
fi
grep -q '"sensor": "camera"' "$T/cam/metrics.json" || { echo "FAIL: metrics.json does not say camera"; fail=1; }
grep -q '"model": "d3qn_camera"' "$T/cam/metrics.json" || { echo "FAIL: metrics.json model"; fail=1; }
for f in trajectory_gt.tum map.pgm actions.png; do [ -s "$T/cam/$f" ] || { echo "FAIL: no $f"; fail=1; }; done
# Seeded: the same seed renders the same frames, predicts the same depth, drives the same path.
"$run_bin" --world four_static --sensor camera --seed 3 --quiet --no-log --out "$T/cam2"
h1=$(grep -o '"trajectory_hash": "[^"]*"' "$T/cam/metrics.json"); h2=$(grep -o '"trajectory_hash": "[^"]*"' "$T/cam2/metrics.json")
[ -n "$h1" ] && [ "$h1" = "$h2" ] || { echo "FAIL: the same seed gave $h1 and $h2"; fail=1; }
cmp -s "$T/cam/camera.png" "$T/cam2/camera.png" || { echo "FAIL: camera.png differs between runs of one seed"; fail=1; }
expect() {  # expect REGEX ARGS...
  out=$("$run_bin" --world four_static --quiet --out "$T/bad" "${@:2}" 2>&1); rc=$?
  if [ "$rc" -ne 2 ] || ! grep -Eq -- "$1" <<<"$out"; then
    echo "FAIL: ${*:2}: exit $rc, expected /$1/: $out"; fail=1
  else
    echo "OK: ${*:2}: $out"
  fi
  [ ! -e "$T/bad" ] || { echo "FAIL: a run started with ${*:2}"; fail=1; rm -rf "$T/bad"; }
}
expect "camera sensor drives the d3qn mode only" --sensor camera --mode hybrid
expect "d3qn_goal.yaml.*observation.sensor.*trained on the lidar" --sensor camera --model d3qn_goal
expect "d3qn_camera.yaml.*observation.sensor.*--sensor camera" --model d3qn_camera
expect "cannot use the depth network.*nonexistent/x.yaml.*cannot open" --sensor camera --depth-model /nonexistent/x.onnx
cp "$models/fcrn_depth.yaml" "$models/fcrn_depth.reference.bin" "$T/"
head -c 5000 "$models/fcrn_depth.onnx" > "$T/fcrn_depth.onnx"
expect "fcrn_depth.onnx.*onnx_fnv1a64.*differs from its card" --sensor camera --depth-model "$T/fcrn_depth.onnx"
sed 's/  shape: \[1, 1, 32, 40\]/  shape: [1, 1, 16, 20]/' "$models/fcrn_depth.yaml" > "$T/fcrn_depth.yaml"
cp "$models/fcrn_depth.onnx" "$T/fcrn_depth.onnx"
expect "fcrn_depth.onnx.*output.shape" --sensor camera --depth-model "$T/fcrn_depth.onnx"
exit $fail
