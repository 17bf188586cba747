#!/usr/bin/env bash
# activeslam_eval --mode explore on a small world without a goal, both strategies on the same
# episodes: the aggregates agree with the episodes, every episode carries its coverage series
# and, with --save-failures, a replay command; tools/coverage_plot.py puts both runs on one
# plot and refuses what is not an explore evaluation, naming the file and field; shards of an
# explore run merge into the unsplit run; --explore-config is read and refused by name.
# usage: explore_eval_test.sh ACTIVESLAM_EVAL WORLD PYTHON REPO
set -euo pipefail
eval_=$1; world=$2; py=$3; repo=$4
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
for s in nearest information; do
  "$eval_" --world "$world" --mode explore --explore-strategy "$s" --episodes 2 --workers 2 --seed 3 \
      --save-failures "$out/failures-$s" --out "$out/$s" > "$out/$s.txt" 2>/dev/null
  grep -q "| explore_two_rooms | explore/$s (classical) | 2 |" "$out/$s.txt" || { echo "FAIL: $s table row:"; cat "$out/$s.txt"; exit 1; }
done
"$py" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
for s in ["nearest", "information"]:
    j = json.load(open(f"{out}/{s}/eval.json"))
    assert j["mode"] == "explore" and j["explore_strategy"] == s and j["explore_drive"] == "classical", j["mode"]
    eps = j["per_episode"]
    assert len(eps) == 2 == j["episodes"], len(eps)
    cov = [e["coverage"] for e in eps]
    assert abs(j["mean_coverage"] - sum(cov) / 2) < 1e-12 and j["min_coverage"] == min(cov), (j["mean_coverage"], cov)
    assert j["coverage_95_rate"] == sum(c >= 0.95 for c in cov) / 2, j["coverage_95_rate"]
    assert j["max_ate_rmse_m"] == max(e["ate_rmse_m"] for e in eps), j["max_ate_rmse_m"]
    for e in eps:
        ts = [p["t_s"] for p in e["coverage_over_time"]]
        assert len(ts) >= 3 and ts == sorted(ts), ts[:5]
        assert abs(e["coverage_over_time"][-1]["coverage"] - e["coverage"]) < 1e-9, e["coverage"]
        # A replay exactly where the episode did not finish exploring.
        assert bool(e["replay"]) == (e["outcome"] != "explored"), (e["outcome"], e["replay"])
        if e["replay"]:
            assert f"--mode explore --explore-strategy {s} --explore-drive classical" in e["replay"], e["replay"]
a, b = (json.load(open(f"{out}/{s}/eval.json"))["per_episode"] for s in ["nearest", "information"])
assert [e["seed"] for e in a] == [e["seed"] for e in b], "the strategies ran different episodes"
print("OK eval rows")
PY
# Two shards of an information run with an explorer settings file, merged, are the unsplit
# run but for its wall times; a settings file with an unknown key is refused by name.
printf 'keep_margin: 0.5\n' > "$out/explore.yaml"
common=(--world "$world" --mode explore --explore-strategy information --episodes 2 --seed 3 --explore-config "$out/explore.yaml")
"$eval_" "${common[@]}" --workers 1 --out "$out/whole" > /dev/null 2>&1
for k in 0 1; do "$eval_" "${common[@]}" --shard "$k/2" --out "$out/shards" > /dev/null 2>&1; done
"$eval_" --merge "$out/shards/shard_0_of_2.json" "$out/shards/shard_1_of_2.json" --out "$out/merged" > /dev/null 2>&1
"$py" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in ("wall_time_s", "policy_forward_us_median")}
    return [strip(v) for v in j] if isinstance(j, list) else j
whole, merged = (json.load(open(f"{out}/{d}/eval.json")) for d in ("whole", "merged"))
assert whole["explore_config"] == f"{out}/explore.yaml", whole["explore_config"]
assert strip(whole) == strip(merged), "the merged shards differ from the unsplit run"
assert len(merged["per_episode"]) == 2, len(merged["per_episode"])
PY
printf 'keep_margn: 1\n' > "$out/bad.yaml"
set +e; msg=$("$eval_" --world "$world" --mode explore --episodes 1 --explore-config "$out/bad.yaml" 2>&1); rc=$?; set -e
[ "$rc" -eq 2 ] || { echo "FAIL: bad explorer settings: exit $rc"; exit 1; }
grep -qF "activeslam_eval: invalid explorer settings: $out/bad.yaml" <<<"$msg" && grep -qF "unknown key 'keep_margn'" <<<"$msg" \
  || { echo "FAIL: bad explorer settings: unclear: $msg"; exit 1; }
echo "OK sharded explore and explorer settings"
"$py" "$repo/tools/coverage_plot.py" "$out/nearest/eval.json" "$out/information/eval.json" --out "$out/coverage.png" \
  | grep -q "wrote $out/coverage.png (nearest (classical), information (classical))" || { echo "FAIL: coverage_plot.py labels"; exit 1; }
[ "$(head -c 8 "$out/coverage.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "FAIL: coverage.png is not a PNG"; exit 1; }
# Refusals: not JSON, a goal-mode result, an episode without its series.
echo '{"mode": ' > "$out/broken.json"
"$py" -c 'import json,sys; j=json.load(open(sys.argv[1])); j["mode"]="classical"; json.dump(j,open(sys.argv[2],"w"))' \
  "$out/nearest/eval.json" "$out/goal.json"
"$py" -c 'import json,sys; j=json.load(open(sys.argv[1])); del j["per_episode"][1]["coverage_over_time"]; json.dump(j,open(sys.argv[2],"w"))' \
  "$out/nearest/eval.json" "$out/noseries.json"
refused() {
  local file=$1 must=$2 msg rc
  set +e; msg=$("$py" "$repo/tools/coverage_plot.py" "$file" --out "$out/x.png" 2>&1); rc=$?; set -e
  [ "$rc" -eq 2 ] || { echo "FAIL: $file: exit $rc"; exit 1; }
  grep -qF "$file: $must" <<<"$msg" || { echo "FAIL: $file: unclear: $msg"; exit 1; }
  [ ! -e "$out/x.png" ] || { echo "FAIL: $file: wrote a plot"; exit 1; }
}
refused "$out/broken.json" "not valid JSON"
refused "$out/goal.json" "mode: expected an activeslam_eval --mode explore result, got classical"
refused "$out/noseries.json" "per_episode[explore_two_rooms episode 1].coverage_over_time: missing or empty"
echo "OK explore eval and coverage plot"
