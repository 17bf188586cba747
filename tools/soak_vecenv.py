"""Soak the training environment: activeslam_py.VecEnv, built as tools/train_dqn.py builds it
(train_dqn.make_envs with train_dqn.Settings' defaults), stepped with random actions for
--steps environment steps (summed over the vector, as train_dqn counts --total-steps: one
VecEnv.step of 16 environments is 16 steps), sampling the process's resident memory. Episodes
auto-reset onto fresh world seeds from the random-world generator, training's layout unless
--layout names another. The training environment keeps no SLAM grid (it steers on the true
pose), so the json has no grid figures.

One file, CleanRL style: the settings are the dataclass below (every field is a flag,
`--steps 1000000 --seed 1`), seeding happens in one place (`seed_all`).

  .venv/bin/python tools/soak_vecenv.py --steps 1000000 --out results/soak_vecenv.json
"""
from __future__ import annotations

import dataclasses
import json
import os
import sys
import time
from dataclasses import dataclass

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import train_dqn  # noqa: E402  (the environment exactly as training makes it)


@dataclass
class Settings:
    steps: int = 1_000_000          # environment steps, summed over the vector
    seed: int = 1                   # the actions' generator and the world seeds (training's)
    num_envs: int = train_dqn.Settings.num_envs  # environments stepped in one C++ call
    layout: str = ""                # random worlds' layout (room | office | corridors | mix);
                                    # empty: training's (the generator's default)
    sample_every: int = 10_000      # resident memory sampled this often, steps
    rss_flat_fraction: float = 0.05  # the bar: middle-to-end growth of resident memory
    out: str = ""                   # write the json here (empty: print only)
    commit: str = "unknown"         # stamp: git rev-parse --short HEAD[-dirty]
    machine: str = "unknown"        # stamp: "<CPU model name>, <nproc> cores"
    progress: bool = True


def seed_all(seed: int) -> np.random.Generator:
    """Every random source of the soak: the actions. The worlds come from their world seeds."""
    return np.random.default_rng(seed)


def resident_mib() -> float:
    """VmRSS of /proc/self/status, MiB."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS in /proc/self/status")


def peak_mib() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def make_envs(s: Settings):
    t = train_dqn.Settings(seed=s.seed, num_envs=s.num_envs)
    world = train_dqn.random_world(t)
    if s.layout:
        world["layout"] = s.layout
    envs = train_dqn.make_envs(t, t.num_envs, t.seed * train_dqn.TRAIN_SEED_STRIDE, world)
    return envs, t, world


def soak(s: Settings) -> dict:
    rng = seed_all(s.seed)
    t0, cpu0 = time.perf_counter(), time.process_time()
    samples = [dict(step=0, wall_s=0.0, rss_mib=resident_mib(), at="start")]
    envs, t, world = make_envs(s)
    envs.reset()
    n = envs.num_envs
    bar = None
    if s.progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=s.steps, unit="step", dynamic_ncols=True, mininterval=2.0)
        except ImportError:
            pass
    step, episodes, next_sample = 0, 0, s.sample_every
    outcomes: dict[str, int] = {}
    while step < s.steps:
        _, _, term, trunc, out = envs.step(rng.integers(0, envs.num_actions, n).tolist())
        step += n
        done = np.logical_or(term, trunc)
        episodes += int(done.sum())
        for i in np.flatnonzero(done):
            outcomes[out[i]] = outcomes.get(out[i], 0) + 1
        if bar is not None:
            bar.update(n)
        if s.sample_every > 0 and step >= next_sample and step < s.steps:
            samples.append(dict(step=step, wall_s=time.perf_counter() - t0, rss_mib=resident_mib(), at=""))
            while next_sample <= step:
                next_sample += s.sample_every
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    if bar is not None:
        bar.close()
    samples.append(dict(step=step, wall_s=wall, rss_mib=resident_mib(), at="end"))
    # The middle: the regular sample nearest half the steps; with none, the end stands for it.
    inner = range(1, len(samples) - 1)
    if inner:
        mid = min(inner, key=lambda k: abs(samples[k]["step"] - step / 2))
        samples[mid]["at"] = "middle"
    else:
        mid = len(samples) - 1
        samples[mid]["at"] = "middle+end"
    m, e = samples[mid]["rss_mib"], samples[-1]["rss_mib"]
    frac = (e - m) / m
    return {
        "commit": s.commit, "machine": s.machine, "tool": "tools/soak_vecenv.py",
        "stack": (f"activeslam_py.VecEnv of {n} environments as train_dqn.make_envs builds it "
                  f"(reward {t.reward}, {t.sectors} sectors x {t.stack} frames, actions {t.actions}), "
                  "random actions"),
        "step": ("one environment step: one simulator control step of one environment "
                 f"(one VecEnv.step is {n})"),
        "random_world": world, "seed": s.seed, "steps_requested": s.steps, "steps": step,
        "episodes": episodes, "outcomes": outcomes,
        "wall_time_s": wall, "steps_per_s": step / wall if wall > 0 else 0.0,
        "cpu_time_s": cpu, "steps_per_cpu_s": step / cpu if cpu > 0 else 0.0,
        "rss_samples": samples, "rss_start_mib": samples[0]["rss_mib"],
        "rss_middle_mib": m, "rss_end_mib": e, "rss_peak_mib": peak_mib(),
        "rss_middle_to_end_fraction": frac,
        "bars": {"rss_flat": {"what": "resident memory from the middle to the end within the limit",
                              "limit_fraction": s.rss_flat_fraction, "value_fraction": frac,
                              "pass": abs(frac) <= s.rss_flat_fraction}},
        "settings": dataclasses.asdict(s),
    }


def main(argv=None) -> int:
    p = train_dqn.settings_parser(Settings, __doc__.split("\n")[0])
    s = Settings(**vars(p.parse_args(argv)))
    if s.steps < 1 or s.num_envs < 1:
        p.error(f"--steps and --num-envs must be positive, got {s.steps} and {s.num_envs}")
    r = soak(s)
    if s.out:
        os.makedirs(os.path.dirname(os.path.abspath(s.out)), exist_ok=True)
        with open(s.out, "w") as f:
            json.dump(r, f, indent=2)
            f.write("\n")
    b = r["bars"]["rss_flat"]
    print(f"soak_vecenv: {r['steps']} steps, {r['episodes']} episodes, {r['wall_time_s']:.1f} s wall "
          f"({r['steps_per_s']:.0f} steps/s)\n"
          f"resident memory: start {r['rss_start_mib']:.1f} MiB, middle {r['rss_middle_mib']:.1f} MiB, "
          f"end {r['rss_end_mib']:.1f} MiB, peak {r['rss_peak_mib']:.1f} MiB; middle to end "
          f"{100 * b['value_fraction']:+.1f}% ({'pass' if b['pass'] else 'FAIL'}, limit "
          f"{100 * b['limit_fraction']:.1f}%)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
