#!/usr/bin/python3
"""Writes docs/results.md from the measurements in results/ and the model cards in models/.

Python's standard library only (run with /usr/bin/python3); tools/results.sh calls it.

  results.py [--root DIR] [--out FILE]   render (default: DIR/docs/results.md)
  results.py --list-evals                the evaluations `results.sh run` makes, one a line:
                                         "<json path> <world> <mode> <sensor>"
  results.py --list-suites               the suite runs `results.sh run` makes, one a line:
                                         "<json path> <mode>"
  results.py --list-randoms              the random-world runs `results.sh run` makes, one a
                                         line: "<json path> <mode>"

Reads (paths relative to the repository root):
  results/stamp.json                  {"commit": ..., "machine": ...}
  results/headline/<world>-<mode>.json  activeslam_eval's eval.json, lidar
  results/camera/<world>-d3qn.json    activeslam_eval's eval.json, --sensor camera
  results/suite/<mode>.json           activeslam_eval --suite worlds/benchmark's suite.json
  results/suite_test/<mode>.json      the same with --seed 2 (shown when present), by hand
  results/random/<mode>.json          activeslam_eval --random 200 --mode M (the test worlds)
  results/random_validation/<mode>.json  --random N --random-seed-base 2^61 (shown when
                                      present), by hand
  results/slam_vs_mrpt.json           tools/slam_vs_mrpt.sh's json (seed-1 simulated logs), by hand
  results/slam_vs_mrpt_validation.json  the same on the seed-2 logs (--logs), by hand
  results/robot_deadlines.json        tools/robot_deadlines.sh's json, by hand
  results/bench.json                  Google Benchmark's JSON (aggregates; the medians are shown)
  results/parity.json                 OpenCV DNN against PyTorch on each model's reference
  results/soak.json                   activeslam_soak (tools/soak.sh): the full stack's soak
  results/soak_vecenv.json            tools/soak_vecenv.py (tools/soak.sh): the training VecEnv's
  results/soak_vecenv_mix.json        the same on the generator's mix layout (shown when present)
  results/explore/seed<S>/<strategy>.json  tools/explore_bench.sh (shown per seed present)
  models/*.yaml                       the model cards: training, export and evaluation
"""
from __future__ import annotations

import argparse
import glob
import json
import math
import os
import re
import sys
import textwrap

WORLDS = ["two_static", "four_static", "dynamic"]
MODES = ["hybrid", "d3qn", "classical"]
CAMERA_MODE = "d3qn"
POLICIES = ["d3qn_goal", "d3qn_paper", "d3qn_avoid", "d3qn_camera"]  # table order; others follow
DEPTH = "fcrn_depth"


class Missing(Exception):
    pass


def evals():
    """(relative json path, world, mode, sensor) of every evaluation the page shows."""
    out = [(f"results/headline/{w}-{m}.json", w, m, "lidar") for w in WORLDS for m in MODES]
    out += [(f"results/camera/{w}-{CAMERA_MODE}.json", w, CAMERA_MODE, "camera") for w in WORLDS]
    return out


def suites():
    """(relative json path, mode) of every run over the benchmark suite the page shows."""
    return [(f"results/suite/{m}.json", m) for m in MODES]


RANDOM_WORLDS = 200  # the held-out test worlds of the generator, from seed 2^62 on


def randoms():
    """(relative json path, mode) of every run over the generator's random test worlds."""
    return [(f"results/random/{m}.json", m) for m in MODES]


# ---------------------------------------------------------------------------------------------
# Reading


def read_json(root, rel):
    path = os.path.join(root, rel)
    if not os.path.exists(path):
        raise Missing(f"missing {rel} (`bash tools/results.sh run` writes it)")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise Missing(f"{rel}: not valid JSON: {e}") from None


def need(d, rel, *keys):
    for k in keys:
        if k not in d:
            raise Missing(f"{rel}: no field '{k}'")
    return d


def _strip_comment(line):
    quote = None
    i = 0
    while i < len(line):
        c = line[i]
        if quote:
            if c == "\\" and quote == '"':
                i += 2
                continue
            if c == quote:
                quote = None
        elif c in "\"'":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i].rstrip()
        i += 1
    return line.rstrip()


def _scalar(s):
    s = s.strip()
    if s == "":
        return None
    if s[0] in '"[{':
        try:
            return json.loads(s)
        except json.JSONDecodeError:
            return s
    if s[0] == "'" and s[-1] == "'":
        return s[1:-1].replace("''", "'")
    low = s.lower()
    if low in ("true", "false"):
        return low == "true"
    if low in ("null", "~"):
        return None
    for conv in (int, float):
        try:
            return conv(s)
        except ValueError:
            pass
    return s


_KEY = re.compile(r"^([^\s:][^:]*):(?:\s+(.*))?$")


def read_card(path):
    """The subset of YAML the model cards are written in: block mappings and sequences by
    indentation, plain, double-quoted and flow scalars, # comments."""
    with open(path, encoding="utf-8") as f:
        raw = [_strip_comment(l.rstrip("\n")) for l in f]
    lines = [(len(l) - len(l.lstrip(" ")), l.strip()) for l in raw if l.strip()]

    def block(i, indent):
        if lines[i][1].startswith("- "):
            return seq(i, indent)
        return mapping(i, indent)

    def mapping(i, indent, first=None):
        out = {}
        while i < len(lines):
            ind, text = lines[i]
            if first is not None:
                ind, text, first = indent, first, None
            elif ind != indent or text.startswith("- "):
                break
            m = _KEY.match(text)
            if not m:
                raise Missing(f"{path}: cannot read line '{text}'")
            key, rest = m.group(1).strip(), m.group(2)
            i += 1
            if rest is None or rest == "":
                if i < len(lines) and (lines[i][0] > indent or
                                       (lines[i][0] == indent and lines[i][1].startswith("- "))):
                    out[key], i = block(i, lines[i][0])
                else:
                    out[key] = None
            else:
                out[key] = _scalar(rest)
        return out, i

    def seq(i, indent):
        out = []
        while i < len(lines) and lines[i][0] == indent and lines[i][1].startswith("- "):
            item = lines[i][1][2:].strip()
            if _KEY.match(item) and item[0] not in '"[{':
                value, i = mapping(i, indent + 2, first=item)
                out.append(value)
            else:
                out.append(_scalar(item))
                i += 1
        return out, i

    value, i = mapping(0, lines[0][0]) if lines else ({}, 0)
    if i != len(lines):
        raise Missing(f"{path}: cannot read line '{lines[i][1]}'")
    return value


# ---------------------------------------------------------------------------------------------
# Formatting


def pct(x):
    v = round(100.0 * x, 1)
    return f"{v:.0f}%" if v == round(v) else f"{v:.1f}%"


def fixed(x, digits):
    return f"{x:.{digits}f}"


def sig(x, digits=3):
    """x to `digits` significant digits, without an exponent for everyday magnitudes."""
    if x == 0 or not math.isfinite(x):
        return str(x)
    d = max(0, digits - 1 - int(math.floor(math.log10(abs(x)))))
    return f"{x:,.{d}f}"


def si(x):
    for f, p in ((1e9, " G"), (1e6, " M"), (1e3, " k")):
        if abs(x) >= f:
            return sig(x / f) + p
    return sig(x)


def seed_text(s):
    if s > 0 and s & (s - 1) == 0:
        return f"2^{s.bit_length() - 1}"
    return str(s)


