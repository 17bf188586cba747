#!/usr/bin/env python3
"""Exploration runs side by side: coverage of the reachable free area and map precision over
time, the mean over every episode of each run, one curve per run on one plot.

  .venv/bin/python tools/coverage_plot.py RUN.json [RUN.json ...] --out coverage.png

Each RUN.json is activeslam_eval --mode explore's eval.json or suite.json (one strategy and
drive each, e.g. nearest and information on the same worlds and seed). An episode holds its
last value after it ends (explored, collided or out of steps), so every curve averages the
same episodes at every time.
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


@dataclass
class Settings:
    runs: list[str]
    out: str = "coverage.png"
    step_s: float = 1.0  # the common time grid's spacing
    title: str = ""


class BadInput(Exception):
    pass


def episodes_of(path: str):
    """(label, [(t_s, coverage, precision) arrays per episode]) of one evaluation file."""
    try:
        with open(path, encoding="utf-8") as f:
            j = json.load(f)
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise BadInput(f"{path}: not valid JSON: {e}") from None
    if not isinstance(j, dict) or j.get("mode") != "explore":
        raise BadInput(f"{path}: mode: expected an activeslam_eval --mode explore result, got "
                       f"{j.get('mode') if isinstance(j, dict) else 'a JSON ' + type(j).__name__}")
    rows = [r for w in j["worlds"] for r in w["per_episode"]] if "worlds" in j else j.get("per_episode")
    if not rows:
        raise BadInput(f"{path}: per_episode: no episodes")
    out = []
    for r in rows:
        series = r.get("coverage_over_time")
        if not isinstance(series, list) or not series:
            raise BadInput(f"{path}: per_episode[{r.get('world')} episode {r.get('episode')}].coverage_over_time: "
                           f"missing or empty")
        try:
            a = np.array([[p["t_s"], p["coverage"], p["map_precision"]] for p in series], dtype=float)
        except (KeyError, TypeError, ValueError):
            raise BadInput(f"{path}: per_episode[{r.get('world')} episode {r.get('episode')}].coverage_over_time: "
                           f"expected t_s, coverage and map_precision in every sample") from None
        out.append(a)
    label = f"{j.get('explore_strategy')} ({j.get('explore_drive')})"
    return label, out


def mean_curve(episodes, grid):
    """Each episode held at its value (0 before its first map, its last one after its end)."""
    cov = np.zeros((len(episodes), len(grid)))
    prec = np.full((len(episodes), len(grid)), np.nan)
    for k, a in enumerate(episodes):
        i = np.searchsorted(a[:, 0], grid, side="right") - 1
        seen = i >= 0
        cov[k, seen] = a[i[seen], 1]
        prec[k, seen] = a[i[seen], 2]
    with np.errstate(invalid="ignore"):
        return cov.mean(axis=0), np.nanmean(prec, axis=0)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="eval.json or suite.json of activeslam_eval --mode explore")
    ap.add_argument("--out", default=Settings.out)
    ap.add_argument("--step-s", type=float, default=Settings.step_s)
    ap.add_argument("--title", default=Settings.title)
    s = Settings(**vars(ap.parse_args(argv)))
    if not s.step_s > 0:
        print(f"coverage_plot.py: --step-s: expected a positive number, got {s.step_s}", file=sys.stderr)
        return 2
    try:
        runs = [episodes_of(p) for p in s.runs]
    except BadInput as e:
        print(f"coverage_plot.py: {e}", file=sys.stderr)
        return 2
    labels = [label for label, _ in runs]
    if len(set(labels)) != len(labels):
        # Two runs of the same strategy and drive (other seeds or worlds): tell them by file.
        labels = [f"{label}, {path}" for label, path in zip(labels, s.runs)]
    t_end = max(float(a[-1, 0]) for _, eps in runs for a in eps)
    grid = np.arange(0.0, t_end + s.step_s, s.step_s)
    fig, (ax_c, ax_p) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for label, (_, eps) in zip(labels, runs):
        cov, prec = mean_curve(eps, grid)
        line, = ax_c.plot(grid, cov, label=f"{label}, {len(eps)} episodes")
        ax_p.plot(grid, prec, color=line.get_color())
    ax_c.axhline(0.95, color="0.6", linestyle="--", linewidth=1)
    ax_c.set_ylabel("coverage of the reachable free area")
    ax_c.set_ylim(0, 1.02)
    ax_c.legend(loc="lower right")
    ax_p.set_ylabel("map precision")
    ax_p.set_xlabel("simulated time, s")
    ax_p.set_ylim(0.5, 1.01)
    if s.title:
        ax_c.set_title(s.title)
    fig.tight_layout()
    fig.savefig(s.out, dpi=100)
    print(f"coverage_plot.py: wrote {s.out} ({', '.join(labels)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
