#!/usr/bin/env bash
# activeslam_kobuki and activeslam_rplidar from the command line, on memq:// (no network):
#   1. a bad configuration: exit 2 naming the file and the key;
#   2. a device that is not there: said once, retried, a clean exit;
#   3. the Kobuki emulated: feedback read, and with no CMD_VEL only stops sent;
#   4. a lidar whose health is an error that RESET clears: it scans;
#   5. one whose error RESET does not clear: exit 1, "power-cycle it".
# usage: drivers_cli_test.sh BUILD_DIR
set -euo pipefail
B=$1
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/*.out; do echo "== $f"; tail -n 15 "$f"; done; exit 1; }
emulate() {  # emulate NAME ARGS...: the emulator in the background, its links waited for
  local n=$1; shift
  "$B/activeslam_turtlebot_emulator" --world two_static --kobuki-link "$tmp/$n.k" --rplidar-link "$tmp/$n.r" "$@" \
    > "$tmp/emu_$n.out" 2>&1 &
  emu=$!
  for _ in $(seq 50); do [ -L "$tmp/$n.r" ] && break; sleep 0.1; done
}

# 1.
printf 'kobuki:\n  wheel_base_m: 0.23\n  tick_to_meter: 1\n' > "$tmp/bad1.yaml"
printf 'rplidar: {motor_pwm: 5000}\n' > "$tmp/bad2.yaml"
set +e
"$B/activeslam_kobuki" --config "$tmp/bad1.yaml" --lcm-url memq:// > "$tmp/bad1.out" 2>&1; rc1=$?
"$B/activeslam_rplidar" --config "$tmp/bad2.yaml" --lcm-url memq:// > "$tmp/bad2.out" 2>&1; rc2=$?
set -e
[ $rc1 -eq 2 ] && grep -q "bad1.yaml:3.*tick_to_meter" "$tmp/bad1.out" || fail "bad kobuki config: exit $rc1"
[ $rc2 -eq 2 ] && grep -q "bad2.yaml:1.*rplidar.motor_pwm.*must be <= 1023, got '5000'" "$tmp/bad2.out" || fail "bad rplidar config: exit $rc2"
echo "1. bad configurations refused: $(head -n 1 "$tmp/bad2.out")"

# 2.
"$B/activeslam_kobuki" --device "$tmp/none" --lcm-url memq:// --max-s 1.2 > "$tmp/none.out" 2>&1 || fail "exit $? without a device"
[ "$(grep -c "cannot open $tmp/none" "$tmp/none.out")" -eq 1 ] || fail "the missing device not said once"
"$B/activeslam_rplidar" --device "$tmp/none" --lcm-url memq:// --max-s 1.2 > "$tmp/none2.out" 2>&1 || fail "exit $? without a lidar"
grep -q "retrying every 0.5 s" "$tmp/none2.out" || fail "the missing lidar not said"
echo "2. no device: $(head -n 1 "$tmp/none.out")"

# 3.
emulate base --max-s 4
"$B/activeslam_kobuki" --device "$tmp/base.k" --lcm-url memq:// --max-s 2 > "$tmp/base.out" 2>&1 || fail "kobuki exit $?"
kill -TERM $emu; wait $emu || true
packets=$(grep -o '[0-9]* packets' "$tmp/base.out" | awk '{print $1}')
[ "${packets:-0}" -ge 60 ] || fail "only ${packets:-0} feedback packets in 2 s"
grep -q "base got [0-9]* base control commands" "$tmp/emu_base.out" || fail "no commands reached the base"
awk '/base got/ { n = $4; z = substr($8, 2); exit !(n >= 50 && n == z) }' "$tmp/emu_base.out" \
  || fail "with no CMD_VEL the base got something else than stops: $(grep 'base got' "$tmp/emu_base.out")"
echo "3. $packets packets in 2 s, and only stops sent without CMD_VEL"

# 4.
emulate reset --max-s 6 --fault health_error@0
"$B/activeslam_rplidar" --device "$tmp/reset.r" --lcm-url memq:// --max-s 3.5 > "$tmp/reset.out" 2>&1 || fail "rplidar exit $?"
kill -TERM $emu; wait $emu || true
grep -q "health: error, code 0x8001; RESET and trying again" "$tmp/reset.out" || fail "the error was not reported"
scans=$(grep -o '[0-9]* scans published' "$tmp/reset.out" | awk '{print $1}')
[ "${scans:-0}" -ge 5 ] || fail "only ${scans:-0} scans after the RESET"
echo "4. health error cleared by RESET, then $scans scans"

# 5.
emulate broken --max-s 6 --fault health_broken@0
set +e; "$B/activeslam_rplidar" --device "$tmp/broken.r" --lcm-url memq:// --max-s 5 > "$tmp/broken.out" 2>&1; rc=$?; set -e
kill -TERM $emu; wait $emu || true
[ $rc -eq 1 ] && grep -q "after RESET: power-cycle it" "$tmp/broken.out" || fail "a broken lidar: exit $rc"
echo "5. $(tail -n 1 "$tmp/broken.out")"
echo OK