TO_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def duration(x, unit):
    """A benchmark time in the unit that puts it between 1 and 1000 (ns, µs, ms, s)."""
    s = x * TO_SECONDS[unit]
    for f, name in ((1.0, "s"), (1e-3, "ms"), (1e-6, "µs")):
        if abs(s) >= f:
            return f"{sig(s / f)} {name}"
    return f"{sig(s / 1e-9)} ns"


# ---------------------------------------------------------------------------------------------
# Sections


def stamp(root):
    rel = "results/stamp.json"
    s = need(read_json(root, rel), rel, "commit", "machine")
    return [
        "# Results",
        "",
        "Generated by `bash tools/results.sh` from `results/*.json` and the model cards "
        "`models/*.yaml`; never edited by hand. `bash tools/results.sh run` measures again and "
        "`bash tools/results.sh check` says whether this page matches its sources.",
        "",
        f"Measured at commit `{s['commit']}` on {s['machine']}.",
        "",
    ]


def collisions_by_kind(ev):
    kinds = {}
    for e in ev.get("per_episode", []):
        if e.get("outcome") != "collision":
            continue
        label = e.get("collided_with", "") or "unknown"
        m = re.search(r"\(([^)]*)\)\s*$", label)
        kind = m.group(1) if m else ("wall" if "wall" in label else label)
        kinds[kind] = kinds.get(kind, 0) + 1
    return ", ".join(f"{k} {n}" for k, n in sorted(kinds.items(), key=lambda kv: (-kv[1], kv[0])))


def eval_table(root, rows, label_mode):
    loaded = []
    for rel, w, m, sensor in rows:
        ev = need(read_json(root, rel), rel, "world", "mode", "sensor", "episodes", "seed", "jitter",
                  "success_rate", "collision_rate", "timeout_rate", "spl", "mean_time_s",
                  "mean_path_length_m", "mean_ate_rmse_m")
        if (ev["world"], ev["mode"], ev["sensor"]) != (w, m, sensor):
            raise Missing(f"{rel}: holds world {ev['world']}, mode {ev['mode']}, sensor "
                          f"{ev['sensor']}; expected {w}, {m}, {sensor}")
        loaded.append((rel, ev))
    first = same_settings(loaded, "episodes", "seed", "jitter", "estimator")
    out = ["| world | mode | success | collision | timeout | SPL | time s | path m | ATE m |",
           "|---|---|---|---|---|---|---|---|---|"]
    notes = []
    for rel, ev in loaded:
        mode = label_mode(ev)
        out.append(f"| {ev['world']} | {mode} | {pct(ev['success_rate'])} | "
                   f"{pct(ev['collision_rate'])} | {pct(ev['timeout_rate'])} | "
                   f"{fixed(ev['spl'], 2)} | {fixed(ev['mean_time_s'], 1)} | "
                   f"{fixed(ev['mean_path_length_m'], 2)} | {fixed(ev['mean_ate_rmse_m'], 3)} |")
        c = collisions_by_kind(ev)
        if c:
            notes.append(f"`{ev['world']}` `{mode}`: {c}")
    if remeasured_text(loaded):
        out += ["", remeasured_text(loaded)]
    return first, out, notes


def same_settings(loaded, *keys):
    """The first of the (relative path, json) runs, after checking that every other holds the
    same value of each key (the table compares them side by side)."""
    first_rel, first = loaded[0]
    for rel, d in loaded[1:]:
        for k in keys:
            if d.get(k) != first.get(k):
                raise Missing(f"{rel}: {k} {d.get(k)} where {first_rel} has {first.get(k)}: "
                              "rerun `bash tools/results.sh run`")
    return first


def remeasured_text(loaded, how=" (`bash tools/results.sh rerun`)"):
    """The files measured again after the page's stamp (`results.sh rerun` writes "commit"
    into each; `how` names the command), by commit; empty when none was."""
    by = {}
    for rel, d in loaded:
        if d.get("commit"):
            by.setdefault(d["commit"], []).append(f"`{rel}`")
    return " ".join(f"Measured again at commit `{c}`{how}: {', '.join(r)}."
                    for c, r in sorted(by.items()))


def jitter_text(j):
    return (f"start and goal ±{j['start_goal_m']:g} m per axis, start heading "
            f"±{j['start_yaw_rad']:g} rad, static obstacles and each person's route "
            f"±{j['obstacle_m']:g} m per axis")


def eval_section(title, text, table, notes, notes_lead):
    """A heading, its paragraph, the table, and what the collisions were with (if any)."""
    out = [title, "", text, "", *table, ""]
    if notes:
        out += [notes_lead + "; ".join(notes) + ".", ""]
    return out


def headline(root):
    rows = [r for r in evals() if r[3] == "lidar"]
    first, table, notes = eval_table(root, rows, lambda ev: ev["mode"])
    return eval_section(
        "## Planner modes on the paper worlds",
        f"`build/activeslam_eval --world W --mode M --episodes {first['episodes']} --seed "
        f"{first['seed']}` (`results/headline/W-M.json`): {first['episodes']} episodes per world "
        f"and mode, each with seeded jitter ({jitter_text(first['jitter'])}), the full stack "
        f"(estimator `{first.get('estimator', '?')}` with the default settings of "
        "`docs/slam.yaml`; the planner on the SLAM pose and map). Success is the share of "
        "episodes that reach the goal, SPL weights each success by the shortest path over the "
        "path driven, the shortest path being the robot's geodesic on the true map from the "
        "start to the goal disc; time is simulated time, path the length "
        "driven, ATE the RMSE of the SLAM trajectory against the truth, each the mean over "
        "all episodes.",
        table, notes, "What the collisions were with (from `per_episode`): ")


