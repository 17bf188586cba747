#!/usr/bin/env python3
"""Scores activeslam's FastSLAM and MRPT's rbpf-slam side by side on rawlogs with ground truth.

Python's standard library only. tools/slam_vs_mrpt.sh runs both tools and then this script:

  slam_vs_mrpt.py --runs DIR [--json FILE] [--commit C] [--machine M]

DIR holds one folder per log, as the harness leaves it, with one folder per seed S:
  DIR/<log>/gt.txt          the ground truth, "timestamp_s x y yaw" (MRPT's *.GT.txt)
  DIR/<log>/stamps.txt      the scans' timestamps (rawlog-edit --list-timestamps), one a line
  DIR/<log>/sS/ours/        activeslam_rawlog --out: trajectory_slam.tum, trajectory_odom.tum
                            (one pose per scan, times from the first scan), metrics.json
  DIR/<log>/sS/mrpt/        rbpf-slam's logOutput_dir: log_estimated_path.txt
                            ("step x y z yaw pitch roll timestamp", one line per scan)
  DIR/<log>/sS/{ours,mrpt}.wall_s   the process's wall time, s;  .rc  its exit status

For each tool: ATE RMSE (each pose against the ground-truth pose of the nearest stamp, no
alignment: the ground truth and both estimates start at the origin), the largest error, the
final pose's error, wall time; and the odometry alone. Over the seeds each figure is the
median, except the largest error, which is the largest of any run; the ATE's range is given
beside it. Prints one markdown table per log and a summary (ours/MRPT ratios of the medians),
and writes everything, each run too, to the json.
"""
from __future__ import annotations

import argparse
import bisect
import dataclasses
import json
import math
import os
import sys


@dataclasses.dataclass
class Settings:
    runs: str = ""                    # the harness's output folder
    json: str = ""                    # where the results go (default: RUNS/slam_vs_mrpt.json)
    commit: str = "unknown"           # stamp: git rev-parse --short HEAD[-dirty]
    machine: str = "unknown"          # stamp: "<CPU model name>, <nproc> cores"
    match_tolerance_s: float = 0.05   # a pose without ground truth this close is left out
    origin_tolerance_m: float = 0.05  # the ground truth must start this close to the origin


# ---------------------------------------------------------------------------------------------
# Reading


def read_rows(path, min_cols):
    rows = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line[0] in "#%":
                continue
            cols = line.split()
            if len(cols) < min_cols:
                raise ValueError(f"{path}:{n}: expected {min_cols} columns, got '{line[:60]}'")
            try:
                rows.append([float(c) for c in cols[:min_cols]] if min_cols else cols)
            except ValueError:
                raise ValueError(f"{path}:{n}: not numbers: '{line[:60]}'") from None
    return rows


def read_gt(path):
    """[(t, x, y, yaw)] sorted by t."""
    return sorted(tuple(r) for r in read_rows(path, 4))


def read_stamps(path):
    return [float(r[0]) for r in read_rows(path, 1)]


def read_tum(path, stamps):
    """activeslam's TUM file, one pose per scan it read, its time counted from its first scan:
    [(t_abs, x, y, yaw)], placed on the clock of the scans' stamps by the last scan (MRPT's
    reader can skip a first frame that activeslam's reads). Every stamp must have its pose."""
    rows = read_rows(path, 8)
    if not rows:
        raise ValueError(f"{path}: no poses")
    t0 = stamps[-1] - rows[-1][0]
    out = [(t0 + r[0], r[1], r[2], 2 * math.atan2(r[6], r[7])) for r in rows]
    times = [o[0] for o in out]
    for t in stamps:
        i = bisect.bisect_left(times, t - 1e-3)
        if i == len(times) or abs(times[i] - t) > 1e-3:
            raise ValueError(f"{path}: no pose at the scan stamped {t:.6f} "
                             f"({len(rows)} poses for {len(stamps)} scans)")
    return out


def read_mrpt_path(path):
    """rbpf-slam's log_estimated_path.txt: [(t, x, y, yaw)]."""
    return [(r[7], r[1], r[2], r[4]) for r in read_rows(path, 8)]


# ---------------------------------------------------------------------------------------------
# Scoring


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def score(est, gt, s: Settings):
    """ATE RMSE, max and final errors of `est` against the ground truth by nearest stamp."""
    gt_t = [g[0] for g in gt]
    errs, last = [], None
    for t, x, y, yaw in est:
        i = bisect.bisect_left(gt_t, t)
        cands = [j for j in (i - 1, i) if 0 <= j < len(gt)]
        j = min(cands, key=lambda j: abs(gt_t[j] - t))
        if abs(gt_t[j] - t) > s.match_tolerance_s:
            continue
        g = gt[j]
        errs.append(math.hypot(x - g[1], y - g[2]))
        last = (math.hypot(x - g[1], y - g[2]), abs(wrap(yaw - g[3])))
    if not errs:
        return None
    return {
        "matched_poses": len(errs),
        "ate_rmse_m": math.sqrt(sum(e * e for e in errs) / len(errs)),
        "max_error_m": max(errs),
        "final_error_m": last[0],
        "final_yaw_error_deg": math.degrees(last[1]),
    }


