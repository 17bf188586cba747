#!/usr/bin/env bash
# A run's log replays with the standard lcm-logplayer (re-recorded here by the standard
# lcm-logger), and activeslam_replay reproduces the recorded estimates from both, bit for bit.
# Inside a private network namespace: no packet leaves the test.
# usage: logplayer_test.sh BUILD_DIR
set -euo pipefail
source "$(dirname "$0")/netns.sh"
B=$1
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT

"$B/activeslam_run" --world dynamic --seed 2 --max-steps 60 --quiet --out "$tmp/run"
"$B/activeslam_replay" --log "$tmp/run/run.lcmlog" --world dynamic | tee "$tmp/replay1.out"
grep -q "POSE: 60 of 60 recorded identical, 60 produced" "$tmp/replay1.out"

# A large receive buffer: UDP drops what a busy receiver has no room for, and this test is
# about the log format, not about loss.
lcm-logger --lcm-url="$URL&recv_buf_size=4194304" -f -q "$tmp/played.lcmlog" &
logger=$!
sleep 0.5
lcm-logplayer --lcm-url="$URL" -s 5 "$tmp/run/run.lcmlog"
sleep 0.5
kill -INT $logger; wait $logger || true

"$B/activeslam_replay" --log "$tmp/played.lcmlog" --world dynamic | tee "$tmp/replay2.out"
grep -q "POSE: 60 of 60 recorded identical, 60 produced" "$tmp/replay2.out"
grep -q "CMD_VEL: 60 of 60 recorded identical" "$tmp/replay2.out"
echo "OK: lcm-logplayer replayed the run; the replay reproduces its estimates"