def suite(root):
    loaded = []
    for rel, m in suites():
        s = need(read_json(root, rel), rel, "mode", "seed", "jitter", "episodes_per_world",
                 "overall", "worlds")
        if s["mode"] != m:
            raise Missing(f"{rel}: holds mode {s['mode']}; expected {m}")
        loaded.append((rel, s))
    first = same_settings(loaded, "episodes_per_world", "seed", "jitter", "estimator")
    first_rel = loaded[0][0]
    names = [w["world"] for w in first["worlds"]]
    for rel, s in loaded[1:]:
        if [w["world"] for w in s["worlds"]] != names:
            raise Missing(f"{rel}: other worlds than {first_rel}: rerun `bash tools/results.sh run`")

    def cell(r):
        avoidable = r.get("success_rate_avoidable")
        return (f"{pct(r['success_rate'])} ({'-' if avoidable is None else pct(avoidable)}) · "
                f"{pct(r['collision_static_rate'])} / {pct(r['collision_person_rate'])} · "
                f"{fixed(r['spl'], 2)}")

    modes = [s["mode"] for _, s in loaded]
    out = ["| world | " + " | ".join(f"`{m}`" for m in modes) + " |",
           "|---|" + "---|" * len(modes)]
    for i, name in enumerate(names):
        out.append(f"| {name} | " + " | ".join(cell(s["worlds"][i]) for _, s in loaded) + " |")
    out.append(f"| **all {len(names)}** | " + " | ".join(cell(s["overall"]) for _, s in loaded) + " |")
    if remeasured_text(loaded):
        out += ["", remeasured_text(loaded)]
    tests = []
    for _, m in suites():
        rel = f"results/suite_test/{m}.json"
        if not os.path.exists(os.path.join(root, rel)):
            continue
        t = need(read_json(root, rel), rel, "mode", "seed", "episodes_per_world", "overall", "commit")
        o = t["overall"]
        worlds = need(t, rel, "worlds")["worlds"]
        missed = ", ".join(f"`{w['world']}` {pct(w['success_rate'])}" for w in worlds if w["success_rate"] < 1)
        tests.append(f"`{m}` {pct(o['success_rate'])} ({pct(o['collision_static_rate'])} / "
                     f"{pct(o['collision_person_rate'])} collisions, SPL {fixed(o['spl'], 2)}; below 100%: "
                     f"{missed or 'none'}; seed {t['seed']}, "
                     f"{t['episodes_per_world']} per world, commit `{t['commit']}`, `{rel}`)")
    if tests:
        out += ["", "On a held-out seed of the same worlds (`build/activeslam_eval --suite worlds/benchmark "
                "--mode M --episodes N --seed 2`, the test episodes; seed 1 above is where the planners "
                "were chosen): " + "; ".join(tests) + "."]
    described = "; ".join(f"`{w['world']}`: {w['description']}" for w in first["worlds"])
    n = first["episodes_per_world"]
    return [
        "## Planner modes on the benchmark suite",
        "",
        f"`build/activeslam_eval --suite worlds/benchmark --mode M --episodes {n} --seed "
        f"{first['seed']}` (`results/suite/M.json`): {n} jittered episodes of each world of "
        "`worlds/benchmark/`, the same episodes in every mode. Each cell: success (success over "
        "the avoidable episodes) · collisions with static obstacles / with people · SPL. A "
        "missed episode counts as unavoidable when the simulator as an oracle (`sim::classify_miss`: "
        "the true map and the people's true future, driving from the start and from points "
        "before the miss) finds no way to the goal either.",
        "",
        *out,
        "",
        "The worlds: " + described + ".",
        "",
    ]


def random_worlds(root):
    loaded = []
    for rel, m in randoms():
        s = need(read_json(root, rel), rel, "mode", "random", "overall", "layouts", "episodes_per_world")
        if s["mode"] != m:
            raise Missing(f"{rel}: holds mode {s['mode']}; expected {m}")
        loaded.append((rel, s))
    first = same_settings(loaded, "random", "episodes_per_world", "seed", "estimator")

    def cell(r):
        return (f"{pct(r['success_rate'])} · {pct(r['collision_static_rate'])} / "
                f"{pct(r['collision_person_rate'])} · {pct(r['timeout_rate'])} · {fixed(r['spl'], 2)}")

    layouts = [g["layout"] for g in first["layouts"]]
    out = ["| layout | worlds | " + " | ".join(f"`{s['mode']}`" for _, s in loaded) + " |",
           "|---|---|" + "---|" * len(loaded)]
    for name in layouts:
        rows = [next(g for g in s["layouts"] if g["layout"] == name) for _, s in loaded]
        out.append(f"| {name} | {rows[0]['worlds']} | " + " | ".join(cell(r) for r in rows) + " |")
    out.append(f"| **all** | {first['random']['worlds']} | " +
               " | ".join(cell(s["overall"]) for _, s in loaded) + " |")
    remeasured = remeasured_text(loaded, how="")
    if remeasured:
        out += ["", remeasured]
    validation = []
    for _, m in randoms():
        rel = f"results/random_validation/{m}.json"
        if not os.path.exists(os.path.join(root, rel)):
            continue
        v = need(read_json(root, rel), rel, "mode", "random", "overall", "commit")
        o = v["overall"]
        validation.append(f"`{m}` {pct(o['success_rate'])} ({pct(o['collision_static_rate'])} / "
                          f"{pct(o['collision_person_rate'])} collisions, {pct(o['timeout_rate'])} timeouts, "
                          f"SPL {fixed(o['spl'], 2)}; {v['random']['worlds']} worlds from seed "
                          f"{v['random']['seed_base']} on, commit `{v['commit']}`, `{rel}`)")
    if validation:
        out += ["", "On the validation worlds, where changes to the planners and the simulator are "
                "judged (`build/activeslam_eval --random N --random-seed-base 2305843009213693952 "
                "--mode M`, seeds 2^61 on): " + "; ".join(validation) + "."]
    r = first["random"]
    return [
        "## Planner modes on random worlds of the generator",
        "",
        f"`build/activeslam_eval --random {r['worlds']} --mode M` (`results/random/M.json`): "
        f"{r['worlds']} worlds of the generator's `{r['layout']}` layout from seed {r['seed_base']} "
        "(2^62) on, which no training, validation or tuning uses, one episode each, the same in "
        "every mode; the full stack, FastSLAM included. Each cell: success · collisions with "
        "static obstacles / with people · timeouts · SPL.",
        "",
        *out,
        "",
    ]


def slam_vs_mrpt(root):
    """The FastSLAM harness's runs (tools/slam_vs_mrpt.sh): the scored set and the validation set."""
    out = ["## FastSLAM beside MRPT's rbpf-slam", "",
           "`bash tools/slam_vs_mrpt.sh` (`results/slam_vs_mrpt.json`, the logs simulated with seed 1) "
           "and `bash tools/slam_vs_mrpt.sh --logs DIR` on `tools/make_slam_logs.sh DIR build 2` "
           "(`results/slam_vs_mrpt_validation.json`, the logs simulated with seed 2, where the "
           "settings were chosen; MRPT's two logs are in both, so on those two the scored set is "
           "not held out): `activeslam_rawlog` with its defaults on every log and MRPT's "
           "`rbpf-slam` with its stock ICP configuration, one after the other on the same machine "
           "(docs/slam.md), each once per seed (ours `--seed`, MRPT's `RANDOM_SEED`). ATE RMSE "
           "against the ground truth by nearest stamp, no alignment; ours is its most likely "
           "particle's path, MRPT's its particles' mean per step. Each figure is the median over "
           "the seeds, with the ATE's range in brackets; the largest error is that of any run.", ""]
    def ate(r):
        if "ate_rmse_m_min" not in r or r["ate_rmse_m_min"] == r["ate_rmse_m_max"]:
            return fixed(r["ate_rmse_m"], 3)
        return (f"{fixed(r['ate_rmse_m'], 3)} ({fixed(r['ate_rmse_m_min'], 3)}–"
                f"{fixed(r['ate_rmse_m_max'], 3)})")
    for rel, title in (("results/slam_vs_mrpt.json", "Scored set"),
                       ("results/slam_vs_mrpt_validation.json", "Validation set")):
        j = need(read_json(root, rel), rel, "commit", "machine", "summary", "logs")
        seeds = sorted({k for lg in j["logs"] for k in lg.get("seeds", [])})
        out += [f"{title} (`{rel}`, commit `{j['commit']}`, {j['machine']}"
                + (f"; seeds {', '.join(map(str, seeds))}" if seeds else "") + "):", "",
                "| log | scans | ATE ours, m | ATE MRPT, m | ours/MRPT | largest error ours / MRPT, m "
                "| odometry alone, m | wall ours / MRPT, s |",
                "|---|---|---|---|---|---|---|---|"]
        for lg in j["logs"]:
            o, m, d = lg["ours"], lg["mrpt"], lg["odometry"]
            ratio = o["ate_rmse_m"] / m["ate_rmse_m"] if m["ate_rmse_m"] else float("nan")
            out.append(f"| `{lg['log']}` | {lg['scans']} | {ate(o)} | "
                       f"{ate(m)} | {fixed(ratio, 2)}x | "
                       f"{fixed(o['max_error_m'], 2)} / {fixed(m['max_error_m'], 2)} | "
                       f"{fixed(d['ate_rmse_m'], 3)} | {fixed(o['wall_time_s'], 1)} / "
                       f"{fixed(m['wall_time_s'], 1)} |")
        sm = j["summary"]
        half = (f", at most half MRPT's on {sm['ours_at_most_half_on']}"
                if "ours_at_most_half_on" in sm else "")
        out += ["", f"ATE ours/MRPT: geometric mean {fixed(sm['ate_ratio_geomean'], 2)}x; ours lower "
                f"on {sm['ours_lower_on']} of {sm['logs_compared']} logs{half}. Wall time, all logs: ours "
                f"{fixed(sm['wall_time_s']['ours'], 0)} s, MRPT {fixed(sm['wall_time_s']['mrpt'], 0)} s.", ""]
    return out


