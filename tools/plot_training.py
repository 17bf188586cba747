"""Plot the DQN / DDQN / D3QN comparison as the paper's Fig. 3 (loss) and Fig. 4 (average reward).

  .venv/bin/python tools/plot_training.py runs/compare --out docs/img

reads RUNS/<algo>_<reward>_s<seed>/{losses,episodes}.csv (tools/train_dqn.py), puts each run on
a common step grid, and draws the mean over seeds with a band (min to max over seeds). Also
writes summary.md: the average episode reward over the last 10% of steps and the steps each
algorithm needed to first reach 90% of the best final average, per algorithm, mean +- std.
"""
from __future__ import annotations

import argparse
import collections
import csv
import glob
import os
import json
import re
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ALGOS = [("dqn", "DQN", "tab:blue"), ("ddqn", "DDQN", "tab:orange"), ("d3qn", "Dueling DDQN (D3QN)", "tab:green")]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def on_grid(x, y, grid):
    x, y = np.asarray(x, float), np.asarray(y, float)
    return np.interp(grid, x, y, left=np.nan, right=np.nan)


def moving(y, n):
    y = np.asarray(y, float)
    c = np.cumsum(np.insert(y, 0, 0.0))
    out = np.empty_like(y)
    for i in range(len(y)):
        lo = max(0, i + 1 - n)
        out[i] = (c[i + 1] - c[lo]) / (i + 1 - lo)
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs", help="folder holding the runs")
    p.add_argument("--out", default="docs/img")
    p.add_argument("--reward", default="paper")
    p.add_argument("--window", type=int, default=100, help="episodes in the reward average")
    a = p.parse_args()
    warnings.filterwarnings("ignore", "Mean of empty slice")
    warnings.filterwarnings("ignore", "All-NaN slice")

    runs = collections.defaultdict(list)
    for d in sorted(glob.glob(os.path.join(a.runs, f"*_{a.reward}_s*"))):
        m = re.match(rf"(\w+?)_{a.reward}_s(\d+)$", os.path.basename(d))
        if m and os.path.exists(os.path.join(d, "episodes.csv")):
            runs[m.group(1)].append(d)
    if not runs:
        raise SystemExit(f"no runs named <algo>_{a.reward}_s<seed> in {a.runs}")
    total = min(max(int(r["step"]) for r in read(os.path.join(d, "episodes.csv")))
                for ds in runs.values() for d in ds)
    grid = np.linspace(0, total, 200)
    os.makedirs(a.out, exist_ok=True)

    curves = {}
    for key in ("loss", "reward"):
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        for algo, label, color in ALGOS:
            ys = []
            for d in runs.get(algo, []):
                if key == "loss":
                    rows = read(os.path.join(d, "losses.csv"))
                    x = [int(r["step"]) for r in rows]
                    y = moving([float(r["loss"]) for r in rows], 10)
                else:
                    rows = read(os.path.join(d, "episodes.csv"))
                    x = [int(r["step"]) for r in rows]
                    y = moving([float(r["reward"]) for r in rows], a.window)
                ys.append(on_grid(x, y, grid))
            if not ys:
                continue
            ys = np.array(ys)
            curves[(algo, key)] = ys
            ax.plot(grid, np.nanmean(ys, 0), color=color, label=f"{label} ({len(ys)} seeds)")
            ax.fill_between(grid, np.nanmin(ys, 0), np.nanmax(ys, 0), color=color, alpha=0.2, lw=0)
        ax.set_xlabel("environment steps")
        if key == "loss":
            ax.set_ylabel("TD loss (Huber), smoothed")
            ax.set_yscale("log")
            ax.set_title("Loss of DQN, DDQN and Dueling DDQN (cf. the paper's Fig. 3)")
            name = "fig3_loss.png"
        else:
            ax.set_ylabel(f"episode reward, mean of last {a.window} episodes")
            ax.set_title("Average reward of DQN, DDQN and Dueling DDQN (cf. Fig. 4)")
            name = "fig4_reward.png"
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, name), dpi=110)
        plt.close(fig)
        print("wrote", os.path.join(a.out, name))

    # Summary: final average reward, and steps to reach 90% of the best final average.
    finals = {algo: np.nanmean(curves[(algo, "reward")][:, -20:], axis=1)
              for algo, _, _ in ALGOS if (algo, "reward") in curves}
    best = max(np.mean(v) for v in finals.values())
    lines = [f"| algorithm | seeds | average reward, last 10% of {total} steps | steps to 90% of the best ({0.9 * best:.2f}) | held-out survival (C++, 200 worlds) |",
             "|---|---|---|---|---|"]
    for algo, label, _ in ALGOS:
        if algo not in finals:
            continue
        ys = curves[(algo, "reward")]
        reach = []
        for y in ys:
            hit = np.flatnonzero(y >= 0.9 * best)
            reach.append(grid[hit[0]] if len(hit) else np.nan)
        reach = np.array(reach)
        reached = np.isfinite(reach)
        r = (f"{np.nanmean(reach) / 1000:.0f}k +- {np.nanstd(reach) / 1000:.0f}k"
             if reached.all() else f"{reached.sum()} of {len(reach)} seeds reached it")
        surv = []
        for d in runs[algo]:
            ev = os.path.join(d, "eval.json")
            if os.path.exists(ev):
                with open(ev) as f:
                    surv.append(json.load(f)["survival_rate"])
        sv = (f"{100 * np.mean(surv):.1f}% +- {100 * np.std(surv):.1f}% ({len(surv)} seeds)"
              if surv else "not evaluated")
        lines.append(f"| {label} | {len(ys)} | {finals[algo].mean():.2f} +- {finals[algo].std():.2f} | {r} | {sv} |")
    with open(os.path.join(a.out, "training_summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
