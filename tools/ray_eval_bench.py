"""The sharded evaluation's speed on this machine: one activeslam_eval run (worlds x episodes,
the full stack each) split into shards on a local Ray of 1 CPU and of 2 CPUs, beside
activeslam_eval's own process pool (--workers 1 and 2), alternated, each repeated; medians,
the ratios, and whether every run's results are the same (the measured wall times aside).
A benchmark, not a test (python.ray_pipeline tests the same code small).

  .venv/bin/python tools/ray_eval_bench.py [--episodes 100] [--repeats 2] [--out results/ray_eval.json]
(about 20 min on 2 cores)
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

from ray_pipeline import REPO, stamp, strip_timing


@dataclasses.dataclass
class Settings:
    worlds: str = "four_static,dynamic,two_static"  # worlds/ names, comma-separated
    episodes: int = 100                 # per world (activeslam_eval's default)
    seed: int = 1
    shards: int = 8                     # the same split on 1 and 2 CPUs
    repeats: int = 2
    build_dir: str = "build"
    out: str = "results/ray_eval.json"


def eval_args(s: Settings) -> list[str]:
    args = []
    for w in s.worlds.split(","):
        args += ["--world", w]
    return args + ["--episodes", str(s.episodes), "--seed", str(s.seed)]


def run(cmd: list[str]) -> tuple[float, str]:
    t0 = time.time()
    r = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    wall_s = time.time() - t0
    if r.returncode != 0:
        raise SystemExit(f"ray_eval_bench.py: {' '.join(cmd)} exited {r.returncode}:\n{r.stderr[-3000:]}")
    return wall_s, r.stderr


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    for f in dataclasses.fields(Settings):
        p.add_argument("--" + f.name.replace("_", "-"), type=type(f.default), default=f.default)
    s = Settings(**vars(p.parse_args()))
    build = os.path.join(REPO, s.build_dir)
    configs = {"pool, 1 worker": 1, "pool, 2 workers": 2, "Ray, 1 CPU": 1, "Ray, 2 CPUs": 2}
    walls = {c: [] for c in configs}
    shard_walls = {c: [] for c in configs if c.startswith("Ray")}
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(s.repeats):
            for c, n in configs.items():
                out = os.path.join(tmp, f"{len(walls[c])}_{n}_{c[:3]}")
                if c.startswith("pool"):
                    w, _ = run([os.path.join(build, "activeslam_eval"), *eval_args(s), "--workers", str(n), "--out", out])
                else:
                    w, err = run([sys.executable, "tools/ray_pipeline.py", "eval", "--num-cpus", str(n), "--shards",
                                  str(s.shards), "--build-dir", s.build_dir, "--no-progress",
                                  "--ray-temp-dir", tempfile.mkdtemp(prefix="rt", dir="/tmp"), "--",
                                  *eval_args(s), "--out", out])
                    m = re.search(r"(\d+) shards on Ray in ([0-9.]+) s", err)
                    shard_walls[c].append(float(m.group(2)))
                walls[c].append(w)
                key = strip_timing(json.load(open(os.path.join(out, "suite.json" if "," in s.worlds else "eval.json"))))
                results.setdefault(json.dumps(key, sort_keys=True), []).append(c)
                print(f"repeat {rep + 1}/{s.repeats}  {c}: {w:.1f} s", file=sys.stderr, flush=True)
    med = {c: statistics.median(v) for c, v in walls.items()}
    shard_med = {c: statistics.median(v) for c, v in shard_walls.items()}
    d = {**stamp(),
         "settings": dataclasses.asdict(s), "tasks": len(s.worlds.split(",")) * s.episodes,
         "wall_s": walls, "median_wall_s": med,
         "ray_shards_median_wall_s": shard_med,
         "speedup_ray_2_over_1": med["Ray, 1 CPU"] / med["Ray, 2 CPUs"],
         "speedup_ray_shards_2_over_1": shard_med["Ray, 1 CPU"] / shard_med["Ray, 2 CPUs"],
         "speedup_pool_2_over_1": med["pool, 1 worker"] / med["pool, 2 workers"],
         "ray_2_over_pool_2": med["Ray, 2 CPUs"] / med["pool, 2 workers"],
         "identical_results": len(results) == 1}
    path = os.path.join(REPO, s.out)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(d, f, indent=2)
    print(json.dumps({k: d[k] for k in ("median_wall_s", "speedup_ray_2_over_1", "speedup_pool_2_over_1",
                                        "identical_results")}, indent=1))
    return 0 if d["identical_results"] else 1


if __name__ == "__main__":
    sys.exit(main())