def robot_deadlines(root):
    """activeslam_robot's safety loop beside a slowed SLAM (tools/robot_deadlines.sh)."""
    rel = "results/robot_deadlines.json"
    j = need(read_json(root, rel), rel, "commit", "machine", "runs")
    out = ["## The robot's deadlines", "",
           f"`bash tools/robot_deadlines.sh` (`{rel}`, commit `{j['commit']}`, {j['machine']}): "
           "`activeslam_robot` against scripted drivers over UDP multicast in a private network "
           "namespace, the robot on CPU 0 at the normal priority and the drivers on CPU 1 at a real-time "
           "one, the `goal_seeker` planner; "
           "measured on the drivers' side from LCM's reception times. Jitter is |period - "
           "200 ms| of `CMD_VEL`; the stop times run from the first scan showing an obstacle "
           "0.07 m from the footprint, and from the last `SCAN`/`ODOM`.", "",
           "| SLAM update | stale_timeout_s | CMD_VEL periods | jitter median / p99, ms | "
           "emergency stop, ms | stale-input stop, s |",
           "|---|---|---|---|---|---|"]
    for r in j["runs"]:
        p = r["probe"]
        jit = p["period_jitter_ms"]
        slam = "as it is" if r["slam_delay_ms"] == 0 else f"+{r['slam_delay_ms']} ms sleep"
        out.append(f"| {slam} | {r['stale_timeout_s']} | {jit['n']} | {fixed(jit['median'], 2)} / "
                   f"{fixed(jit['p99'], 2)} | {fixed(p['estop_ms'], 1)} | {fixed(p['stale_stop_s'], 3)} |")
    out += ["", "The robot's own deadline report for each run:", ""]
    for r in j["runs"]:
        out.append(f"- {r['name']}: {r['robot_report'].removeprefix('activeslam_robot: ')}")
    return out + [""]


def camera(root):
    rows = [r for r in evals() if r[3] == "camera"]
    first, table, notes = eval_table(root, rows, lambda ev: f"{ev['mode']} (camera)")
    return eval_section(
        "## Camera mode on the paper worlds",
        f"`build/activeslam_eval --world W --mode {CAMERA_MODE} --sensor camera --episodes "
        f"{first['episodes']} --seed {first['seed']}` (`results/camera/W-{CAMERA_MODE}.json`): "
        "the same jittered episodes; FastSLAM keeps the lidar, the planner steers `d3qn_camera` "
        "on the pseudo-scan of the depth the FCRN predicts from the RGB image "
        "([camera.md](camera.md)).",
        table, notes, "What the collisions were with: ")


def worlds_text(s):
    try:
        w = json.loads(s) if isinstance(s, str) else s
        return (f"{w['static_min']}–{w['static_max']} static obstacles and "
                f"{w['people_min']}–{w['people_max']} walking people per world")
    except (ValueError, KeyError, TypeError):
        return str(s)


def load_cards(root):
    cards = {}
    for path in sorted(glob.glob(os.path.join(root, "models", "*.yaml"))):
        cards[os.path.splitext(os.path.basename(path))[0]] = (os.path.relpath(path, root), read_card(path))
    for name in POLICIES + [DEPTH]:
        if name not in cards:
            raise Missing(f"missing models/{name}.yaml, the model card of a shipped model")
    order = POLICIES + sorted(n for n, (_, c) in cards.items()
                              if n not in POLICIES and c.get("format", "").startswith("activeslam-policy"))
    return cards, order


def teacher_text(t):
    """One teacher of a distilled network, from its block of the card."""
    steps = t.get("steps")
    m = re.search(r"of (\d+) networks", str(t.get("selected", "")))
    n = len(t.get("teachers") or []) or (int(m.group(1)) if m else 0)
    student = n or "distillation" in t or str(t.get("selected", "")).startswith("distilled")
    if not isinstance(steps, int):
        return "a student" if student else "a network"
    if student:
        return f"a student of {n} ({steps:,} states)" if n else f"a student ({steps:,} states)"
    return f"{steps:,} steps"


def minutes(s):
    return f"{s:,} s ({s / 60:.0f} min)"


def models(root):
    cards, order = load_cards(root)
    rel_parity = "results/parity.json"
    parity = read_json(root, rel_parity)
    pol = parity.get("policy", {})
    ev_rows, train_rows, par_rows = [], [], []
    base = None
    for name in order:
        rel, c = cards[name]
        e = c.get("evaluation")
        if not isinstance(e, dict):
            raise Missing(f"{rel}: no evaluation section (`bash tools/make_models.sh` writes it)")
        need(e, rel + " evaluation", "episodes", "seed_base", "success_rate", "collision_rate",
             "timeout_rate", "survival_rate", "mean_steps", "mean_min_clearance_m", "worlds")
        if base is None:
            base = e
        elif (e["episodes"], e["seed_base"], e["worlds"]) != (base["episodes"], base["seed_base"], base["worlds"]):
            raise Missing(f"{rel}: evaluated on other worlds than {cards[order[0]][0]}")
        goal = c.get("reward") == "goal"
        obs = c.get("observation", {}) or {}
        ev_rows.append(
            f"| `{name}` | {c.get('reward', '?')} | {obs.get('sensor', '?')}, {obs.get('size', '?')} "
            f"| {pct(e['success_rate']) if goal else '–'} | {pct(e['collision_rate'])} | "
            f"{pct(e['timeout_rate'])} | {pct(e['survival_rate'])} | {fixed(e['mean_steps'], 1)} | "
            f"{fixed(e['mean_min_clearance_m'], 3)} |")
        t = c.get("training", {}) or {}
        teachers = t.get("teachers") or []
        if teachers:
            what = (f"{t.get('steps', 0):,} states, distilled from {len(teachers)} teachers: "
                    + "; ".join(teacher_text(x) for x in teachers))
            wall = minutes(t["wall_time_s"]) + ", the distillation" if "wall_time_s" in t else "–"
        else:
            what = f"{t.get('steps', 0):,} steps, {t.get('episodes', 0):,} episodes"
            wall = minutes(t["wall_time_s"]) if "wall_time_s" in t else "–"
        built = (f"`{t['built_by']}` at `{t.get('commit', '?')}`" if t.get("built_by")
                 else "not by `make_models.sh` (the card names no command)")
        train_rows.append(f"| `{name}` | {c.get('algo', '?')} | {what} | {wall} | {t.get('selected', '–')} "
                          f"| {built} |")
        x = c.get("export", {}) or {}
        p = pol.get(name)
        if p is None:
            raise Missing(f"{rel_parity}: no entry for {name}")
        par_rows.append(f"| `{name}` | {x.get('max_abs_diff_folded_vs_trained', '–')} | "
                        f"{p['max_abs_diff']:.2g} over {p['reference_rows']} rows |")
    out = [
        "## Shipped policies on held-out random worlds",
        "",
        f"From the model cards' `evaluation` (`build/activeslam_policy_eval --model "
        f"models/NAME.onnx --episodes {base['episodes']}`, written into the card by "
        f"`bash tools/make_models.sh`): C++, OpenCV DNN, the ground-truth pose, {base['episodes']} "
        f"random worlds from seed {seed_text(base['seed_base'])} on ({worlds_text(base['worlds'])}), "
        "which neither training nor validation uses. Survival: the share of episodes without a "
        "collision (the `paper` reward has no goal, so its episodes run to the step limit). "
        "Closest: the mean over episodes of the closest approach, robot surface to obstacle "
        "surface.",
        "",
        "| model | reward | input | goal | collision | timeout | survival | mean steps | closest m |",
        "|---|---|---|---|---|---|---|---|---|",
        *ev_rows,
        "",
        "How each was trained and chosen (the cards' `training`; the teachers of a distilled "
        "network are listed in its card):",
        "",
        "| model | algorithm | training | wall time | selected | built by |",
        "|---|---|---|---|---|---|",
        *train_rows,
        "",
        "Parity: the card's `export.max_abs_diff_folded_vs_trained` (the exported network against "
        "the trained one, in PyTorch) and OpenCV DNN against PyTorch's Q-values on the card's "
        "reference inputs (`build/activeslam_policy_eval --model NAME --parity`, "
        "`results/parity.json`; the test's bar is 1e-4):",
        "",
        "| model | exported vs trained, max abs ΔQ | OpenCV vs PyTorch, max abs ΔQ |",
        "|---|---|---|",
        *par_rows,
        "",
    ]
    out += depth(cards, parity)
    return out


