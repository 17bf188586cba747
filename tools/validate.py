"""Score trained networks on more validation worlds than training validates on.

Training validates on 128-200 worlds, too few to tell candidates a point apart (the standard
error of a 94% survival rate on 128 worlds is 2 points). This scores checkpoints (best.pt,
q.pt or the snapshots of `train_dqn.py --keep-validated`) greedily on the same validation
worlds (seeds from 2^61, 0-1 people; never the test worlds of activeslam_policy_eval):

    .venv/bin/python tools/validate.py runs/X/validated/*.pt --each --episodes 512
    .venv/bin/python tools/validate.py runs/A/best.pt runs/B/best.pt --episodes 256

With --each every checkpoint is scored alone and the table is sorted best first; without it
the checkpoints are one ensemble, the mean of their Q-values (as `export_onnx.py A B`
exports it). Each member reads its own frames from the union of the members' frame offsets.

With --cpp each network (or ensemble) is exported to a temporary folder and scored by
build/activeslam_policy_eval instead, OpenCV DNN in C++ on both cores: the same worlds and,
to the episode, the same score, about 6x faster. An ensemble's members must then share one
observation, as export_onnx.py requires.
"""
import argparse
import dataclasses
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from train_dqn import (_BUILD, VALIDATION_SEED_BASE, make_envs, make_network, offsets_of,  # noqa: E402
                       settings_of)


@dataclasses.dataclass
class Member:
    path: str
    settings: object
    q: torch.nn.Module
    offsets: list
    about: dict  # the checkpoint less its weights: settings, n_obs, step, episodes, validation


def load(path: str, tool: str = "validate.py") -> Member:
    """A checkpoint as a network; `tool` names the caller in the error for an unreadable one."""
    if os.path.isdir(path):
        path = os.path.join(path, "best.pt")
    try:
        ck = torch.load(path, weights_only=False)
        s = settings_of(ck, f"{tool}: {path}")
        q = make_network(s, ck["n_obs"])
        q.load_state_dict(ck["q"])
    except Exception as e:  # any unreadable file: name it, no traceback
        raise SystemExit(f"{tool}: {path}: cannot read it as a train_dqn.py checkpoint "
                         f"({type(e).__name__}: {e})")
    q.eval()
    about = {k: v for k, v in ck.items() if k in ("settings", "n_obs", "step", "episodes", "wall_s",
                                                  "validation", "imported", "distillation")}
    return Member(path, s, q, offsets_of(s) or list(range(s.stack)), about)


def check_ensemble_members(members: list, weights: list[float], tool: str) -> None:
    """The members of an imported ensemble (tools/import_onnx.py) share one mean bias, so only
    the equal mean of all of them is the ensemble: all must be there, with equal weights."""
    groups: dict[str, list[tuple[dict, float]]] = {}
    for m, w in zip(members, weights):
        im = m.about.get("imported", {})
        if im.get("ensemble"):
            groups.setdefault(im["onnx_fnv1a64"], []).append((im, float(w)))
    for h, got in groups.items():
        im = got[0][0]
        n = im["ensemble"]["members"]
        ks = sorted(g["ensemble"]["member"] for g, _ in got)
        ws = sorted({w for _, w in got})
        if ks != list(range(1, n + 1)) or len(ws) != 1:
            raise SystemExit(f"{tool}: members {ks} of the imported ensemble {h} ({im['model']}) "
                             f"with weights {ws}: all {n} must be there, with equal weights, since "
                             "they share the ensemble's mean bias")


def summary(outcomes: list, reward: str) -> dict:
    """The rates of the episodes' outcomes, the score (goals, or survival for the paper
    reward) and the failed episodes' indices."""
    n = len(outcomes)
    goal = sum(o == "goal" for o in outcomes) / n
    collision = sum(o == "collision" for o in outcomes) / n
    failed = [i for i, o in enumerate(outcomes) if (o != "goal" if reward == "goal" else o == "collision")]
    return dict(goal=goal, collision=collision, score=goal if reward == "goal" else 1.0 - collision,
                failed=failed)


