"""The model pipeline and the evaluations as Ray tasks: one machine (a local Ray, the default)
or a cluster (--address), the same code.

  .venv/bin/python tools/ray_pipeline.py eval [--shards N] -- ACTIVESLAM_EVAL_FLAGS
  .venv/bin/python tools/ray_pipeline.py policy-eval [--shards N] -- ACTIVESLAM_POLICY_EVAL_FLAGS
  .venv/bin/python tools/ray_pipeline.py models [goal paper avoid camera fcrn | tiny]

eval / policy-eval: the evaluation split into N shards (default: one per CPU of the cluster),
each a task of one CPU running the C++ evaluator (`--shard K/N`); the shards come back to this
process and `--merge` writes eval.json / suite.json (activeslam_eval) or the --out file
(activeslam_policy_eval), equal to the single-process run's for the same seeds (the measured
wall times aside). A task whose worker is lost (killed, its node gone) runs again, up to
--max-retries times; an evaluator that fails is an error, not retried.

models: the shipped models' recipes (what tools/make_models.sh runs). The models named are
built side by side, each by a driver thread of its own; each training is a task of one CPU (1
torch thread), every model's runs at once, as many running as the cluster has CPUs; each
distillation a task of its --torch-threads CPUs; the evaluation of the exported network sharded
as above. `tiny` is the same pipeline in seconds (two seeds of a few thousand
steps, one distillation, export, a sharded evaluation), for the tests.

A cluster: every node has this repository, built, at the same path, and the models pipeline
needs --runs-dir on a filesystem all nodes share (the stages read the checkpoints of the ones
before them); the evaluations need no shared files. See docs/ray.md.
"""
from __future__ import annotations

import argparse
import ctypes
import dataclasses
import json
import os
import shlex
import signal
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


@dataclasses.dataclass
class Settings:
    command: str = ""              # eval | policy-eval | models
    address: str = ""              # a Ray cluster to join ("auto", or the head's host:port); "" starts a local Ray
    num_cpus: int = 0              # the local Ray's CPUs (0: this machine's)
    ray_temp_dir: str = ""         # the local Ray's session files ("": Ray's default, /tmp/ray)
    shards: int = 0                # evaluation shards (0: one per CPU of the cluster)
    max_retries: int = 3           # runs of a task whose worker was lost, after the first
    build_dir: str = "build"       # the C++ executables, relative to the repository
    runs_dir: str = "runs"         # models: run folders (a shared filesystem on a cluster)
    models_dir: str = "models"     # models: where the exported networks and cards go
    times: str = "results/make_models.json"  # models: each stage's wall time
    dry_run: bool = False          # models: print each stage's command, run nothing
    progress: bool = True


def parse(argv: list[str]) -> tuple[Settings, list[str]]:
    """Settings from the flags before `--`; what follows goes to the evaluator, or names the
    models."""
    if "--" in argv:
        i = argv.index("--")
        argv, rest = argv[:i], argv[i + 1:]
    else:
        rest = []
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("command", choices=["eval", "policy-eval", "models"])
    for f in dataclasses.fields(Settings):
        if f.name == "command":
            continue
        flag = "--" + f.name.replace("_", "-")
        if isinstance(f.default, bool):
            p.add_argument(flag, action=argparse.BooleanOptionalAction, default=f.default)
        else:
            p.add_argument(flag, type=type(f.default), default=f.default)
    if argv and argv[0] == "models":
        p.add_argument("models", nargs="*")
    a = p.parse_intermixed_args(argv)
    s = Settings(**{f.name: getattr(a, f.name) for f in dataclasses.fields(Settings)})
    if s.command == "models":
        rest = list(getattr(a, "models", [])) + rest
    if s.shards < 0 or s.max_retries < 0 or s.num_cpus < 0:
        p.error("--shards, --max-retries and --num-cpus are >= 0")
    return s, rest