def read_wall(run_dir, tool):
    out = {}
    for key, name in (("wall_time_s", f"{tool}.wall_s"), ("exit_status", f"{tool}.rc")):
        p = os.path.join(run_dir, name)
        if os.path.exists(p):
            with open(p, encoding="utf-8") as f:
                out[key] = float(f.read().strip())
    if "exit_status" in out:
        out["exit_status"] = int(out["exit_status"])
    return out


def seed_dirs(run_dir):
    """[(seed, folder)] of a log's runs, DIR/<log>/s<seed>/, by seed."""
    out = []
    for e in os.listdir(run_dir):
        if e.startswith("s") and e[1:].isdigit() and os.path.isdir(os.path.join(run_dir, e)):
            out.append((int(e[1:]), os.path.join(run_dir, e)))
    return sorted(out)


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else (xs[n // 2 - 1] + xs[n // 2]) / 2


def combine(runs):
    """One tool's runs over the seeds: the median of each figure, the largest error of any run,
    and the ATE's range; every run is kept under "seeds". A failed run fails the tool."""
    failed = [r for r in runs if "ate_rmse_m" not in r]
    out = {"seeds": runs}
    if failed:
        out["error"] = f"seed {failed[0]['seed']}: {failed[0].get('error', 'no result')}"
        return out
    for k in ("ate_rmse_m", "final_error_m", "final_yaw_error_deg", "wall_time_s"):
        if all(k in r for r in runs):
            out[k] = median([r[k] for r in runs])
    out["max_error_m"] = max(r["max_error_m"] for r in runs)
    out["ate_rmse_m_min"] = min(r["ate_rmse_m"] for r in runs)
    out["ate_rmse_m_max"] = max(r["ate_rmse_m"] for r in runs)
    return out


def score_log(run_dir, s: Settings):
    name = os.path.basename(run_dir.rstrip("/"))
    gt = read_gt(os.path.join(run_dir, "gt.txt"))
    stamps = read_stamps(os.path.join(run_dir, "stamps.txt"))
    seeds = seed_dirs(run_dir)
    if not seeds:
        raise ValueError(f"{run_dir}: no runs (s<seed>/ folders)")
    res = {"log": name, "scans": len(stamps), "gt_poses": len(gt), "seeds": [k for k, _ in seeds],
           "gt_start": {"x_m": gt[0][1], "y_m": gt[0][2], "yaw_rad": gt[0][3]}}
    res["gt_starts_at_origin"] = (math.hypot(gt[0][1], gt[0][2]) <= s.origin_tolerance_m
                                  and abs(wrap(gt[0][3])) <= 0.01)
    for tool, rel, reader in (
            ("ours", os.path.join("ours", "trajectory_slam.tum"), lambda p: read_tum(p, stamps)),
            ("mrpt", os.path.join("mrpt", "log_estimated_path.txt"), read_mrpt_path)):
        runs = []
        for seed, d in seeds:
            r = {"seed": seed} | read_wall(d, tool)
            try:
                if r.get("exit_status", 0) != 0:
                    raise ValueError(f"exit status {r['exit_status']}")
                sc = score(reader(os.path.join(d, rel)), gt, s)
                if sc is None:
                    raise ValueError("no pose has a ground-truth stamp within "
                                     f"{s.match_tolerance_s} s")
                r.update(sc)
            except (OSError, ValueError) as e:
                r["error"] = str(e)
            runs.append(r)
        res[tool] = combine(runs)
    # Odometry does not depend on the seed: the first run's.
    odom = os.path.join(seeds[0][1], "ours", "trajectory_odom.tum")
    try:
        res["odometry"] = score(read_tum(odom, stamps), gt, s) or {"error": "no match"}
    except (OSError, ValueError) as e:
        res["odometry"] = {"error": str(e)}
    return res


# ---------------------------------------------------------------------------------------------
# Printing


def fmt(v, unit=""):
    if v is None:
        return "-"
    return f"{v:.3f}{unit}" if abs(v) < 100 else f"{v:.1f}{unit}"


def ratio(a, b):
    return a / b if a is not None and b else None


def ate_text(r):
    """The median ATE with its range over the seeds."""
    if "ate_rmse_m" not in r:
        return "-"
    if "ate_rmse_m_min" not in r or r["ate_rmse_m_min"] == r["ate_rmse_m_max"]:
        return fmt(r["ate_rmse_m"])
    return f"{fmt(r['ate_rmse_m'])} ({fmt(r['ate_rmse_m_min'])}-{fmt(r['ate_rmse_m_max'])})"


def table(res):
    lines = [f"### {res['log']} ({res['scans']} scans, seeds {', '.join(map(str, res['seeds']))})", "",
             "| | ATE RMSE, m: median (range) | largest error, m | final error, m / deg | "
             "wall time, s |",
             "|---|---|---|---|---|"]
    for tool, label in (("ours", "activeslam"), ("mrpt", "MRPT rbpf-slam (stock ICP ini)"),
                        ("odometry", "odometry alone")):
        r = res[tool]
        if "error" in r and "ate_rmse_m" not in r:
            lines.append(f"| {label} | failed: {r['error']} | | | {fmt(r.get('wall_time_s'))} |")
            continue
        lines.append(f"| {label} | {ate_text(r)} | {fmt(r['max_error_m'])} | "
                     f"{fmt(r['final_error_m'])} / {r['final_yaw_error_deg']:.1f} | "
                     f"{fmt(r.get('wall_time_s'))} |")
    if not res["gt_starts_at_origin"]:
        g = res["gt_start"]
        lines.append(f"\nThe ground truth starts at ({g['x_m']:.3f}, {g['y_m']:.3f}, "
                     f"{g['yaw_rad']:.3f}), not the origin: the errors include that offset.")
    return "\n".join(lines)


def summary(results):
    lines = ["### Summary (medians over the seeds)", "",
             "| log | scans | ATE ours, m | ATE MRPT, m | ours/MRPT | odometry, m | "
             "wall ours, s | wall MRPT, s |",
             "|---|---|---|---|---|---|---|---|"]
    ratios = []
    for r in results:
        a, b = r["ours"].get("ate_rmse_m"), r["mrpt"].get("ate_rmse_m")
        q = ratio(a, b)
        if q:
            ratios.append(q)
        lines.append(f"| {r['log']} | {r['scans']} | {ate_text(r['ours'])} | {ate_text(r['mrpt'])} | "
                     f"{fmt(q) + 'x' if q else '-'} | {fmt(r['odometry'].get('ate_rmse_m'))} | "
                     f"{fmt(r['ours'].get('wall_time_s'))} | {fmt(r['mrpt'].get('wall_time_s'))} |")
    tot = {t: sum(r[t].get("wall_time_s", 0.0) for r in results) for t in ("ours", "mrpt")}
    geo = math.exp(sum(math.log(q) for q in ratios) / len(ratios)) if ratios else None
    wins = sum(1 for q in ratios if q < 1)
    half = sum(1 for q in ratios if q <= 0.5)
    lines += ["", f"ATE ours/MRPT (medians): geometric mean {fmt(geo)}x over {len(ratios)} logs; "
                  f"ours lower on {wins}, at most half MRPT's on {half}. Median wall time, all "
                  f"logs: ours {tot['ours']:.0f} s, MRPT {tot['mrpt']:.0f} s."]
    return "\n".join(lines), {"ate_ratio_geomean": geo, "ours_lower_on": wins,
                              "ours_at_most_half_on": half, "logs_compared": len(ratios),
                              "wall_time_s": tot}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for f in dataclasses.fields(Settings):
        p.add_argument("--" + f.name.replace("_", "-"), type=type(f.default), default=f.default)
    s = Settings(**vars(p.parse_args(argv)))
    if not s.runs or not os.path.isdir(s.runs):
        p.error(f"--runs: no such folder '{s.runs}'")
    logs = sorted(d for d in os.listdir(s.runs)
                  if os.path.exists(os.path.join(s.runs, d, "gt.txt")))
    if not logs:
        p.error(f"--runs {s.runs}: no log folders (DIR/<log>/gt.txt)")
    results = []
    for d in logs:
        try:
            results.append(score_log(os.path.join(s.runs, d), s))
        except (OSError, ValueError) as e:
            print(f"slam_vs_mrpt.py: {d}: {e}", file=sys.stderr)
            return 1
    for r in results:
        print(table(r) + "\n")
    text, summ = summary(results)
    print(text)
    out = s.json or os.path.join(s.runs, "slam_vs_mrpt.json")
    with open(out, "w", encoding="utf-8") as f:
        json.dump({"commit": s.commit, "machine": s.machine,
                   "settings": dataclasses.asdict(s) | {"runs": None, "json": None},
                   "summary": summ, "logs": results}, f, indent=2)
        f.write("\n")
    print(f"\nwrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
