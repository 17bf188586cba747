#!/usr/bin/env bash
# activeslam_eval --suite on a 2-world x 2-episode suite: the table (a row per world and one
# for the suite), suite.json (per world and overall, misses classified by the oracle), and
# bad suites refused; --random's generated worlds grouped by layout.
#   suite_test.sh ACTIVESLAM_EVAL WORLDS_DIR
set -uo pipefail
eval_bin=$1 worlds=$2
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail=0
mkdir "$T/suite" "$T/empty"
cp "$worlds/two_static.yaml" "$T/suite/"
# Five steps cannot reach the goal: every episode of this world is a miss nobody could avoid.
sed 's/^max_steps: .*/max_steps: 5/; s/^name: .*/name: four_static_short/' "$worlds/four_static.yaml" > "$T/suite/short.yaml"
"$eval_bin" --suite "$T/suite" --episodes 2 --mode classical --out "$T/out" > "$T/table" 2>/dev/null \
    || { echo "FAIL: suite eval exited $?"; fail=1; }
[ "$(grep -c '^| four_static_short | classical | 2 | 0.000 | - | 0.000 | 0.000 | 1.000 | 1.000 |' "$T/table")" = 1 ] \
    || { echo "FAIL: table row of the short world: $(cat "$T/table")"; fail=1; }
grep -q '^| two_static | classical | 2 | ' "$T/table" || { echo "FAIL: no two_static row"; fail=1; }
grep -q '^| all 2 worlds | classical | 4 | ' "$T/table" || { echo "FAIL: no suite row"; fail=1; }
python3 - "$T" <<'PY' || fail=1
import json, sys
s = json.load(open(f"{sys.argv[1]}/out/suite.json"))
assert s["mode"] == "classical" and s["episodes_per_world"] == 2, s.keys()
names = [w["world"] for w in s["worlds"]]
assert names == ["four_static_short", "two_static"], names  # sorted by file name
short, two = s["worlds"]
assert all(r["outcome"] == "timeout" and r["avoidable"] is False and r["oracle_drives"] >= 1
           for r in short["per_episode"]), short["per_episode"]
assert short["success_rate_avoidable"] is None and short["unavoidable_rate"] == 1.0, short
assert all(r["world"] == "two_static" for r in two["per_episode"])
for r in two["per_episode"]:
    assert (r["avoidable"] is None) == (r["outcome"] == "goal"), r
    assert r["shortest_m"] > 4.0, r  # the geodesic round the cylinders, at least the 4.1 m straight line
o = s["overall"]
assert o["episodes"] == 4, o
assert abs(o["success_rate"] - (short["success_rate"] + two["success_rate"]) / 2) < 1e-12, o
assert o["avoidable_episodes"] == 2 and o["unavoidable_rate"] == 0.5, o
print("OK: suite.json per world and overall")
PY
# --random: the generator's worlds from a seed base, a table row per layout and one overall.
base=4611686018427387904  # 2^62
"$eval_bin" --random 3 --random-seed-base $base --mode classical --out "$T/random" > "$T/rtable" 2>/dev/null \
    || { echo "FAIL: random eval exited $?"; fail=1; }
grep -q '^| all 3 random worlds | classical | 3 | ' "$T/rtable" || { echo "FAIL: no random overall row: $(cat "$T/rtable")"; fail=1; }
python3 - "$T" $base <<'PY' || fail=1
import json, re, sys
t, base = sys.argv[1], int(sys.argv[2])
s = json.load(open(f"{t}/random/suite.json"))
assert s["random"] == {"worlds": 3, "seed_base": base, "layout": "mix"}, s["random"]
assert s["episodes_per_world"] == 1 and s["jitter"]["obstacle_m"] == 0.0, s["jitter"]
names = [w["world"] for w in s["worlds"]]
assert [int(n.rsplit("_", 1)[1]) for n in names] == [base, base + 1, base + 2], names
layouts = {g["layout"]: g["worlds"] for g in s["layouts"]}
for n in names:
    kind = re.match(r"random_(office|corridors)_", n)
    assert (kind.group(1) if kind else "room") in layouts, (n, layouts)
assert sum(layouts.values()) == 3 and s["overall"]["episodes"] == 3, s["layouts"]
seeds = [w["per_episode"][0]["seed"] for w in s["worlds"]]
assert len(set(seeds)) == 3, seeds  # each world's episodes draw their own noise
rows = open(f"{t}/rtable").read()
for g in s["layouts"]:
    n = g["worlds"]
    assert f"| {n} random {g['layout']} world{'s' if n > 1 else ''} | classical | {n} |" in rows, rows
print("OK: random worlds by layout")
PY
out=$("$eval_bin" --random 2 --suite "$T/suite" 2>&1); rc=$?
{ [ $rc -ne 0 ] && [ $rc -lt 128 ]; } || { echo "FAIL: --random with --suite: exit $rc: $out"; fail=1; }
out=$("$eval_bin" --world two_static --layout office 2>&1); rc=$?
{ [ $rc -ne 0 ] && [ $rc -lt 128 ]; } || { echo "FAIL: --layout without --random: exit $rc: $out"; fail=1; }
out=$("$eval_bin" --suite "$T/empty" --episodes 1 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "$T/empty: no \*.yaml" <<<"$out"; } || { echo "FAIL: empty suite: exit $rc: $out"; fail=1; }
out=$("$eval_bin" --suite "$T/suite" --world two_static --episodes 1 2>&1); rc=$?
{ [ $rc -ne 0 ] && [ $rc -lt 128 ]; } || { echo "FAIL: --suite with --world: exit $rc: $out"; fail=1; }
out=$("$eval_bin" --world "$worlds/two_static.yaml" --world "$T/suite/two_static.yaml" --episodes 1 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "two worlds named 'two_static'" <<<"$out"; } || { echo "FAIL: duplicate names: exit $rc: $out"; fail=1; }
[ $fail -eq 0 ] && echo "suite test passed"
exit $fail