def die_with_parent():
    """The child gets SIGKILL when the task's worker dies: a lost worker leaves no evaluator
    or training running on, and its retry starts clean."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def run_command(cmd: list[str], log: str | None = None) -> str:
    """Runs cmd in the repository; its stdout, or a RuntimeError with the end of its output."""
    if log:
        log = os.path.join(REPO, log)
        with open(log, "a") as f:
            r = subprocess.run(cmd, cwd=REPO, stdout=f, stderr=subprocess.STDOUT, preexec_fn=die_with_parent)
        out = ""
        if r.returncode != 0:
            with open(log) as f:
                out = f.read()[-3000:]
    else:
        r = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, preexec_fn=die_with_parent)
        out = r.stdout + r.stderr
    if r.returncode != 0:
        raise RuntimeError(f"{shlex.join(cmd)} exited {r.returncode}" + (f" (log {log})" if log else "") +
                           ":\n" + out[-3000:])
    return out if not log else ""


# ---- tasks --------------------------------------------------------------------------------

def eval_shard(tool: str, args: list[str], k: int, n: int) -> str:
    """Shard k of n of an evaluation; the shard file's text (it travels back to the driver)."""
    with tempfile.TemporaryDirectory(prefix="activeslam_shard_") as d:
        if tool == "activeslam_eval":
            run_command([tool_path(tool), *args, "--shard", f"{k}/{n}", "--workers", "1", "--out", d])
            path = os.path.join(d, f"shard_{k}_of_{n}.json")
        else:
            path = os.path.join(d, "shard.json")
            run_command([tool_path(tool), *args, "--shard", f"{k}/{n}", "--threads", "1", "--quiet", "--out", path])
        with open(path) as f:
            return f.read()


def started_stage(cmd: list[str], log: str | None) -> float:
    """A pipeline stage: runs cmd (its output to log); when it started (time.time())."""
    t0 = time.time()
    run_command(cmd, log)
    return t0


def timed_stage(cmd: list[str], log: str | None) -> float:
    """A pipeline stage: runs cmd (its output to log); its wall time, s."""
    start = started_stage(cmd, log)
    return time.time() - start


def tool_path(tool: str) -> str:
    return os.path.join(REPO, os.environ.get("ACTIVESLAM_PIPELINE_BUILD", "build"), tool)


# ---- evaluation ---------------------------------------------------------------------------

FORBIDDEN = {"activeslam_eval": ("--workers", "--shard", "--merge"),
             "activeslam_policy_eval": ("--threads", "--shard", "--merge", "--parity", "--trace")}


def split_out(args: list[str]) -> tuple[list[str], str]:
    """The evaluator's flags without --out, and --out's value."""
    rest, out, i = [], "", 0
    while i < len(args):
        if args[i] == "--out" and i + 1 < len(args):
            out, i = args[i + 1], i + 2
        elif args[i].startswith("--out="):
            out, i = args[i].split("=", 1)[1], i + 1
        else:
            rest.append(args[i])
            i += 1
    return rest, out


def check_eval_args(s: Settings, tool: str, args: list[str]):
    if not args:
        raise SystemExit(f"ray_pipeline.py {s.command}: give the evaluator's flags after --")
    for a in args:
        if a.split("=")[0] in FORBIDDEN[tool]:
            raise SystemExit(f"ray_pipeline.py {s.command}: {a.split('=')[0]} is set by the pipeline "
                             "(one CPU per shard): leave it out")


def sharded_eval(s: Settings, ray, tool: str, args: list[str]) -> int:
    args, out = split_out(args)
    n = s.shards or max(1, int(ray.cluster_resources().get("CPU", 1)))
    task = ray.remote(num_cpus=1, max_retries=s.max_retries, retry_exceptions=False)(eval_shard)
    t0 = time.time()
    pending = {task.remote(tool, args, k, n): k for k in range(n)}
    texts: dict[int, str] = {}
    bar = progress_bar(s, n, f"{tool} shards")
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        k = pending.pop(done[0])
        try:
            texts[k] = ray.get(done[0])
        except Exception as e:  # an evaluator that failed: its error, the others cancelled
            for ref in pending:
                ray.cancel(ref, force=True)
            print(f"ray_pipeline.py {s.command}: shard {k}/{n} failed: {e}", file=sys.stderr)
            return 1
        bar.update(1)
    bar.close()
    wall_s = time.time() - t0
    with tempfile.TemporaryDirectory(prefix="activeslam_merge_") as d:
        files = []
        for k, text in sorted(texts.items()):
            files.append(os.path.join(d, f"shard_{k}_of_{n}.json"))
            with open(files[-1], "w") as f:
                f.write(text)
        cmd = [tool_path(tool), "--merge", *files] + (["--out", out] if out else [])
        r = subprocess.run(cmd, cwd=REPO, text=True)
    print(f"{n} shards on Ray in {wall_s:.1f} s", file=sys.stderr)
    return r.returncode


