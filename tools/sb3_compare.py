"""The project's learner beside Stable-Baselines3's DQN: the same env, steps and seed.

  python tools/sb3_compare.py --total-steps 400000 --seed 1 --validate-steps 50000

One file, CleanRL style: the settings are the dataclass below (every field is a flag), the
seed goes to both learners in one place (`learner_settings`), and each learner's CSV logs go to
its own folder under --out. The two learners train side by side, each in its own process
pinned to its own core (`taskset -c`, `nice`, one torch thread):

  project  tools/train_dqn.py as it ships (D3QN over the C++ VecEnv), its defaults except the
           step count, seed, vector size and validation cadence set here
  sb3      stable_baselines3.DQN("MlpPolicy") on tools/activeslam_env.py's ActiveSlamEnv in a
           DummyVecEnv of the same size, with the observation, reward terms, action table and
           random-world distribution (people included) of train_dqn's make_envs, and the
           hyperparameters the two share: buffer, batch, learning rate and its linear decay,
           gamma, n-step returns, learning_starts, the hard target copy every
           target_update_steps env steps, epsilon's linear decay, gradient clipping, one update
           per vector step, two hidden ReLU layers of the same width; the learner sees the
           reward times train_dqn's reward_scale (a reward wrapper)

What SB3's DQN lacks of the project learner: the dueling streams (value and advantage heads of
stream_hidden), the double-Q target (SB3 takes the target network's own max), and per-env
exploration (SB3 draws one coin per vector step: every env explores or none does). Its env
differs where Gymnasium's API makes it: one Python env per robot stepped in a Python loop, a
world per episode drawn from each env's generator (seeded seed + i by make_vec_env) instead of
train_dqn's consecutive world seeds seed * 10^9 + k, and one unused world built per episode by
the one-world VecEnv's auto-reset.

Both are validated by train_dqn.validate (the same worlds from 2^61, greedy) every
--validate-steps, SB3's through a callback; the best network of each is kept, and both best
networks are scored by one evaluator: the Python greedy loop over train_dqn's make_envs
(training=False: contact is a collision) on the held-out test worlds activeslam_policy_eval
uses (seeds from 2^62, its default world distribution). The result goes to --json; a
learner's env_steps_per_s is its steps over the wall time from the start of training to its
last validation, the validations included (the same worlds and count for both), and
wall_s_to_goal_rate_0_90 that wall time at the first validation of 0.90 goals or more.
"""
from __future__ import annotations

import csv
import dataclasses
import glob
import json
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
import torch  # noqa: E402
import torch.nn as nn  # noqa: E402

import train_dqn  # noqa: E402  (imports the binding from ACTIVESLAM_BUILD_DIR)

TEST_SEED_BASE = 2**62  # activeslam_policy_eval's held-out worlds; training never reaches them
GOAL_RATE_TARGET = 0.90
# The step counts in each learner's log: train_dqn's tqdm bar, train_sb3's progress line.
PROGRESS = dict(project=r"(\d+)/\d+ ", sb3=r"sb3 step (\d+)/")


@dataclass
class CompareSettings:
    total_steps: int = 400_000      # env steps per learner, summed over the vector
    seed: int = 1
    num_envs: int = 16              # worlds stepped per vector step, both learners
    validate_steps: int = 50_000
    validation_episodes: int = 200
    test_episodes: int = 200        # held-out worlds from 2^62 scored at the end
    cores: str = "0,1"              # the project learner's core, SB3's core
    nice: int = 10
    out: str = "runs/sb3_compare"
    json: str = "results/sb3_compare.json"
    role: str = "both"              # both | sb3 (the SB3 learner alone: how `both` starts it)
    progress_every_s: float = 60.0