def depth(cards, parity):
    rel, c = cards[DEPTH]
    e = c.get("evaluation")
    if not isinstance(e, dict):
        raise Missing(f"{rel}: no evaluation section")
    need(e, rel + " evaluation", "frames", "world_seed_base", "rel", "rms_m", "log10", "delta_1_25",
         "delta_1_25_2", "delta_1_25_3")
    t = c.get("training", {}) or {}
    d = parity.get("depth", {}).get(DEPTH)
    if d is None:
        raise Missing(f"results/parity.json: no depth entry for {DEPTH}")
    out = [
        "## Depth network",
        "",
        f"`{DEPTH}` on {e['frames']:,} frames of held-out rendered worlds (from seed "
        f"{seed_text(e['world_seed_base'])} on; every pixel, the card's `evaluation`, "
        "`build/activeslam_depth_eval --frames 1000`):",
        "",
        "| rel | RMSE m | log10 | δ < 1.25 | δ < 1.25² | δ < 1.25³ |",
        "|---|---|---|---|---|---|",
        f"| {fixed(e['rel'], 3)} | {fixed(e['rms_m'], 3)} | {fixed(e['log10'], 3)} | "
        f"{fixed(e['delta_1_25'], 3)} | {fixed(e['delta_1_25_2'], 3)} | {fixed(e['delta_1_25_3'], 3)} |",
        "",
    ]
    if e.get("nyu_fcrn"):
        out += [f"Beside it, as the card quotes it: {e['nyu_fcrn']}.", ""]
    if t:
        out += [f"Training: {t.get('frames', 0):,} frames, {t.get('epochs', '?')} epochs, "
                f"{minutes(t['wall_time_s']) if 'wall_time_s' in t else '–'}; loss {t.get('loss', '?')}. "
                f"OpenCV DNN against PyTorch on the reference frame "
                f"(`build/activeslam_depth_eval --parity`): max abs difference "
                f"{d['max_abs_diff_m']:.2g} m.", ""]
    return out


BENCH_STD = {"name", "family_index", "per_family_instance_index", "run_name", "run_type",
             "repetitions", "repetition_index", "threads", "aggregate_name", "aggregate_unit",
             "iterations", "real_time", "cpu_time", "time_unit", "label", "error_occurred",
             "error_message"}


def bench(root):
    rel = "results/bench.json"
    b = need(read_json(root, rel), rel, "benchmarks")
    ctx = b.get("context", {})
    rows = []
    for r in b["benchmarks"]:
        if r.get("run_type") != "aggregate" or r.get("aggregate_name") != "median":
            continue
        need(r, rel, "real_time", "cpu_time", "time_unit")
        if r["time_unit"] not in TO_SECONDS:
            raise Missing(f"{rel}: {r['name']}: unknown time_unit '{r['time_unit']}'")
        name = r.get("run_name") or re.sub(r"_median$", "", r["name"])
        counters = [f"{k} {si(v)}" for k, v in sorted(r.items())
                    if k not in BENCH_STD and isinstance(v, (int, float)) and not isinstance(v, bool)]
        rows.append(f"| `{name}` | {duration(r['real_time'], r['time_unit'])} | "
                    f"{duration(r['cpu_time'], r['time_unit'])} | "
                    f"{', '.join(counters) or '–'} |")
    if not rows:
        raise Missing(f"{rel}: no median rows; run the benchmarks with "
                      "--benchmark_repetitions=5 --benchmark_report_aggregates_only=true")
    reps = {r.get("repetitions") for r in b["benchmarks"] if r.get("run_type") == "aggregate"}
    where = []
    if "num_cpus" in ctx:
        where.append(f"{ctx['num_cpus']} CPUs")
    if "mhz_per_cpu" in ctx:
        where.append(f"{ctx['mhz_per_cpu']} MHz")
    if "library_build_type" in ctx:
        where.append(f"benchmark library built as {ctx['library_build_type']}")
    again = ""
    if b.get("commit"):
        need(b, rel, "machine")
        again = (f" Measured again at commit `{b['commit']}` on {b['machine']} "
                 "(`bash tools/results.sh bench`).")
    return [
        "## Benchmarks",
        "",
        "`taskset -c 0 build/activeslam_bench --benchmark_repetitions=5 "
        "--benchmark_report_aggregates_only=true` (`results/bench.json`), one pinned core; the "
        f"median of {', '.join(str(x) for x in sorted(reps, key=str))} repetitions"
        + (f" ({', '.join(where)})" if where else "") + "." + again + " What each benchmark "
        "measures: the README's \"Benchmarks\". A `/manual_time` row times only the part the "
        "benchmark measures itself.",
        "",
        "| benchmark | real time | CPU time | counters |",
        "|---|---|---|---|",
        *rows,
        "",
    ]