# ---- models -------------------------------------------------------------------------------
# Each recipe: runs ("folder", [flags]) trained side by side with the model's common flags,
# then distillations ("student", "teacher,teacher", [flags]) in order; set, the last student
# ships, otherwise the runs' best.pt together (an ensemble when there are several).
# d3qn_goal: two networks trained side by side (about 45 min each on one core): train_dqn.py's
# defaults (72 motion-compensated sectors, worlds with 1-2 people, 2.4M steps, 256/128 wide)
# with 5 stacked frames, the weights' moving average, and replay of failed worlds, 30% of the
# episodes in one and 50% in the other; the mean of their Q-values then teaches one narrower
# network (128/64, random start; 6 DAgger rounds of 250k states, 3 epochs each; 15 min alone
# on the machine with 2 torch threads), 4x faster in OpenCV, which ships.
# d3qn_paper: one network distilled (tools/distill.py, 11-25 min each) in two steps from seven
# networks trained the same way, seeds 2 to 8 (38-50 min each): the same observation on the
# paper reward with gamma 0.995 (a collision's loss of the rest of the episode weighs more),
# worlds with 1-2 people, frames 0, 1, 2, 4 and 8 steps back, a 0.10 m collision margin in
# training, the moving average, replay of failed worlds (50%), a convolutional front (16
# channels), 2.1M steps, validated on 128 worlds every 150k steps (its episodes run to 500
# steps), every validated network kept. The teachers are the final (2.1M-step) networks,
# online for seeds 2, 3 and 7, the moving average for 4, 5, 6 and 8: of the snapshots scored
# on 512 more validation worlds (2^61 + 1000 on), each run's best. The mean of seeds 2-6
# teaches a student; that student, weighted 5, beside seeds 7 and 8 teaches two students
# (DAgger seeds 1 and 2); the equal mean of those three teaches the network shipped. An
# ensemble is as good as its student but slower in OpenCV.
# The shipped d3qn_goal and d3qn_paper cards name teachers rebuilt from ONNX files by
# tools/import_onnx.py (equal to them within 1e-5): this pipeline trains every teacher from
# scratch instead, so its networks are the same recipe but not bit-identical to the shipped
# files.
# d3qn_avoid: the hybrid mode's avoidance network, a paper-reward D3QN of 3 frames, 1.5M
# steps, none of the above but gamma 0.995 (the hybrid's rollout check was tuned with it).
# d3qn_camera: the goal recipe on the camera's pseudo-scan of the true depth (camera mode).
# fcrn_depth: tools/train_fcrn.py's defaults (12,000 rendered frames, 5 epochs).
# Each ships the network that scored best on the validation worlds (best.pt), which are
# neither training worlds nor the evaluation's.

def paper_recipe():
    v = "validated"
    run = [f"paper_conv16_pm1_s{k}" for k in range(2, 9)]
    t5 = ",".join([f"{{runs}}/{run[0]}/{v}/online_2100000.pt", f"{{runs}}/{run[1]}/{v}/online_2100000.pt",
                   f"{{runs}}/{run[2]}/{v}/ema_2100000.pt", f"{{runs}}/{run[3]}/{v}/ema_2100000.pt",
                   f"{{runs}}/{run[4]}/{v}/ema_2100000.pt"])
    s78 = f"{{runs}}/{run[5]}/{v}/online_2100000.pt,{{runs}}/{run[6]}/{v}/ema_2100000.pt"
    return dict(
        runs=[(r, ["--seed", str(k)]) for k, r in zip(range(2, 9), run)],
        args=["--reward", "paper", "--gamma", "0.995", "--people-min", "1", "--total-steps", "2100000",
              "--eps-fraction", "0.17", "--validation-episodes", "128", "--validate-steps", "150000",
              "--stack", "5", "--frame-offsets", "0,1,2,4,8", "--collision-margin-m", "0.1",
              "--ema-decay", "0.9995", "--replay-failures", "0.5", "--conv-channels", "16",
              "--keep-validated"],
        stages=[("distill_paper_5t", t5, []),
                ("distill_paper_7t_s1", "{runs}/distill_paper_5t/best.pt," + s78, ["--teacher-weights", "5,1,1", "--seed", "1"]),
                ("distill_paper_7t_s2", "{runs}/distill_paper_5t/best.pt," + s78, ["--teacher-weights", "5,1,1", "--seed", "2"]),
                ("distill_paper_students_s3", "{runs}/distill_paper_7t_s1/best.pt,{runs}/distill_paper_7t_s2/best.pt,"
                 "{runs}/distill_paper_5t/best.pt", ["--seed", "3"])],
        eval_episodes=200)