def parse_settings(argv=None) -> CompareSettings:
    p = train_dqn.settings_parser(CompareSettings, __doc__.split("\n")[0])
    c = CompareSettings(**vars(p.parse_args(argv)))
    if c.role not in ("both", "sb3"):
        p.error(f"--role must be both or sb3, got '{c.role}'")
    cores = c.cores.split(",")
    if len(cores) != 2 or not all(k.isdigit() for k in cores):
        p.error(f"--cores must be two core numbers, e.g. 0,1, got '{c.cores}'")
    for name in ("total_steps", "num_envs", "validate_steps", "validation_episodes", "test_episodes"):
        if getattr(c, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1, got {getattr(c, name)}")
    return c


def learner_settings(c: CompareSettings) -> train_dqn.Settings:
    """train_dqn's settings of this comparison: its defaults but for what the comparison sets.
    SB3's env, hyperparameters and validation are read from these too."""
    return train_dqn.Settings(total_steps=c.total_steps, seed=c.seed, num_envs=c.num_envs,
                              validate_steps=c.validate_steps,
                              validation_episodes=c.validation_episodes,
                              out=os.path.join(c.out, "project"), keep_validated=True,
                              # one checkpoint, at the end: SB3 writes none mid-run
                              checkpoint_steps=10 * c.total_steps + c.num_envs)


def project_command(c: CompareSettings) -> list[str]:
    s = learner_settings(c)
    return [sys.executable, os.path.join(TOOLS, "train_dqn.py"), "--total-steps", str(s.total_steps),
            "--seed", str(s.seed), "--num-envs", str(s.num_envs), "--validate-steps",
            str(s.validate_steps), "--validation-episodes", str(s.validation_episodes),
            "--checkpoint-steps", str(s.checkpoint_steps), "--keep-validated", "--out", s.out,
            "--torch-threads", "1"]


# ---- the SB3 learner (--role sb3) -------------------------------------------------------------

def sb3_env_kwargs(s: train_dqn.Settings) -> dict:
    """ActiveSlamEnv's arguments for train_dqn's make_envs(s, ..., training=True)."""
    return dict(world="", reward=s.reward, sectors=s.sectors, stack=s.stack,
                with_goal=s.reward == "goal", motion_compensated=s.motion_compensated,
                sensor=s.sensor, actions=s.actions, frame_offsets=train_dqn.offsets_of(s),
                clip_range_m=s.clip_range_m, random_world=train_dqn.random_world(s),
                reward_params=train_dqn.reward_params(s, training=True))


def train_sb3(c: CompareSettings) -> None:
    import gymnasium as gym
    from stable_baselines3 import DQN
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from activeslam_env import ActiveSlamEnv

    torch.set_num_threads(1)
    s = learner_settings(c)
    out = os.path.join(c.out, "sb3")
    os.makedirs(os.path.join(out, "monitor"), exist_ok=True)
    env_kwargs = sb3_env_kwargs(s)
    scale = s.reward_scale
    envs = make_vec_env(ActiveSlamEnv, n_envs=s.num_envs, seed=s.seed, env_kwargs=env_kwargs,
                        monitor_dir=os.path.join(out, "monitor"),
                        monitor_kwargs=dict(info_keywords=("outcome",)),
                        wrapper_class=gym.wrappers.TransformReward,
                        wrapper_kwargs=dict(func=lambda r: r * scale))
    lr, lr_final = s.learning_rate, s.lr_final_fraction
    model = DQN("MlpPolicy", envs, seed=s.seed, device="cpu", verbose=0,
                learning_rate=lambda remaining: lr * (1.0 - (1.0 - lr_final) * (1.0 - remaining)),
                buffer_size=s.buffer_size, batch_size=s.batch_size, gamma=s.gamma,
                n_steps=s.n_step, learning_starts=s.learning_starts, train_freq=1,
                gradient_steps=s.updates_per_vector_step,
                target_update_interval=s.target_update_steps, tau=1.0,
                exploration_fraction=s.eps_fraction, exploration_initial_eps=s.eps_start,
                exploration_final_eps=s.eps_end, max_grad_norm=s.max_grad_norm,
                policy_kwargs=dict(net_arch=[s.hidden, s.hidden]))
    curve = []
    best = dict(score=-1.0, step=0)

    class Validate(BaseCallback):
        """train_dqn's validation on train_dqn's cadence; q_net maps observations to Q."""

        def _on_training_start(self):
            self.t0 = time.time()
            self.last_print = self.t0

        def _on_step(self) -> bool:
            step = self.num_timesteps
            if step % s.validate_steps < s.num_envs or step >= s.total_steps:
                self.model.q_net.set_training_mode(False)
                v = train_dqn.validate(s, self.model.q_net)
                wall = time.time() - self.t0
                curve.append(dict(step=step, wall_s=wall, **v))
                with open(os.path.join(out, "validation.csv"), "a") as f:
                    f.write(f"{step},{v['goal']:.4f},{v['collision']:.4f},{v['score']:.4f}\n")
                if v["score"] > best["score"]:
                    best.update(score=v["score"], step=step, goal=v["goal"], collision=v["collision"])
                    torch.save(dict(q=self.model.q_net.q_net.state_dict(), step=step, wall_s=wall,
                                    validation=dict(best)), os.path.join(out, "best.pt"))
            if time.time() - self.last_print > c.progress_every_s:
                self.last_print = time.time()
                print(f"sb3 step {step}/{s.total_steps} "
                      f"{step / (self.last_print - self.t0):.0f} steps/s", flush=True)
            return True

    open(os.path.join(out, "validation.csv"), "w").close()
    model.learn(total_timesteps=s.total_steps, callback=Validate())
    with open(os.path.join(out, "result.json"), "w") as f:
        json.dump(dict(steps=model.num_timesteps, curve=curve, best=best), f, indent=2)


def sb3_network(n_obs: int, n_actions: int, hidden: int) -> nn.Module:
    """SB3's MlpPolicy q_net.q_net: the layers its best.pt's state dict names."""
    return nn.Sequential(nn.Linear(n_obs, hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(),
                         nn.Linear(hidden, n_actions))


# ---- the comparison (--role both) --------------------------------------------------------------

def evaluate(s: train_dqn.Settings, q: nn.Module, n: int) -> dict:
    """The greedy policy on n held-out test worlds (seeds 2^62 + k, activeslam_policy_eval's
    default worlds), contact counted as a collision: outcome rates."""
    envs = train_dqn.make_envs(s, n, TEST_SEED_BASE, world={}, training=False)
    obs = envs.reset()
    outcomes = [""] * n
    while not all(outcomes):
        with torch.no_grad():
            a = q(torch.from_numpy(obs)).argmax(dim=1).numpy()
        obs, _, term, trunc, out = envs.step(a.tolist())
        for i in range(n):
            if (term[i] or trunc[i]) and not outcomes[i]:
                outcomes[i] = out[i]
    return {k: sum(o == k for o in outcomes) / n for k in ("goal", "collision", "timeout")}


def project_curve(s: train_dqn.Settings) -> list[dict]:
    """(step, wall_s, goal, collision, score) of every validation, from the kept networks."""
    curve = []
    for path in glob.glob(os.path.join(s.out, "validated", "online_*.pt")):
        ck = torch.load(path, weights_only=False)
        v = ck["validation"]
        curve.append(dict(step=ck["step"], wall_s=ck["wall_s"], goal=v["goal"],
                          collision=v["collision"], score=v["score"]))
    return sorted(curve, key=lambda r: r["step"])


def summary(curve: list[dict], steps: int, test: dict) -> dict:
    wall = curve[-1]["wall_s"] if curve else None
    first = next((r for r in curve if r["goal"] >= GOAL_RATE_TARGET), None)
    best = max(curve, key=lambda r: r["score"]) if curve else None
    return dict(steps=steps, train_wall_s=wall, env_steps_per_s=steps / wall if wall else None,
                wall_s_to_goal_rate_0_90=first["wall_s"] if first else None,
                step_to_goal_rate_0_90=first["step"] if first else None,
                validation_curve=[[r["step"], round(r["wall_s"], 2), r["goal"]] for r in curve],
                best_validation=dict(score=best["score"], step=best["step"]) if best else None,
                test=test)


def last_step(log_path: str, pattern: str) -> str:
    """The newest step count a learner's log shows, for the progress line."""
    try:
        with open(log_path, "rb") as f:
            f.seek(max(0, os.path.getsize(log_path) - 4000))
            hits = re.findall(pattern, f.read().decode(errors="replace"))
        return hits[-1] if hits else "0"
    except OSError:
        return "0"


def machine() -> dict:
    model = ""
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return dict(cpu=model, cores=os.cpu_count(), torch=torch.__version__)


def compare(c: CompareSettings) -> None:
    import stable_baselines3
    s = learner_settings(c)
    core_project, core_sb3 = c.cores.split(",")
    os.makedirs(c.out, exist_ok=True)
    for stale in glob.glob(os.path.join(s.out, "validated", "*.pt")):
        os.remove(stale)  # a re-run into the same folder starts its curve afresh
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    pin = lambda core: ["taskset", "-c", core, "nice", "-n", str(c.nice)]  # noqa: E731
    sb3_cmd = [sys.executable, os.path.abspath(__file__), "--role", "sb3"] + sum(
        ([f"--{f.name.replace('_', '-')}", str(getattr(c, f.name))]
         for f in dataclasses.fields(c) if f.name != "role"), [])
    logs = {n: os.path.join(c.out, f"{n}.log") for n in ("project", "sb3")}
    procs, t0 = {}, time.time()
    for name, cmd in (("project", pin(core_project) + project_command(c)),
                      ("sb3", pin(core_sb3) + sb3_cmd)):
        procs[name] = subprocess.Popen(cmd, stdout=open(logs[name], "w"), stderr=subprocess.STDOUT,
                                       env=env)
    process_wall, last_print = {}, t0
    while len(process_wall) < 2:
        time.sleep(1.0)
        for name, p in procs.items():
            if name not in process_wall and p.poll() is not None:
                process_wall[name] = time.time() - t0
                if p.returncode != 0:
                    for q in procs.values():
                        if q.poll() is None:
                            q.terminate()
                    sys.exit(f"sb3_compare: the {name} learner exited {p.returncode}; see {logs[name]}")
        if time.time() - last_print >= c.progress_every_s:
            last_print = time.time()
            at = {n: last_step(logs[n], pat) for n, pat in PROGRESS.items()}
            print(f"[{time.time() - t0:6.0f} s] project {at['project']}/{c.total_steps}  "
                  f"sb3 {at['sb3']}/{c.total_steps}", flush=True)

    n_obs = s.sectors * s.stack + (2 if s.reward == "goal" else 0)
    ck = torch.load(os.path.join(s.out, "best.pt"), weights_only=False)
    q_project = train_dqn.make_network(train_dqn.settings_of(ck), ck["n_obs"])
    q_project.load_state_dict(ck["q"])
    q_sb3 = sb3_network(n_obs, train_dqn.num_actions(s), s.hidden)
    q_sb3.load_state_dict(torch.load(os.path.join(c.out, "sb3", "best.pt"), weights_only=False)["q"])
    with open(os.path.join(c.out, "sb3", "result.json")) as f:
        sb3_run = json.load(f)
    torch.set_num_threads(1)
    project_steps = torch.load(os.path.join(s.out, "q.pt"), weights_only=False)["step"]
    result = dict(
        machine=machine(),
        commit=subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=TOOLS,
                              capture_output=True, text=True).stdout.strip(),
        settings=dict(dataclasses.asdict(c), stable_baselines3=stable_baselines3.__version__,
                      project_command=" ".join(project_command(c)), sb3_env=sb3_env_kwargs(s)),
        evaluator=f"Python greedy loop over train_dqn.make_envs(training=False), {c.test_episodes} "
                  f"worlds from seed 2^62, activeslam_policy_eval's default world distribution",
        goal_rate_target=GOAL_RATE_TARGET,
        learners=dict(
            project=dict(summary(project_curve(s), project_steps,
                                 evaluate(s, q_project, c.test_episodes)),
                         learner=f"train_dqn.py {s.algo}", process_wall_s=process_wall["project"]),
            sb3=dict(summary(sb3_run["curve"], sb3_run["steps"], evaluate(s, q_sb3, c.test_episodes)),
                     learner="stable_baselines3.DQN MlpPolicy", process_wall_s=process_wall["sb3"])))
    os.makedirs(os.path.dirname(os.path.abspath(c.json)), exist_ok=True)
    with open(c.json, "w") as f:
        json.dump(result, f, indent=2)
    for name, r in result["learners"].items():
        print(f"{name:8s} {r['env_steps_per_s']:7.0f} steps/s  to 0.90: {r['wall_s_to_goal_rate_0_90']}"
              f" s  best validation {r['best_validation']['score']:.3f}  test goal "
              f"{r['test']['goal']:.3f} collision {r['test']['collision']:.3f} "
              f"timeout {r['test']['timeout']:.3f}")
    print(f"-> {c.json}")


if __name__ == "__main__":
    settings = parse_settings()
    train_sb3(settings) if settings.role == "sb3" else compare(settings)