def pipeline(root):
    """The model pipeline's stages as timed by tools/make_models.sh (results/make_models.json);
    nothing while no stage has been timed."""
    rel = "results/make_models.json"
    if not os.path.exists(os.path.join(root, rel)):
        return ["## The model pipeline", "",
                "`bash tools/make_models.sh` has not timed a stage on this tree yet "
                f"(it writes `{rel}`).", ""]
    d = need(read_json(root, rel), rel, "stages", "commit", "machine")
    rows, train, rest, batch, together = [], {}, {}, set(), []
    for st in d["stages"]:
        need(st, rel, "model", "stage", "wall_s", "how")
        rows.append(f"| `{st['model']}` | {st['stage']} | {minutes(st['wall_s'])} | {st['how']} | "
                    f"`{st.get('commit', d['commit'])}` |")
        # A model's runs train at once (`all trainings`: the first start to the last end, or
        # without it the longest run), its later stages one by one; models built by one command
        # side by side have that command's time too (model `a+b`).
        m, t = st["model"], int(st["wall_s"])
        if "+" in m:
            together.append(f"`{m.replace('+', '`, `')}` side by side {minutes(t)}")
        elif st["stage"] == "all trainings":
            train[m] = t
            batch.add(m)
        elif st["stage"].startswith("train"):
            if m not in batch:
                train[m] = max(train.get(m, 0), t)
        else:
            rest[m] = rest.get(m, 0) + t
    models = list(dict.fromkeys(st["model"] for st in d["stages"] if "+" not in st["model"]))
    sums = ", ".join(f"`{m}` {minutes(train.get(m, 0) + rest.get(m, 0))}" for m in models)
    sums += f"; all, one after the other, {minutes(sum(train.values()) + sum(rest.values()))}"
    if together:
        sums += "; " + "; ".join(together)
    return [
        "## The model pipeline",
        "",
        f"`bash tools/make_models.sh` (`{rel}`), {d['machine']}: each "
        "stage's wall time (the stages are Ray tasks, `tools/ray_pipeline.py`: runs of one model "
        "train at once, as many as there are CPUs, each timed on its own, `all trainings` from "
        "the first start to the last end; `kept`: done before, 0 s; `resumed`: continued from "
        f"its checkpoint, the time of the last part). Wall time by model: {sums}.",
        "",
        "| model | stage | wall time | how | commit |",
        "|---|---|---|---|---|",
        *rows,
        "",
    ]

def ray(root):
    """The sharded evaluation on Ray beside activeslam_eval's process pool
    (tools/ray_eval_bench.py, results/ray_eval.json); nothing measured yet says so."""
    rel = "results/ray_eval.json"
    head = ["## Ray", ""]
    if not os.path.exists(os.path.join(root, rel)):
        return head + ["`tools/ray_eval_bench.py` has not run on this tree yet (it writes "
                       f"`{rel}`).", ""]
    d = need(read_json(root, rel), rel, "commit", "machine", "settings", "tasks", "wall_s", "median_wall_s",
             "ray_shards_median_wall_s", "speedup_ray_2_over_1", "speedup_ray_shards_2_over_1",
             "speedup_pool_2_over_1", "identical_results")
    st = d["settings"]
    rows = []
    for c, med in d["median_wall_s"].items():
        shard = d["ray_shards_median_wall_s"].get(c)
        rows.append(f"| {c} | {sig(med)} s | {'-' if shard is None else sig(shard) + ' s'} | "
                    f"{', '.join(sig(w) for w in d['wall_s'][c])} |")
    same = ("the same in every run (the measured wall times aside)" if d["identical_results"]
            else "NOT the same in every run")
    return head + [
        f"`.venv/bin/python tools/ray_eval_bench.py` (`{rel}`), commit `{d['commit']}`, {d['machine']}: "
        f"one `activeslam_eval` run of {d['tasks']} episodes (worlds {st['worlds'].replace(',', ', ')}, "
        f"{st['episodes']} each, seed {st['seed']}, the full stack each) as {st['shards']} Ray shards on a "
        f"local Ray of 1 and of 2 CPUs (`tools/ray_pipeline.py eval`), beside `activeslam_eval --workers 1` "
        f"and `2`, alternated, {st['repeats']} times each; medians. The wall time counts from the command's "
        "start to its end, the Ray start included; the shards' column from the first shard submitted "
        f"to the last one back. Results: {same}.",
        "",
        "| run | wall time | shards on Ray | each run |",
        "|---|---|---|---|",
        *rows,
        "",
        f"2 CPUs over 1 on Ray: {d['speedup_ray_2_over_1']:.2f}x end to end, "
        f"{d['speedup_ray_shards_2_over_1']:.2f}x for the shards; the process pool's 2 workers over 1: "
        f"{d['speedup_pool_2_over_1']:.2f}x.",
        "",
    ]


def sb3(root):
    """The project's learner beside Stable-Baselines3's DQN (tools/sb3_compare.py,
    results/sb3_compare*.json, one file per seed); nothing measured yet says so."""
    rels = sorted(r for r in os.listdir(os.path.join(root, "results"))
                  if r.startswith("sb3_compare") and r.endswith(".json"))
    head = ["## The project's learner beside Stable-Baselines3", ""]
    if not rels:
        return head + ["`tools/sb3_compare.py` has not run on this tree yet (it writes "
                       "`results/sb3_compare.json`).", ""]
    rows, notes, ratios = [], [], []
    for rel in rels:
        rel = "results/" + rel
        d = need(read_json(root, rel), rel, "commit", "machine", "settings", "learners", "goal_rate_target")
        st = need(d["settings"], rel, "total_steps", "seed", "num_envs", "validate_steps", "validation_episodes",
                  "test_episodes")
        m = d["machine"]
        notes.append(f"seed {st['seed']}: `{rel}`, commit `{d['commit']}`, {m.get('cpu', '?')}, "
                     f"{m.get('cores', '?')} cores")
        target = d["goal_rate_target"]
        by = {}
        for key, name in (("project", "`train_dqn.py` (D3QN)"), ("sb3", "SB3 `DQN` (MlpPolicy)")):
            r = need(d["learners"].get(key, {}), rel, "env_steps_per_s", "train_wall_s", "wall_s_to_goal_rate_0_90",
                     "step_to_goal_rate_0_90", "best_validation", "test")
            by[key] = r
            reach = ("never" if r["wall_s_to_goal_rate_0_90"] is None else
                     f"{si(r['step_to_goal_rate_0_90'])} steps, {sig(r['wall_s_to_goal_rate_0_90'])} s")
            t = r["test"]
            rows.append(f"| {name} | {st['seed']} | {sig(r['env_steps_per_s'])} | {sig(r['train_wall_s'])} s | "
                        f"{reach} | {fixed(r['best_validation']['score'], 3)} | {pct(t['goal'])} | "
                        f"{pct(t['collision'])} | {pct(t['timeout'])} |")
        p, b = by["project"], by["sb3"]
        to = ("-" if p["wall_s_to_goal_rate_0_90"] is None or b["wall_s_to_goal_rate_0_90"] is None else
              f"{b['wall_s_to_goal_rate_0_90'] / p['wall_s_to_goal_rate_0_90']:.2f}x")
        ratios.append(f"seed {st['seed']}: steps/s {b['env_steps_per_s'] / p['env_steps_per_s']:.2f}x, "
                      f"wall time to {target:.2f} {to}")
    return head + [
        f"`.venv/bin/python tools/sb3_compare.py --total-steps {st['total_steps']} --seed K` runs both "
        f"learners side by side, one core each, on the same Gymnasium env (`tools/activeslam_env.py`: "
        f"the same observation, reward, worlds, {st['num_envs']} environments, one update per vector step "
        "and the hyperparameters they share). Both are validated by `train_dqn.validate` every "
        f"{si(st['validate_steps'])} steps on {st['validation_episodes']} validation worlds, and both best "
        f"networks are scored by one greedy loop on {st['test_episodes']} held-out worlds from seed 2^62. "
        "Steps/s counts from the start to the last validation, validations included; compare speeds "
        "within a seed. SB3's DQN has neither dueling streams nor the double-Q target. Runs: "
        + "; ".join(notes) + ".",
        "",
        f"| learner | seed | env steps/s | training | first validation >= {target:.2f} | best validation | "
        "test goal | test collision | test timeout |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        "SB3 over `train_dqn.py`: " + "; ".join(ratios) + ".",
        "",
    ]


