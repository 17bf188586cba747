"""tools/ray_pipeline.py on a local Ray of 2 CPUs that each test starts and stops: the tiny
model pipeline end to end, sharded evaluations equal to the unsharded ones, and a shard whose
Ray worker is killed run again to the same result; no Ray process is left running."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from ray_pipeline import strip_timing
from testing import run_tests

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BUILD = os.environ.get("ACTIVESLAM_BUILD_DIR", os.path.join(REPO, "build"))
PY = sys.executable


def pipeline(args, tmp, **kw):
    """ray_pipeline.py with a local Ray of 2 CPUs in its own session folder under tmp."""
    ray_dir = tempfile.mkdtemp(prefix="rt", dir="/tmp")  # short: Ray's socket paths must fit
    cmd = [PY, os.path.join(REPO, "tools", "ray_pipeline.py"), args[0], "--num-cpus", "2",
           "--ray-temp-dir", ray_dir, "--build-dir", BUILD, "--no-progress", *args[1:]]
    return subprocess.Popen(cmd, cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw), ray_dir


def finish(p, ray_dir, what):
    out, _ = p.communicate(timeout=600)
    assert p.returncode == 0, f"{what} exited {p.returncode}:\n{out[-3000:]}"
    left_running(ray_dir)
    return out


def left_running(ray_dir):
    """No process of that Ray session is running (they name its folder); then remove it."""
    for _ in range(50):
        alive = [pid for pid in os.listdir("/proc") if pid.isdigit() and ray_dir in cmdline(int(pid))]
        if not alive:
            break
        time.sleep(0.2)
    assert not alive, f"Ray processes left running: {[cmdline(int(p))[:120] for p in alive]}"
    shutil.rmtree(ray_dir, ignore_errors=True)


def cmdline(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def parent(pid):
    with open(f"/proc/{pid}/stat") as f:
        return int(f.read().rsplit(")", 1)[1].split()[1])


def short_world(tmp):
    """four_static cut to 60 steps: real episodes of the full stack, a few seconds each."""
    src = open(os.path.join(REPO, "worlds", "four_static.yaml")).read()
    lines = [("max_steps: 60" if l.startswith("max_steps:") else l) for l in src.splitlines()]
    assert "max_steps: 60" in lines, "four_static.yaml has no max_steps line to shorten"
    path = os.path.join(tmp, "short.yaml")
    open(path, "w").write("\n".join(lines) + "\n")
    return path


EVAL_ARGS = ["--episodes", "5", "--mode", "classical", "--seed", "7"]


def unsharded(tmp, world):
    out = os.path.join(tmp, "single")
    subprocess.run([os.path.join(BUILD, "activeslam_eval"), "--world", world, *EVAL_ARGS, "--workers", "1",
                    "--out", out], check=True, capture_output=True)
    return json.load(open(os.path.join(out, "eval.json")))


def test_tiny_pipeline_trains_two_seeds_distils_exports_and_evaluates_in_shards():
    with tempfile.TemporaryDirectory() as tmp:
        p, ray_dir = pipeline(["models", "tiny", "--runs-dir", f"{tmp}/runs", "--models-dir", f"{tmp}/models",
                               "--times", f"{tmp}/times.json", "--shards", "2"], tmp)
        out = finish(p, ray_dir, "the tiny pipeline")
        for seed in (1, 2):
            assert os.path.exists(f"{tmp}/runs/tiny_s{seed}/q.pt"), f"seed {seed} did not train:\n{out[-2000:]}"
        assert os.path.exists(f"{tmp}/runs/tiny_distilled/q.pt"), out[-2000:]
        card = open(f"{tmp}/models/d3qn_tiny.yaml").read()
        assert "\nevaluation:" in card and "  episodes: 8\n" in card, card[-1500:]
        ev = json.load(open(f"{tmp}/runs/tiny_distilled/eval.json"))
        assert ev["episodes"] == 8 and len(ev["per_episode"]) == 8, ev
        single = f"{tmp}/single.json"
        subprocess.run([os.path.join(BUILD, "activeslam_policy_eval"), "--model", f"{tmp}/models/d3qn_tiny.onnx",
                        "--episodes", "8", "--quiet", "--out", single], check=True, capture_output=True)
        assert json.load(open(single)) == ev, "the sharded evaluation differs from the unsharded one"
        stages = [s["stage"] for s in json.load(open(f"{tmp}/times.json"))["stages"]]
        for want in (f"train {tmp}/runs/tiny_s1", f"train {tmp}/runs/tiny_s2", "all trainings",
                     f"distill {tmp}/runs/tiny_distilled", "export and evaluate"):
            assert want in stages, (want, stages)
        # Done stages are kept on a second run: nothing trains again.
        p, ray_dir = pipeline(["models", "tiny", "--runs-dir", f"{tmp}/runs", "--models-dir", f"{tmp}/models",
                               "--times", f"{tmp}/times.json"], tmp)
        out = finish(p, ray_dir, "the tiny pipeline again")
        hows = {s["stage"]: s["how"] for s in json.load(open(f"{tmp}/times.json"))["stages"]}
        assert hows[f"train {tmp}/runs/tiny_s1"] == "run" and "[train]" not in out and "[kept]" in out, out[-2000:]


def test_sharded_evaluation_equals_the_single_process_one_and_a_killed_worker_is_retried():
    with tempfile.TemporaryDirectory() as tmp:
        world = short_world(tmp)
        want = strip_timing(unsharded(tmp, world))
        assert len(want["per_episode"]) == 5
        # 3 shards on 2 CPUs, undisturbed.
        p, ray_dir = pipeline(["eval", "--shards", "3", "--", "--world", world, *EVAL_ARGS, "--out", f"{tmp}/s3"], tmp)
        finish(p, ray_dir, "the sharded evaluation")
        assert strip_timing(json.load(open(f"{tmp}/s3/eval.json"))) == want, "3 shards differ from 1 process"
        # 2 shards; the Ray worker running shard 0 is killed while its evaluator runs.
        p, ray_dir = pipeline(["eval", "--shards", "2", "--", "--world", world, *EVAL_ARGS, "--out", f"{tmp}/s2"], tmp)
        killed, deadline = None, time.time() + 120
        while killed is None and time.time() < deadline and p.poll() is None:
            for pid in (int(x) for x in os.listdir("/proc") if x.isdigit()):
                c = cmdline(pid)
                if "activeslam_eval" in c and "--shard 0/2" in c:
                    worker = parent(pid)
                    assert "ray::" in cmdline(worker) or "default_worker" in cmdline(worker), cmdline(worker)
                    os.kill(worker, signal.SIGKILL)
                    killed = (worker, pid)
                    break
            time.sleep(0.05)
        assert killed, "never saw shard 0's evaluator running"
        out = finish(p, ray_dir, "the evaluation with a killed worker")
        assert not cmdline(killed[1]) or "activeslam_eval" not in cmdline(killed[1]), \
            "the killed worker's evaluator runs on"
        got = strip_timing(json.load(open(f"{tmp}/s2/eval.json")))
        assert got == want, f"the retried run differs from the single-process one:\n{out[-2000:]}"


def test_bad_arguments_are_refused_by_name():
    with tempfile.TemporaryDirectory() as tmp:
        r = subprocess.run([PY, os.path.join(REPO, "tools", "ray_pipeline.py"), "eval", "--", "--world", "x.yaml",
                            "--workers", "2"], cwd=tmp, capture_output=True, text=True, timeout=120)
        assert r.returncode != 0 and "--workers is set by the pipeline" in r.stderr, (r.returncode, r.stderr[-500:])
        r = subprocess.run([PY, os.path.join(REPO, "tools", "ray_pipeline.py"), "models", "--dry-run", "nosuch"],
                           cwd=tmp, capture_output=True, text=True, timeout=60)
        assert r.returncode != 0 and "unknown model 'nosuch'" in r.stderr, (r.returncode, r.stderr[-500:])


if __name__ == "__main__":
    run_tests(globals())
