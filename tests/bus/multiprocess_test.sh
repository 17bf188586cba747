#!/usr/bin/env bash
# activeslam_sim in one process and activeslam_nav in another, over udpm multicast inside a
# private network namespace: the run must complete and give exactly the trajectory that
# activeslam_run gives in-process (lock-step makes the transport invisible).
# usage: multiprocess_test.sh BUILD_DIR WORLD SEED
set -euo pipefail
source "$(dirname "$0")/netns.sh"
B=$1; W=$2; S=$3
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT

"$B/activeslam_run" --world "$W" --seed "$S" --quiet --no-log --out "$tmp/ref"
# The planner starts second, on purpose: the simulator must wait for it.
"$B/activeslam_sim" --world "$W" --seed "$S" --lcm-url "$URL" --wait-s 20 \
    --trajectory "$tmp/sim.tum" --log "$tmp/sim.lcmlog" > "$tmp/sim.out" 2>&1 &
sim=$!
sleep 0.5
timeout 120 "$B/activeslam_nav" --lcm-url "$URL" --seed "$S" --exit-at-episode-end --max-s 100 > "$tmp/nav.out" 2>&1
wait $sim
cat "$tmp/sim.out" "$tmp/nav.out"
cmp "$tmp/ref/trajectory_gt.tum" "$tmp/sim.tum" || { echo "FAIL: trajectories differ"; exit 1; }
steps=$(wc -l < "$tmp/sim.tum")
[ "$steps" -gt 20 ] || { echo "FAIL: only $steps poses"; exit 1; }
grep -q " 0 bad messages dropped" "$tmp/sim.out" || { echo "FAIL: the simulator dropped messages"; exit 1; }
echo "OK: $((steps - 1)) steps over udpm, identical to the in-process run"