SEED_ROLE = {1: "validation", 2: "test"}
EXPLORE_STRATEGIES = ["nearest", "information"]


def explore(root):
    """The exploration benchmark (tools/explore_bench.sh, results/explore/seed<S>/<strategy>.json):
    both strategies per world, the issue's bars, and information's path to 95% coverage over
    nearest's on the episodes both reached it."""
    head = ["## Exploration", ""]
    base = os.path.join(root, "results", "explore")
    seeds = sorted(d for d in (os.listdir(base) if os.path.isdir(base) else []) if re.fullmatch(r"seed\d+", d))
    if not seeds:
        return head + ["`tools/explore_bench.sh` has not run on this tree yet (it writes "
                       "`results/explore/seed<S>/`).", ""]
    out = list(head)
    for sd in sorted(seeds, key=lambda d: int(d[4:])):
        runs = {}
        for strategy in EXPLORE_STRATEGIES:
            rel = f"results/explore/{sd}/{strategy}.json"
            j = need(read_json(root, rel), rel, "mode", "explore_strategy", "explore_drive", "seed",
                     "episodes_per_world", "worlds", "overall", "commit", "machine")
            if j["mode"] != "explore" or j["explore_strategy"] != strategy:
                raise Missing(f"{rel}: holds {j['mode']}/{j['explore_strategy']}; expected explore/{strategy}")
            runs[strategy] = (rel, j)
        (n_rel, nj), (i_rel, ij) = runs["nearest"], runs["information"]
        for k in ("seed", "episodes_per_world", "explore_drive", "jitter"):
            if nj.get(k) != ij.get(k):
                raise Missing(f"{i_rel}: {k} {ij.get(k)} where {n_rel} has {nj.get(k)}: rerun tools/explore_bench.sh")
        if [w["world"] for w in nj["worlds"]] != [w["world"] for w in ij["worlds"]]:
            raise Missing(f"{i_rel}: other worlds than {n_rel}: rerun tools/explore_bench.sh")
        seed, n = ij["seed"], ij["episodes_per_world"]
        role = f" ({SEED_ROLE[seed]} set)" if seed in SEED_ROLE else ""
        def row(world, strategy, r):
            p95 = r["mean_path_to_95_coverage_m"]
            return (f"| {world} | {strategy} | {fixed(r['mean_coverage'], 3)} ({fixed(r['min_coverage'], 3)}) | "
                    f"{pct(r['coverage_95_rate'])} | {fixed(r['min_map_precision'], 3)} | "
                    f"{fixed(r['mean_ate_rmse_m'], 3)} / {fixed(r['max_ate_rmse_m'], 3)} | "
                    f"{pct(r['collision_static_rate'])} / {pct(r['collision_person_rate'])} | "
                    f"{'-' if p95 is None else fixed(p95, 1)} |")

        rows, held = [], []
        for wi, w in enumerate(ij["worlds"]):
            rows += [row(w["world"], st, runs[st][1]["worlds"][wi]) for st in EXPLORE_STRATEGIES]
        rows += [row(f"**all {len(ij['worlds'])}**", st, runs[st][1]["overall"]) for st in EXPLORE_STRATEGIES]
        multi = {w["world"] for w in ij["worlds"] if "/benchmark/" in w.get("file", "")}
        for strategy in EXPLORE_STRATEGIES:
            good = [w["world"] for w in runs[strategy][1]["worlds"] if w["world"] in multi and
                    w["coverage_95_rate"] == 1 and w["min_map_precision"] >= 0.95 and
                    w["max_ate_rmse_m"] <= 0.05 and w["collision_static_rate"] == 0]
            held.append(f"{strategy} {len(good)} of {len(multi)}" + (f" ({', '.join(good)})" if good else ""))
        # Paired: the same world and episode, both at 95%.
        pn = pi = an = ai = 0.0
        pairs = 0
        for wn, wi_ in zip(nj["worlds"], ij["worlds"]):
            for en, ei in zip(wn["per_episode"], wi_["per_episode"]):
                if en["episode"] != ei["episode"]:
                    raise Missing(f"{i_rel}: episodes out of order in {wi_['world']}")
                if en["path_to_95_coverage_m"] is None or ei["path_to_95_coverage_m"] is None:
                    continue
                pairs += 1
                pn += en["path_to_95_coverage_m"]
                pi += ei["path_to_95_coverage_m"]
                an += en["ate_rmse_m"]
                ai += ei["ate_rmse_m"]
        # The pose-uncertainty term at work: loop closures the information strategy chose.
        closing = [e["explore_loop_closures"] for w in ij["worlds"] for e in w["per_episode"]]
        loops = (f"The information strategy chose {sum(closing)} loop closures, in "
                 f"{sum(1 for c in closing if c > 0)} of its {len(closing)} episodes.")
        ratio = (f"{pi / pn:.2f}x ({pi / pairs:.1f} m against {pn / pairs:.1f} m), mean ATE "
                 f"{ai / pairs:.3f} m against {an / pairs:.3f} m, over {pairs} episodes" if pairs else
                 "no episode reached 95% with both")
        out += [
            f"### Seed {seed}{role}",
            "",
            f"`bash tools/explore_bench.sh --seed {seed} --episodes {n} --drive {ij['explore_drive']}` "
            f"(`results/explore/{sd}/`, commit `{ij['commit']}`, {ij['machine']}): {n} jittered episodes of "
            f"each world, the same episodes for both strategies, the {ij['explore_drive']} drive. Each row: "
            "mean coverage of the reachable free area at the end (the lowest) · the share of episodes at "
            "95% or more · the lowest map precision · mean / largest ATE · collisions with static "
            "obstacles / with people (either ends the episode) · the mean path to 95% (m) of the episodes "
            "that reached it.",
            "",
            "| world | strategy | coverage (min) | >= 95% | min precision | ATE m mean / max | collision static / person | path to 95% m |",
            "|---|---|---|---|---|---|---|---|",
            *rows,
            "",
            "Multi-room worlds where every episode reached 95% coverage with map precision >= 0.95, "
            "ATE <= 5 cm and no static collision: " + "; ".join(held) + ". Information's path to 95% "
            "over nearest's, on the episodes both reached it: " + ratio + ". " + loops,
            "",
            f"![coverage and map precision over time, seed {seed}](img/explore_coverage_{sd}.png)",
            "",
        ]
    return out


def wall_text(s):
    return f"{sig(s)} s ({s / 60:.0f} min)" if s >= 60 else f"{sig(s)} s"


