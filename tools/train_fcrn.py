"""Train the FCRN depth network (Laina et al. 2016, as Xie et al. 2017 and Wen et al. 2020 use
it) on camera frames rendered from random worlds, on CPU, and export it for OpenCV 4.6 DNN.

One file, CleanRL style: the settings are the dataclass below (every field is a flag), seeding
happens in one place (`seed_all`), the run folder gets TensorBoard events, `losses.csv`
(train and test berHu loss per epoch), `fcrn.pt`, `metrics.json` and the loss plot (the
paper's Fig. 9). `--export NAME` then writes models/NAME.onnx, its card and parity reference.

  .venv/bin/python tools/train_fcrn.py [--epochs 12] [--export fcrn_depth]

The network: a ResNet-style encoder (stride-2 residual blocks to 1/16 of the input) and
FCRN's up-projection decoder blocks (unpooling, then a conv and a 3x3 conv, plus a projection
of the shortcut) back to a quarter of the input resolution (FCRN stops at about half); the C++
runtime resizes to the camera's resolution. Small, so that it trains here on two CPU cores
and runs well inside the 0.2 s control period on one. Departures from the original, each
for that budget: 3x3 instead of 5x5 convs after unpooling (the 5x5s were 80% of the
multiply-adds); the encoder's features of the same scale added after each up-projection
(skip connections), which a network this small needs; unpooling by nearest-neighbour
upsampling (an ONNX Resize that OpenCV 4.6 loads) rather than zero-filling.
Trained with the berHu loss (c = 0.2 max |error| of the batch), as FCRN is.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
import random
import sys
import time
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

_BUILD = os.environ.get("ACTIVESLAM_BUILD_DIR",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build"))
sys.path.insert(0, os.path.join(_BUILD, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import activeslam_py  # noqa: E402

TRAIN_SEED_STRIDE = 10**9  # world seeds of run `seed` are seed * stride + k
TEST_SEED_BASE = 2**62     # held-out worlds: the same range the policy test set uses
OPSET = 13
CARD_FORMAT = "activeslam-depth-1"
# FCRN's published NYU Depth v2 figures (Laina et al. 2016, Table 2), for the comparison.
NYU_FCRN = dict(rel=0.127, rms=0.573, delta1=0.811, delta2=0.953, delta3=0.988)


@dataclass
class Settings:
    seed: int = 1
    train_frames: int = 12_000     # rendered frames to train on
    test_frames: int = 1_000       # frames from held-out worlds
    every: int = 4                 # a frame every this many steps of a random drive
    epochs: int = 5
    batch_size: int = 32
    learning_rate: float = 2e-3
    weight_decay: float = 1e-4
    width: int = 16                # channels of the first stage; later stages x2, x4, x6
    torch_threads: int = 1
    out: str = "runs/fcrn_s1"
    export: str = ""               # write models/<export>.onnx and its card after training
    models_dir: str = "models"
    built_by: str = ""             # the command that built the network, for the card (with the commit)
    progress: bool = True


def parse_settings(argv=None) -> Settings:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    for f in dataclasses.fields(Settings):
        flag = "--" + f.name.replace("_", "-")
        if isinstance(f.default, bool):
            p.add_argument(flag, action=argparse.BooleanOptionalAction, default=f.default)
        else:
            p.add_argument(flag, type=type(f.default), default=f.default)
    return Settings(**vars(p.parse_args(argv)))


def seed_all(seed: int) -> np.random.Generator:
    random.seed(seed)
    torch.manual_seed(seed)
    return np.random.default_rng(seed)


def conv_bn(cin: int, cout: int, k: int, stride: int = 1) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(cin, cout, k, stride, k // 2, bias=False), nn.BatchNorm2d(cout))


class ResBlock(nn.Module):
    """ResNet basic block, stride 2, with a 1x1 projection shortcut."""

    def __init__(self, cin: int, cout: int):
        super().__init__()
        self.a = conv_bn(cin, cout, 3, 2)
        self.b = conv_bn(cout, cout, 3)
        self.short = conv_bn(cin, cout, 1, 2)

    def forward(self, x):
        return F.relu(self.b(F.relu(self.a(x))) + self.short(x))


class UpProjection(nn.Module):
    """FCRN's up-projection: unpool x2, conv, ReLU, 3x3 conv, plus a projection shortcut
    (FCRN's convs after unpooling are 5x5; `k`)."""

    def __init__(self, cin: int, cout: int, k: int = 3):
        super().__init__()
        self.a = conv_bn(cin, cout, k)
        self.b = conv_bn(cout, cout, 3)
        self.short = conv_bn(cin, cout, k)

    def forward(self, x):
        x = F.interpolate(x, scale_factor=2.0, mode="nearest")
        return F.relu(self.b(F.relu(self.a(x))) + self.short(x))


class FCRN(nn.Module):
    def __init__(self, width: int = 16):
        super().__init__()
        w = width
        self.stem = nn.Sequential(conv_bn(3, w, 3, 2), nn.ReLU())  # 1/2
        self.e1, self.e2, self.e3 = ResBlock(w, 2 * w), ResBlock(2 * w, 4 * w), ResBlock(4 * w, 6 * w)
        self.mid = nn.Sequential(conv_bn(6 * w, 4 * w, 1), nn.ReLU())  # 1/16
        self.u1, self.u2 = UpProjection(4 * w, 4 * w), UpProjection(4 * w, 2 * w)
        self.head = nn.Conv2d(2 * w, 1, 3, 1, 1)

    def forward(self, rgb):  # rgb: [N, 3, H, W] in [0, 1]
        s = self.stem(rgb)     # 1/2
        x1 = self.e1(s)        # 1/4
        x2 = self.e2(x1)       # 1/8
        x3 = self.e3(x2)       # 1/16
        y = self.u1(self.mid(x3)) + x2
        y = self.u2(y) + x1
        return self.head(y)    # [N, 1, H/4, W/4], metres


def berhu(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    err = (pred - target).abs()
    c = (0.2 * err.max()).clamp(min=1e-6).detach()
    return torch.where(err <= c, err, (err * err + c * c) / (2 * c)).mean()


def quarter(depth: torch.Tensor) -> torch.Tensor:
    """Targets at the network's output resolution (4x4 means)."""
    return F.avg_pool2d(depth, 4)


def to_input(rgb_u8: np.ndarray) -> torch.Tensor:
    """[N, H, W, 3] uint8 -> [N, 3, H, W] float in [0, 1]: the C++ runtime does the same."""
    return torch.from_numpy(rgb_u8).permute(0, 3, 1, 2).float().div_(255.0)


def full_resolution(pred_half: torch.Tensor, h: int, w: int) -> torch.Tensor:
    """Bilinear up to the camera's size, as the C++ runtime (cv::resize INTER_LINEAR) does."""
    return F.interpolate(pred_half, size=(h, w), mode="bilinear", align_corners=False)


def depth_metrics(pred: np.ndarray, true: np.ndarray) -> dict:
    """The standard monocular-depth metrics (Eigen et al. 2014) over every pixel."""
    p = np.clip(pred, 0.05, None).astype(np.float64).ravel()
    t = true.astype(np.float64).ravel()
    ratio = np.maximum(p / t, t / p)
    return dict(rel=float(np.mean(np.abs(p - t) / t)), rms=float(np.sqrt(np.mean((p - t) ** 2))),
                log10=float(np.mean(np.abs(np.log10(p) - np.log10(t)))),
                delta1=float(np.mean(ratio < 1.25)), delta2=float(np.mean(ratio < 1.25 ** 2)),
                delta3=float(np.mean(ratio < 1.25 ** 3)))


def predict(net: nn.Module, rgb: np.ndarray, batch: int = 64) -> np.ndarray:
    net.eval()
    out = []
    with torch.no_grad():
        for i in range(0, len(rgb), batch):
            x = to_input(rgb[i:i + batch])
            out.append(full_resolution(net(x), x.shape[2], x.shape[3])[:, 0].numpy())
    return np.concatenate(out)


def evaluate_loss(net: nn.Module, rgb: np.ndarray, depth: np.ndarray, batch: int = 64) -> float:
    net.eval()
    total = 0.0
    with torch.no_grad():
        for i in range(0, len(rgb), batch):
            t = quarter(torch.from_numpy(depth[i:i + batch]).unsqueeze(1))
            total += berhu(net(to_input(rgb[i:i + batch])), t).item() * len(t)
    return total / len(rgb)


def train(s: Settings) -> nn.Module:
    torch.set_num_threads(s.torch_threads)
    rng = seed_all(s.seed)
    os.makedirs(s.out, exist_ok=True)
    with open(os.path.join(s.out, "settings.json"), "w") as f:
        json.dump(dataclasses.asdict(s), f, indent=1)
    t0 = time.time()
    rgb, depth = activeslam_py.render_frames(s.train_frames, s.seed * TRAIN_SEED_STRIDE, every=s.every)
    rgb_test, depth_test = activeslam_py.render_frames(s.test_frames, TEST_SEED_BASE, every=s.every)
    print(f"rendered {len(rgb)} training and {len(rgb_test)} test frames in {time.time() - t0:.1f} s")

    net = FCRN(s.width)
    opt = torch.optim.AdamW(net.parameters(), lr=s.learning_rate, weight_decay=s.weight_decay)
    steps_per_epoch = len(rgb) // s.batch_size
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, s.learning_rate, total_steps=s.epochs * steps_per_epoch)
    from torch.utils.tensorboard import SummaryWriter
    from tqdm import tqdm
    tb = SummaryWriter(os.path.join(s.out, "tb"))
    log = open(os.path.join(s.out, "losses.csv"), "w", newline="")
    w = csv.writer(log)
    w.writerow(["epoch", "step", "train_loss", "test_loss", "wall_s"])
    bar = tqdm(total=s.epochs * steps_per_epoch, disable=not s.progress, unit="batch", smoothing=0.05)
    step = 0
    for epoch in range(1, s.epochs + 1):
        net.train()
        order = rng.permutation(len(rgb))
        running = 0.0
        for b in range(steps_per_epoch):
            idx = np.sort(order[b * s.batch_size:(b + 1) * s.batch_size])
            x = to_input(rgb[idx])
            if rng.random() < 0.5:  # mirror: the world has no handedness
                x = x.flip(3)
                t = torch.from_numpy(depth[idx][:, :, ::-1].copy())
            else:
                t = torch.from_numpy(depth[idx])
            loss = berhu(net(x), quarter(t.unsqueeze(1)))
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            step += 1
            running += loss.item()
            if step % 50 == 0:
                tb.add_scalar("loss/train_batch", loss.item(), step)
            bar.update(1)
            bar.set_postfix(epoch=epoch, loss=f"{loss.item():.3f}")
        test = evaluate_loss(net, rgb_test, depth_test)
        train_loss = running / steps_per_epoch
        w.writerow([epoch, step, f"{train_loss:.5f}", f"{test:.5f}", f"{time.time() - t0:.1f}"])
        log.flush()
        tb.add_scalar("loss/train", train_loss, epoch)
        tb.add_scalar("loss/test", test, epoch)
        tqdm.write(f"epoch {epoch}: train berHu {train_loss:.4f}, test {test:.4f}")
    bar.close()
    log.close()
    wall = time.time() - t0
    metrics = depth_metrics(predict(net, rgb_test), depth_test)
    metrics.update(frames=len(rgb_test), world_seed_base=TEST_SEED_BASE)
    print("held-out depth metrics: " + ", ".join(f"{k} {v:.3f}" for k, v in metrics.items() if isinstance(v, float)))
    torch.save(dict(model=net.state_dict(), settings=dataclasses.asdict(s), metrics=metrics, wall_time_s=wall,
                    steps=step), os.path.join(s.out, "fcrn.pt"))
    with open(os.path.join(s.out, "metrics.json"), "w") as f:
        json.dump(dict(metrics=metrics, nyu_fcrn=NYU_FCRN, wall_time_s=wall), f, indent=1)
    plot_losses(os.path.join(s.out, "losses.csv"), os.path.join(s.out, "fcrn_loss.png"))
    return net


def plot_losses(csv_path: str, png_path: str) -> None:
    """Train and test berHu loss per epoch: the paper's Fig. 9."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = list(csv.DictReader(open(csv_path)))
    e = [int(r["epoch"]) for r in rows]
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(e, [float(r["train_loss"]) for r in rows], "o-", label="train")
    ax.plot(e, [float(r["test_loss"]) for r in rows], "s-", label="test (held-out worlds)")
    ax.set_xlabel("epoch")
    ax.set_ylabel("berHu loss (m)")
    ax.set_title("FCRN depth prediction: loss")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    plt.close(fig)


def export(net: nn.Module, s: Settings, name: str, checkpoint: dict) -> None:
    """ONNX for OpenCV 4.6 (opset 13, TorchScript exporter), the card, and a parity reference:
    one rendered frame as PNG-free raw bytes plus PyTorch's output, for a test without torch."""
    net.eval()
    cam = activeslam_py.camera
    h, w = cam["height_px"], cam["width_px"]
    onnx_path = os.path.join(s.models_dir, name + ".onnx")
    torch.onnx.export(net, torch.zeros(1, 3, h, w), onnx_path, opset_version=OPSET, dynamo=False,
                      input_names=["rgb"], output_names=["depth"], do_constant_folding=True)
    rgb, _ = activeslam_py.render_frames(1, TEST_SEED_BASE + 12345, every=1)
    with torch.no_grad():
        out = net(to_input(rgb))[0, 0].numpy().astype(np.float32)
    ref = os.path.join(s.models_dir, name + ".reference.bin")
    with open(ref, "wb") as f:
        f.write(rgb[0].tobytes())   # H x W x 3 uint8
        f.write(out.tobytes())      # H/4 x W/4 float32, little endian
    from export_onnx import fnv1a64, provenance_lines  # the policy's export: one hash, one stamp
    data = open(onnx_path, "rb").read()
    m = checkpoint["metrics"]
    st = checkpoint["settings"]
    lines = [
        f"# Model card of {name}: what the depth network expects and how it was made.",
        "# Read by the C++ loader (src/sensors/depth_net.cpp), which checks it against the network.",
        f"format: {CARD_FORMAT}",
        f"name: {name}",
        f"onnx: {name}.onnx",
        f'onnx_fnv1a64: "0x{fnv1a64(data):016x}"',
        f"reference: {name}.reference.bin",
        "input:",
        f"  shape: [1, 3, {h}, {w}]",
        '  layout: "NCHW, R G B, value / 255 (0..1), row 0 at the top"',
        "output:",
        f"  shape: [1, 1, {h // 4}, {w // 4}]",
        '  layout: "z-depth in m at a quarter of the resolution; the runtime resizes it bilinearly to the input size"',
        "camera:",
        f"  width_px: {w}",
        f"  height_px: {h}",
        f"  fx_px: {cam['fx_px']}",
        f"  mount_height_m: {cam['mount_height_m']}",
        f"  max_depth_m: {cam['max_depth_m']}",
        "training:",
        f"  frames: {st['train_frames']}",
        f"  epochs: {st['epochs']}",
        f"  batches: {checkpoint['steps']}",
        f"  seed: {st['seed']}",
        f"  wall_time_s: {checkpoint['wall_time_s']:.0f}",
        '  loss: "berHu, c = 0.2 max |error| of the batch"',
        f"  settings: {json.dumps(json.dumps(st))}",
        f'  torch: "{torch.__version__}"',
        *(provenance_lines(s.built_by, s.models_dir) if s.built_by else []),
        "export:",
        f"  opset: {OPSET}",
        '  exporter: "torch.onnx.export, dynamo=False"',
        "evaluation:  # held-out rendered worlds, full resolution, every pixel",
        f"  frames: {m['frames']}",
        f"  world_seed_base: {m['world_seed_base']}",
        f"  rel: {m['rel']:.4f}",
        f"  rms_m: {m['rms']:.4f}",
        f"  log10: {m['log10']:.4f}",
        f"  delta_1_25: {m['delta1']:.4f}",
        f"  delta_1_25_2: {m['delta2']:.4f}",
        f"  delta_1_25_3: {m['delta3']:.4f}",
        f"  nyu_fcrn: \"rel {NYU_FCRN['rel']}, rms {NYU_FCRN['rms']} m, delta1 {NYU_FCRN['delta1']}"
        f" (Laina et al. 2016 on NYU Depth v2)\"",
    ]
    with open(os.path.join(s.models_dir, name + ".yaml"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {onnx_path}, its card and {ref}")


def main(argv=None):
    s = parse_settings(argv)
    ck_path = os.path.join(s.out, "fcrn.pt")
    if s.export and os.path.exists(ck_path) and s.epochs == 0:
        ck = torch.load(ck_path, weights_only=False)
        net = FCRN(ck["settings"]["width"])
        net.load_state_dict(ck["model"])
    else:
        net = train(s)
        ck = torch.load(ck_path, weights_only=False)
    if s.export:
        export(net, s, s.export, ck)


if __name__ == "__main__":
    main()