RECIPES = {
    "goal": lambda: dict(
        runs=[("goal_st5_plr3_ema_s1", ["--replay-failures", "0.3"]),
              ("goal_st5_plr5_ema_s1", ["--replay-failures", "0.5"])],
        args=["--reward", "goal", "--stack", "5", "--ema-decay", "0.9995"],
        stages=[("distill_goal_h128_r6_s2", "{runs}/goal_st5_plr3_ema_s1/best.pt,{runs}/goal_st5_plr5_ema_s1/best.pt",
                 ["--student-hidden", "128", "--student-stream-hidden", "64", "--rounds", "6", "--epochs", "3",
                  "--seed", "2", "--torch-threads", "2"])],
        eval_episodes=200),
    "paper": paper_recipe,
    "avoid": lambda: dict(
        runs=[("d3qn_paper_s1", [])],
        args=["--reward", "paper", "--gamma", "0.995", "--people-min", "0", "--total-steps", "1500000",
              "--eps-fraction", "0.24", "--validation-episodes", "128", "--validate-steps", "150000"],
        stages=[], eval_episodes=200),
    "camera": lambda: dict(runs=[("d3qn_camera_s1", [])], args=["--reward", "goal", "--sensor", "camera"],
                           stages=[], eval_episodes=200),
    # The pipeline end to end in seconds: two seeds, one distillation, export, a sharded evaluation.
    "tiny": lambda: dict(
        runs=[("tiny_s1", ["--seed", "1"]), ("tiny_s2", ["--seed", "2"])],
        args=["--reward", "goal", "--sectors", "24", "--hidden", "32", "--stream-hidden", "16",
              "--total-steps", "3000", "--learning-starts", "500", "--buffer-size", "5000",
              "--validate-steps", "3000", "--validation-episodes", "8", "--checkpoint-steps", "3000"],
        stages=[("tiny_distilled", "{runs}/tiny_s1/best.pt,{runs}/tiny_s2/best.pt",
                 ["--rounds", "1", "--steps-per-round", "2000", "--epochs", "1", "--validation-episodes", "8"])],
        eval_episodes=8),
}
ALL_MODELS = ["goal", "paper", "avoid", "camera", "fcrn"]


RECORD_LOCK = threading.Lock()


def record(s: Settings, model: str, stage: str, wall_s: float, how: str):
    """One stage's wall time into s.times (a stage done before, `kept`, keeps its time)."""
    with RECORD_LOCK:
        record_locked(s, model, stage, wall_s, how)


# The tree the pipeline started from (tools/stamp.sh's commit, taken before any stage writes
# models/): every stage it records was built by that.
START_STAMP: dict = {}


def record_locked(s: Settings, model: str, stage: str, wall_s: float, how: str):
    path = os.path.join(REPO, s.times)
    d = json.load(open(path)) if os.path.exists(path) else {"stages": []}
    st = START_STAMP or stamp()
    new = {"model": model, "stage": stage, "wall_s": int(round(wall_s)), "how": how, "commit": st["commit"]}
    old = [i for i, x in enumerate(d["stages"]) if (x["model"], x["stage"]) == (model, stage)]
    if not old:
        d["stages"].append(new)
    elif how != "kept":
        d["stages"][old[0]] = new
    d["machine"] = st["machine"]
    d["commit"] = st["commit"]
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path + ".tmp", "w") as f:
        json.dump(d, f, indent=2)
    os.replace(path + ".tmp", path)