def soak(root):
    """The soak benchmark (tools/soak.sh): resident memory over a long run of the full stack and
    of the training VecEnv, and the SLAM grids against their worlds; nothing measured yet says so."""
    runs = [("full stack", "results/soak.json"), ("training VecEnv", "results/soak_vecenv.json")]
    mix = "results/soak_vecenv_mix.json"  # the VecEnv on every layout of the generator
    if os.path.exists(os.path.join(root, mix)):
        runs.append(("training VecEnv, mix layout", mix))
    head = ["## Soak", ""]
    if not any(os.path.exists(os.path.join(root, rel)) for _, rel in runs):
        return head + ["`bash tools/soak.sh` has not run on this tree yet (it writes "
                       "`results/soak.json` and `results/soak_vecenv.json`).", ""]
    rows, notes = [], []
    trimmed = ""
    for name, rel in runs:
        if not os.path.exists(os.path.join(root, rel)):
            rows.append(f"| {name} | not run | | | | | | | |")
            continue
        j = need(read_json(root, rel), rel, "commit", "machine", "steps", "steps_requested",
                 "wall_time_s", "steps_per_s", "rss_start_mib", "rss_middle_mib", "rss_end_mib",
                 "bars", "step", "stack")
        bar = need(j["bars"], rel, "rss_flat")["rss_flat"]
        if rel == "results/soak.json" and j.get("rss_after_malloc_trim"):
            trimmed = (", each after glibc's `malloc_trim` has handed back the free pages an "
                       "episode left in its arenas")
        ran = f"{j['steps']:,}" + ("" if j["steps"] >= j["steps_requested"]
                                   else f" of {j['steps_requested']:,}")
        cpu = (f"{sig(j['steps_per_cpu_s'])}" if j.get("steps_per_cpu_s") else "–")
        rows.append(f"| {name} | {ran} | {wall_text(j['wall_time_s'])} | {sig(j['steps_per_s'])} | {cpu} | "
                    f"{fixed(j['rss_start_mib'], 1)} / {fixed(j['rss_middle_mib'], 1)} / "
                    f"{fixed(j['rss_end_mib'], 1)} | {fixed(j['rss_peak_mib'], 1)} | "
                    f"{100 * bar['value_fraction']:+.1f}% | {'pass' if bar['pass'] else 'FAIL'} |")
        worlds = j.get("random_world")
        notes.append(f"The {name} (`{rel}`, commit `{j['commit']}`, {j['machine']}): {j['stack']}; "
                     f"a step is {j['step']}."
                     + (f" Random worlds: layout {worlds.get('layout', 'room (training)')}, "
                        f"{j['episodes']:,} episodes." if worlds is not None else ""))
        if j["steps"] < j["steps_requested"]:
            notes.append(f"The {name} soak stopped at its wall-clock budget of "
                         f"{wall_text(j.get('max_wall_s') or j['wall_time_s'])}, after {j['steps']:,} "
                         f"of the {j['steps_requested']:,} steps asked for.")
        if "grid_within_world" in j["bars"]:
            g, a = j["bars"]["grid_within_world"], j["bars"]["allocated_grid_within_world"]
            w = j.get("widest_mapped", {})
            def beyond(e):  # how far the mapped cells reach out of the world's extent, m
                m, x = e["mapped_extent"], e["world_extent"]
                return max(x["min_x_m"] - m["min_x_m"], x["min_y_m"] - m["min_y_m"],
                           m["max_x_m"] - x["max_x_m"], m["max_y_m"] - x["max_y_m"])
            out = [beyond(e) for e in j["per_episode"] if "mapped_extent" in e]
            out = [d for d in out if d > g["tolerance_m"]]
            notes.append(
                f"Its SLAM grids over {j['episodes']:,} episodes: the mapped cells (free or occupied) "
                f"reach at most {fixed(g['max_mapped_over_world'], 2)}x the side of their world "
                f"(every episode's inside its world's extent, walls included, within "
                f"{fixed(g['tolerance_m'], 2)} m: {'pass' if g['pass'] else 'FAIL'}"
                + (f", {len(out)} episodes reach out by up to {fixed(max(out), 2)} m" if out else "")
                + (f"; the widest, {fixed(w['mapped_side_m'], 2)} m in {fixed(w['world_side_m'], 2)} m, "
                   f"in `{w['world']}`" if w else "") + "). "
                f"The grid the filter allocates reaches at most {fixed(a['max_allocated_over_world'], 2)}x "
                f"its world's side (every episode's inside its world's extent within "
                f"{fixed(a.get('tolerance_m', g['tolerance_m']), 2)} m: {'pass' if a['pass'] else 'FAIL'}); "
                f"the largest was {fixed(j['grid_max_side_m'], 2)} m ({j['grid_max_side_cells']} "
                f"cells) against a largest world of {fixed(j['world_max_side_m'], 2)} m.")
    return head + [
        "`bash tools/soak.sh` runs each soak on one pinned core (`taskset -c 0`). Resident memory "
        "(VmRSS) is sampled at the start, every 10,000 steps (between episodes, for the full "
        f"stack{trimmed}), at the sample nearest the middle and at the end; the bar is resident memory "
        "within 5% from the middle to the end. Steps/CPU-s counts the process's own CPU time, "
        "which does not depend on what else the machine runs; steps/s does.",
        "",
        "| soak | steps | wall time | steps/s | steps/CPU-s | RSS start / middle / end, MiB | "
        "peak, MiB | middle to end | bar |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        *[x for n in notes for x in (n, "")],
    ]


def footer():
    return [
        "## Elsewhere",
        "",
        "- The DQN / DDQN / D3QN comparison (the paper's Figs. 3 and 4): "
        "`bash tools/compare_algos.sh` writes `docs/img/fig3_loss.png`, `docs/img/fig4_reward.png` "
        "and the table `docs/img/training_summary.md`.",
        "- FastSLAM's accuracy and the real-data replays: [slam.md](slam.md) "
        "(`bash tools/slam_figures.sh`).",
        "",
    ]


def wrap(lines, width=100):
    """Paragraphs wrapped at `width` (tables, headings and list items are left as they are)."""
    out = []
    for line in lines:
        if line and not line.startswith(("|", "#", "- ")) and len(line) > width:
            out += textwrap.wrap(line, width, break_long_words=False, break_on_hyphens=False)
        elif line.startswith("- ") and len(line) > width:
            out += textwrap.wrap(line, width, subsequent_indent="  ", break_long_words=False,
                                 break_on_hyphens=False)
        else:
            out.append(line)
    return out


def render(root):
    lines = (stamp(root) + headline(root) + suite(root) + random_worlds(root) + slam_vs_mrpt(root) + robot_deadlines(root) + camera(root)
             + explore(root) + models(root) + pipeline(root) + ray(root) + sb3(root) + bench(root) + soak(root) + footer())
    return "\n".join(wrap(lines)).rstrip("\n") + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--out", help="where to write (default: ROOT/docs/results.md)")
    ap.add_argument("--list-evals", action="store_true")
    ap.add_argument("--list-suites", action="store_true")
    ap.add_argument("--list-randoms", action="store_true")
    a = ap.parse_args()
    if a.list_evals:
        for rel, w, m, sensor in evals():
            print(rel, w, m, sensor)
        return 0
    if a.list_suites:
        for rel, m in suites():
            print(rel, m)
        return 0
    if a.list_randoms:
        for rel, m in randoms():
            print(rel, m, RANDOM_WORLDS)
        return 0
    try:
        text = render(a.root)
    except Missing as e:
        print(f"results.py: {e}", file=sys.stderr)
        return 2
    out = a.out or os.path.join(a.root, "docs", "results.md")
    tmp = out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
