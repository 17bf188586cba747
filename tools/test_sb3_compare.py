"""tools/sb3_compare.py end to end, tiny (ctest python.sb3_compare): both learners train 6,400
steps (updates from step 5,000), validate twice on 8 worlds and are scored on 8 test worlds;
the JSON holds both with their curves, rates and settings, and bad flags are refused."""
import atexit
import csv
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
from testing import run_tests  # noqa: E402

TMP = tempfile.mkdtemp(prefix="activeslam_sb3_compare_")
atexit.register(shutil.rmtree, TMP, ignore_errors=True)  # the two runs' checkpoints and logs
OUT, JSON = os.path.join(TMP, "run"), os.path.join(TMP, "compare.json")
STEPS, EVERY, EPISODES = 6400, 3200, 8
run = subprocess.run([sys.executable, os.path.join(TOOLS, "sb3_compare.py"), "--total-steps", str(STEPS),
                      "--validate-steps", str(EVERY), "--validation-episodes", str(EPISODES),
                      "--test-episodes", str(EPISODES), "--seed", "3", "--out", OUT, "--json", JSON,
                      "--progress-every-s", "5"], capture_output=True, text=True)


def result():
    assert run.returncode == 0, run.stdout + run.stderr
    with open(JSON) as f:
        return json.load(f)


def test_both_learners_with_their_figures():
    r = result()
    assert sorted(r["learners"]) == ["project", "sb3"], r["learners"].keys()
    assert r["machine"]["cores"] >= 1 and r["machine"]["cpu"] and r["commit"]
    assert r["settings"]["total_steps"] == STEPS and r["settings"]["seed"] == 3
    assert r["settings"]["num_envs"] == 16 and "--seed 3" in r["settings"]["project_command"]
    assert r["settings"]["sb3_env"]["random_world"]["people_min"] == 1
    for name, L in r["learners"].items():
        assert L["steps"] == STEPS, (name, L["steps"])
        curve = L["validation_curve"]
        assert [c[0] for c in curve] == [EVERY, STEPS], (name, curve)
        assert 0 < curve[0][1] < curve[1][1] and abs(curve[1][1] - L["train_wall_s"]) < 0.01, (name, curve)
        assert abs(L["env_steps_per_s"] - STEPS / L["train_wall_s"]) < 1e-6, name
        assert L["process_wall_s"] > L["train_wall_s"], name
        for _, _, goal in curve:
            assert 0.0 <= goal <= 1.0 and (goal * EPISODES).is_integer(), (name, goal)
        assert L["best_validation"]["step"] in (EVERY, STEPS), name
        first = next((c for c in curve if c[2] >= r["goal_rate_target"]), None)
        to_target = L["wall_s_to_goal_rate_0_90"]
        assert to_target is None if first is None else abs(to_target - first[1]) < 0.01, name
        t = L["test"]
        assert abs(t["goal"] + t["collision"] + t["timeout"] - 1.0) < 1e-9, (name, t)
        assert all((v * EPISODES).is_integer() for v in t.values()), (name, t)


def test_each_learner_logs_csv_in_its_folder():
    result()
    for name in ("project", "sb3"):
        with open(os.path.join(OUT, name, "validation.csv")) as f:
            rows = list(csv.reader(f))
        assert [int(row[0]) for row in rows] == [EVERY, STEPS], (name, rows)
    monitors = glob.glob(os.path.join(OUT, "sb3", "monitor", "*.monitor.csv"))
    assert len(monitors) == 16, monitors
    with open(os.path.join(OUT, "project", "episodes.csv")) as f:
        assert next(csv.reader(f))[0] == "step"


def test_bad_flags_are_refused_by_name():
    for flags, named in ((["--cores", "0"], "--cores"), (["--total-steps", "0"], "--total-steps"),
                         (["--role", "ppo"], "--role")):
        r = subprocess.run([sys.executable, os.path.join(TOOLS, "sb3_compare.py")] + flags,
                           capture_output=True, text=True)
        assert r.returncode == 2 and named in r.stderr, (flags, r.returncode, r.stderr)


if __name__ == "__main__":
    run_tests(globals())
