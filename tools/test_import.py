"""Tests of import_onnx.py: a network exported by export_onnx.py and rebuilt from its ONNX
graph and card gives the trained network's Q-values, and what cannot be rebuilt (an ensemble,
a file that is not the card's, a card of another shape) is refused by name (ctest
python.import)."""
import dataclasses
import os
import subprocess
import sys
import tempfile

import torch

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
import train_dqn as t  # noqa: E402


def network_file(tmp: str, name: str, **kw) -> tuple[str, torch.nn.Module, int]:
    """A train_dqn.py checkpoint of random weights, its advantage stream's outputs far from
    zero mean, so that unfolding the aggregation is put to the test."""
    s = dataclasses.replace(t.Settings(reward="paper", stack=2, hidden=32, stream_hidden=16), **kw)
    n_obs = s.sectors * s.stack
    q = t.make_network(s, n_obs).eval()
    with torch.no_grad():
        for p in q.parameters():
            p.add_(0.1 * torch.randn_like(p))
        if s.algo == "d3qn":
            q.advantage[2].bias.add_(torch.arange(10.0))
    path = os.path.join(tmp, name + ".pt")
    torch.save(dict(q=q.state_dict(), settings=dataclasses.asdict(s), n_obs=n_obs, step=123,
                    episodes=4), path)
    return path, q, n_obs


def run(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True)


def export(tmp: str, name: str, *checkpoints: str) -> str:
    r = run(os.path.join(TOOLS, "export_onnx.py"), *checkpoints, "--name", name, "--out-dir", tmp)
    assert r.returncode == 0, r.stderr
    return os.path.join(tmp, name + ".onnx")


def rebuild(onnx_path: str, out: str):
    return run(os.path.join(TOOLS, "import_onnx.py"), onnx_path, "--out", out)


def test_rebuilt_networks_give_the_trained_q_values():
    torch.manual_seed(0)
    with tempfile.TemporaryDirectory() as tmp:
        for name, kw in [("mlp", {}), ("conv", dict(conv_channels=4)), ("ddqn", dict(algo="ddqn"))]:
            path, q, n_obs = network_file(tmp, name, **kw)
            r = rebuild(export(tmp, name, path), os.path.join(tmp, name + "_rebuilt.pt"))
            assert r.returncode == 0, r.stderr
            ck = torch.load(os.path.join(tmp, name + "_rebuilt.pt"), weights_only=False)
            q2 = t.make_network(t.settings_of(ck), ck["n_obs"])
            q2.load_state_dict(ck["q"])
            x = torch.rand(256, n_obs)
            with torch.no_grad():
                diff = float((q2.eval()(x) - q(x)).abs().max())
            print(f"{name}: rebuilt vs trained max |dQ| {diff:.2g}")
            assert diff < 1e-5, (name, diff)
            assert ck["step"] == 123 and ck["imported"]["model"].endswith(name + ".onnx")


def test_what_cannot_be_rebuilt_is_refused_by_name():
    torch.manual_seed(1)
    with tempfile.TemporaryDirectory() as tmp:
        a, _, _ = network_file(tmp, "a")
        b, _, _ = network_file(tmp, "b")
        r = rebuild(export(tmp, "ens", a, b), os.path.join(tmp, "x.pt"))
        assert r.returncode != 0 and "ensemble of 2 networks" in r.stderr, r.stderr
        onnx_path = export(tmp, "one", a)
        card_path = os.path.join(tmp, "one.yaml")
        # Another network's weights under this card: the hash tells.
        with open(onnx_path, "r+b") as f:
            data = bytearray(f.read())
            data[-8] ^= 0xFF
            f.seek(0); f.write(data)
        r = rebuild(onnx_path, os.path.join(tmp, "x.pt"))
        assert r.returncode != 0 and "its card says" in r.stderr, r.stderr
        # A card whose settings make another network: refused, nothing written.
        onnx_path = export(tmp, "one", a)
        with open(card_path) as f:
            card = f.read()
        with open(card_path, "w") as f:
            f.write(card.replace('\\"stack\\": 2', '\\"stack\\": 3'))
        r = rebuild(onnx_path, os.path.join(tmp, "x.pt"))
        assert r.returncode != 0 and "the card does not describe this network" in r.stderr, r.stderr
        with open(card_path, "w") as f:
            f.write(card.replace("onnx_fnv1a64:", "hash:"))
        r = rebuild(onnx_path, os.path.join(tmp, "x.pt"))
        assert r.returncode != 0 and "one.yaml: no training settings" in r.stderr, r.stderr
        assert not os.path.exists(os.path.join(tmp, "x.pt"))


if __name__ == "__main__":
    from testing import run_tests
    run_tests(globals())