def stamp() -> dict:
    """tools/stamp.sh's commit (-dirty for changes outside the results) and machine."""
    out = subprocess.run(["bash", "-c", 'source tools/stamp.sh && printf "%s\\n%s\\n" "$commit" "$machine"'],
                         cwd=REPO, capture_output=True, text=True, check=True).stdout.splitlines()
    return {"commit": out[0], "machine": out[1]}


# What an evaluation measures of the machine rather than computes: its sharded and unsharded
# results differ only here.
TIMING = {"wall_time_s", "policy_forward_us_median", "mean_policy_forward_us"}


def strip_timing(x):
    """An evaluation's JSON without the TIMING fields."""
    if isinstance(x, dict):
        return {k: strip_timing(v) for k, v in x.items() if k not in TIMING}
    if isinstance(x, list):
        return [strip_timing(v) for v in x]
    return x


def torch_threads(flags: list[str]) -> int:
    return int(flags[flags.index("--torch-threads") + 1]) if "--torch-threads" in flags else 1


def build_model(s: Settings, ray, name: str) -> None:
    py = sys.executable
    # Relative to the repository (the stages run there), as the cards and settings name them.
    runs, models = s.runs_dir, s.models_dir
    os.makedirs(os.path.join(REPO, runs), exist_ok=True)
    built_by = f"bash tools/make_models.sh {name}"
    stage = None if s.dry_run else ray.remote(max_retries=s.max_retries, retry_exceptions=False)(timed_stage)
    if name == "fcrn":
        run = os.path.join(runs, "fcrn_s1")
        if os.path.exists(os.path.join(REPO, run, "fcrn.pt")):
            show(s, "kept", run)
            record(s, "fcrn", "train", 0, "kept")
        else:
            cmd = [py, "tools/train_fcrn.py", "--out", run, "--no-progress"]
            show(s, "train", shlex.join(cmd))
            if not s.dry_run:
                record(s, "fcrn", "train", ray.get(stage.options(num_cpus=1).remote(cmd, run + ".log")), "run")
        for cmd in ([py, "tools/train_fcrn.py", "--epochs", "0", "--out", run, "--export", "fcrn_depth",
                     "--built-by", built_by],
                    [tool_path("activeslam_depth_eval"), "--parity"]):
            show(s, "export", shlex.join(cmd))
            if not s.dry_run:
                ray.get(stage.options(num_cpus=1).remote(cmd, None))
        return
    r = RECIPES[name]()
    fill = lambda text: text.replace("{runs}", runs)
    # Trainings: every unfinished run at once, each a task of one CPU.
    nets, refs = [], {}
    t0 = time.time()
    for folder, extra in r["runs"]:
        run = os.path.join(runs, folder)
        nets.append(os.path.join(run, "best.pt"))
        if os.path.exists(os.path.join(REPO, run, "q.pt")):
            show(s, "kept", run)
            record(s, name, f"train {run}", 0, "kept")
            continue
        how = "resumed" if os.path.exists(os.path.join(REPO, run, "checkpoint.pt")) else "run"
        os.makedirs(os.path.join(REPO, run), exist_ok=True)
        cmd = [py, "tools/train_dqn.py", "--algo", "d3qn", "--seed", "1", *r["args"], *extra,
               "--out", run, "--resume", "--no-progress"]
        show(s, "train", shlex.join(cmd))
        if not s.dry_run:
            refs[stage.options(num_cpus=1).remote(cmd, run + ".log")] = (folder, how)
    if refs:
        bar = progress_bar(s, len(refs), f"{name}: trainings")
        while refs:
            done, _ = ray.wait(list(refs), num_returns=1)
            folder, how = refs.pop(done[0])
            try:
                wall_s = ray.get(done[0])
            except Exception as e:
                raise SystemExit(f"ray_pipeline.py models: training {folder} failed: {e}")
            record(s, name, f"train {os.path.join(runs, folder)}", wall_s, how)
            bar.update(1)
        bar.close()
        record(s, name, "all trainings", time.time() - t0, "run")
    # Distillations in order: each student may teach the next.
    for student, teachers, flags in r["stages"]:
        out = os.path.join(runs, student)
        if os.path.exists(os.path.join(REPO, out, "q.pt")):
            show(s, "kept", out)
            record(s, name, f"distill {out}", 0, "kept")
        else:
            cmd = [py, "tools/distill.py", "--teachers", fill(teachers), *flags, "--out", out, "--no-progress"]
            show(s, "distill", shlex.join(cmd))
            if not s.dry_run:
                try:
                    wall_s = ray.get(stage.options(num_cpus=torch_threads(flags)).remote(cmd, out + ".log"))
                except Exception as e:
                    raise SystemExit(f"ray_pipeline.py models: distilling {student} failed: {e}")
                record(s, name, f"distill {out}", wall_s, "run")
        nets = [os.path.join(out, "best.pt")]
    # Export, evaluate (sharded), write the evaluation into the card, check OpenCV's parity.
    model = f"d3qn_{name}"
    onnx = os.path.join(models, model + ".onnx")
    export = [py, "tools/export_onnx.py", *nets, "--name", model, "--out-dir", models, "--built-by", built_by]
    show(s, "export", shlex.join(export))
    if s.dry_run:
        return
    # Timed from the export's start, not from its submission: side by side with other models'
    # trainings it may wait for a CPU first.
    started = ray.remote(max_retries=s.max_retries, retry_exceptions=False)(started_stage)
    t0 = ray.get(started.options(num_cpus=1).remote(export, None))
    evaluation = os.path.join(os.path.dirname(nets[0]), "eval.json")
    rc = sharded_eval(s, ray, "activeslam_policy_eval",
                      ["--model", onnx, "--episodes", str(r["eval_episodes"]), "--out", evaluation])
    if rc != 0:
        raise SystemExit(f"ray_pipeline.py models: evaluating {onnx} failed")
    ray.get(stage.options(num_cpus=1).remote(export + ["--evaluation", evaluation], None))
    ray.get(stage.options(num_cpus=1).remote([tool_path("activeslam_policy_eval"), "--model", onnx, "--parity"], None))
    record(s, name, "export and evaluate", time.time() - t0, "run")


