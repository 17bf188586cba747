#!/usr/bin/env bash
# tools/soak_vecenv.py, small: a few thousand steps of the training VecEnv write the json with
# its fields (ctest python.soak_vecenv).
set -euo pipefail
BUILD=${1:?usage: soak_vecenv_test.sh BUILD_DIR}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PY="$ROOT/.venv/bin/python"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
export ACTIVESLAM_BUILD_DIR="$BUILD"
"$PY" "$ROOT/tools/soak_vecenv.py" --steps 4000 --num-envs 8 --sample-every 1000 --seed 2 \
    --layout mix --no-progress --commit abc --out "$T/soak_vecenv.json" > "$T/summary"
grep -q "^soak_vecenv: 4000 steps" "$T/summary" || { echo "FAIL: summary: $(cat "$T/summary")"; exit 1; }
"$PY" - "$T/soak_vecenv.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("commit", "machine", "stack", "step", "steps", "episodes", "wall_time_s", "steps_per_s",
          "rss_samples", "rss_start_mib", "rss_middle_mib", "rss_end_mib", "bars", "random_world"):
    assert k in j, f"soak_vecenv.json lacks {k}"
assert j["steps"] == 4000 and j["commit"] == "abc" and j["random_world"]["layout"] == "mix", j
assert j["episodes"] > 0, j["episodes"]
ats = [s["at"] for s in j["rss_samples"]]
assert ats[0] == "start" and ats[-1] == "end" and ats.count("middle") == 1, ats
assert isinstance(j["bars"]["rss_flat"]["pass"], bool)
print("OK: soak_vecenv.json's fields")
PY
