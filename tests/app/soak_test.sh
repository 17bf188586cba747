#!/usr/bin/env bash
# activeslam_soak end to end, small: 300 steps over two worlds write the json with its fields
# (steps exactly as asked, memory at start, middle and end, each episode's grid against its
# world, the bars), and bad arguments are refused.
#   soak_test.sh ACTIVESLAM_SOAK
set -uo pipefail
soak_bin=$1
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
"$soak_bin" --world two_static --world four_static --random-every 3 --steps 300 --sample-every 50 \
    --seed 3 --out "$T/soak.json" --commit abc --machine test --quiet > "$T/summary" 2>&1 \
    || { echo "FAIL: soak exited $?: $(cat "$T/summary")"; fail=1; }
grep -q "^activeslam_soak: 300 steps" "$T/summary" || { echo "FAIL: summary: $(cat "$T/summary")"; fail=1; }
grep -q "^resident memory: start" "$T/summary" || { echo "FAIL: no memory line"; fail=1; }
python3 - "$T/soak.json" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("commit", "machine", "stack", "step", "seed", "steps", "steps_requested", "episodes",
          "wall_time_s", "steps_per_s", "rss_samples", "rss_start_mib", "rss_middle_mib",
          "rss_end_mib", "rss_peak_mib", "rss_middle_to_end_fraction", "grid_max_side_m",
          "grid_max_side_cells", "world_max_side_m", "max_mapped_over_world", "bars", "per_episode"):
    assert k in j, f"soak.json lacks {k}"
assert j["commit"] == "abc" and j["machine"] == "test" and j["seed"] == 3, j
assert j["steps"] == 300 and sum(e["steps"] for e in j["per_episode"]) == 300, j["steps"]
ats = [s["at"] for s in j["rss_samples"]]
assert ats[0] == "start" and ats[-1] == "end" and ats.count("middle") == 1, ats
assert all(s["rss_mib"] > 0 for s in j["rss_samples"])
worlds = {e["world"] for e in j["per_episode"]}
assert {"two_static", "four_static"} <= worlds and any(w.startswith("random_mix_") for w in worlds), worlds
for e in j["per_episode"]:
    for k in ("world_extent", "grid_extent", "mapped_extent", "grid_cells", "resolution_m", "rss_mib"):
        assert k in e, f"episode {e['episode']} lacks {k}"
    assert e["mapped_extent"]["max_side_m"] <= e["world_extent"]["max_side_m"] + 0.25, e
for b in ("rss_flat", "grid_within_world", "allocated_grid_within_world"):
    assert isinstance(j["bars"][b]["pass"], bool), b
assert j["bars"]["grid_within_world"]["pass"], j["bars"]
print("OK: soak.json's fields, 300 steps over two worlds and a random one")
PY
for bad in "--steps 0" "--world no_such_world" "--suite /nonexistent" "--random-every -1"; do
  # shellcheck disable=SC2086
  "$soak_bin" $bad --steps 10 --quiet > /dev/null 2>&1 && { echo "FAIL: accepted $bad"; fail=1; }
done
exit $fail