# ---- driver -------------------------------------------------------------------------------

def show(s: Settings, what: str, text: str):
    print(f"[{what}] {text}", file=sys.stderr, flush=True)


class NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def progress_bar(s: Settings, total: int, desc: str):
    if not s.progress:
        return NoBar()
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, file=sys.stderr)


def start_ray(s: Settings):
    import ray
    # The executables and the Python binding (train_dqn.py, distill.py) of that build, on
    # every worker.
    build = os.path.join(REPO, s.build_dir)
    os.environ["ACTIVESLAM_PIPELINE_BUILD"] = build
    env = {"env_vars": {"ACTIVESLAM_PIPELINE_BUILD": build, "ACTIVESLAM_BUILD_DIR": build}}
    if s.address:
        ray.init(address=s.address, runtime_env=env, log_to_driver=False)
    else:
        kw = dict(num_cpus=s.num_cpus or os.cpu_count(), include_dashboard=False, runtime_env=env,
                  log_to_driver=False)
        if s.ray_temp_dir:
            kw["_temp_dir"] = os.path.abspath(s.ray_temp_dir)
        ray.init(**kw)
    return ray


def main(argv=None) -> int:
    s, rest = parse(sys.argv[1:] if argv is None else argv)
    tool = {"eval": "activeslam_eval", "policy-eval": "activeslam_policy_eval"}.get(s.command)
    if tool:
        check_eval_args(s, tool, rest)
    else:
        for name in rest:
            if name not in RECIPES and name != "fcrn":
                raise SystemExit(f"ray_pipeline.py models: unknown model '{name}' ({', '.join(ALL_MODELS)}, tiny)")
    if s.command == "models" and s.dry_run:
        for name in rest or ALL_MODELS:
            build_model(s, None, name)
        return 0
    START_STAMP.update(stamp())
    ray = start_ray(s)
    try:
        if tool:
            return sharded_eval(s, ray, tool, rest)
        names = rest or ALL_MODELS
        # One driver thread per model: a model's stages wait on its own tasks only, so one
        # that trains for an hour does not hold back another's distillation and evaluation.
        t0 = time.time()
        with ThreadPoolExecutor(len(names)) as pool:
            for f in [pool.submit(build_model, s, ray, name) for name in names]:
                f.result()
        if len(names) > 1:
            record(s, "+".join(names), "all, side by side", time.time() - t0, "run")
        return 0
    finally:
        ray.shutdown()


if __name__ == "__main__":
    sys.exit(main())