def score(members: list, episodes: int, seed_base: int, people_max: int) -> dict:
    """The mean-Q policy of the members on `episodes` validation worlds."""
    s0 = members[0].settings
    # export_onnx.py's _SAME_OBSERVATION less algo, stack and frame_offsets: here each member
    # reads its own frames from the union, so members of different histories can be scored.
    for m in members[1:]:
        for k in ("reward", "sectors", "motion_compensated", "sensor", "clip_range_m"):
            if getattr(m.settings, k) != getattr(s0, k):
                raise SystemExit(f"validate.py: {m.path}: {k} is {getattr(m.settings, k)!r}, "
                                 f"{members[0].path}'s {getattr(s0, k)!r}: not one observation")
    union = sorted({o for m in members for o in m.offsets})
    su = dataclasses.replace(s0, stack=len(union),
                             frame_offsets=",".join(map(str, union))
                             if union != list(range(len(union))) else "")
    envs = make_envs(su, episodes, seed_base, dict(people_min=0, people_max=people_max),
                     training=False)
    n_goal = 2 if s0.reward == "goal" else 0
    cols = [torch.tensor([union.index(o) * s0.sectors + k for o in m.offsets
                          for k in range(s0.sectors)] +
                         [len(union) * s0.sectors + k for k in range(n_goal)]) for m in members]
    obs = envs.reset()
    done = np.zeros(episodes, bool)
    outcomes = [""] * episodes
    while not done.all():
        with torch.no_grad():
            x = torch.from_numpy(obs)
            q = torch.stack([m.q(x[:, c]) for m, c in zip(members, cols)]).mean(0)
        obs, _, term, trunc, out = envs.step(q.argmax(1).numpy().tolist())
        for i in np.flatnonzero((term | trunc) & ~done):
            done[i], outcomes[i] = True, out[i]
    return summary(outcomes, s0.reward)


def score_cpp(members: list, episodes: int, seed_base: int, people_max: int) -> dict:
    """score()'s figures from the C++ evaluator on the exported network (--cpp)."""
    tools = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory() as tmp:
        steps = [("export_onnx.py", [sys.executable, os.path.join(tools, "export_onnx.py"),
                                     *[m.path for m in members], "--name", "validate", "--out-dir", tmp]),
                 ("activeslam_policy_eval",
                  [os.path.join(_BUILD, "activeslam_policy_eval"), "--model", os.path.join(tmp, "validate.onnx"),
                   "--episodes", str(episodes), "--seed-base", str(seed_base), "--people-max",
                   str(people_max), "--quiet", "--out", os.path.join(tmp, "eval.json")])]
        for name, cmd in steps:
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                raise SystemExit(f"validate.py --cpp: {name} failed ({r.returncode}): "
                                 f"{(r.stderr or r.stdout).strip()[-600:]}")
        with open(os.path.join(tmp, "eval.json")) as f:
            e = json.load(f)
    return summary([ep["outcome"] for ep in e["per_episode"]], members[0].settings.reward)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoints", nargs="+", help="train_dqn.py checkpoints or run folders")
    p.add_argument("--episodes", type=int, default=256, help="validation worlds")
    p.add_argument("--seed-base", type=int, default=VALIDATION_SEED_BASE,
                   help="first world seed (default 2^61, the validation worlds)")
    p.add_argument("--people-max", type=int, default=1, help="people per world, 0..this")
    p.add_argument("--each", action="store_true", help="score each checkpoint alone")
    p.add_argument("--csv", default="", help="also write the table here")
    p.add_argument("--cpp", action="store_true",
                   help="score through build/activeslam_policy_eval (the exported network, 6x faster)")
    a = p.parse_args(argv)
    if a.episodes < 1 or a.people_max < 0:
        p.error(f"--episodes must be >= 1 and --people-max >= 0, got {a.episodes} and {a.people_max}")
    members = [load(c) for c in a.checkpoints]
    groups = [[m] for m in members] if a.each else [members]
    rows = []
    for g in groups:
        check_ensemble_members(g, [1.0] * len(g), "validate.py")
        r = (score_cpp if a.cpp else score)(g, a.episodes, a.seed_base, a.people_max)
        rows.append((" + ".join(m.path for m in g), r))
        print(f"{rows[-1][0]}: score {r['score']:.4f}  goal {r['goal']:.4f}  "
              f"collision {r['collision']:.4f}  failed worlds {r['failed']}", flush=True)
    if len(rows) > 1:
        print(f"\nbest first ({a.episodes} worlds from {a.seed_base}):")
        for name, r in sorted(rows, key=lambda t: -t[1]["score"]):
            print(f"  {r['score']:.4f}  {name}")
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("checkpoint,episodes,goal,collision,score\n")
            for name, r in rows:
                f.write(f"{name},{a.episodes},{r['goal']:.4f},{r['collision']:.4f},{r['score']:.4f}\n")


if __name__ == "__main__":
    main()
