"""Trains rvt2mini on the atomic datasets.

  PYTHONPATH=scripts/python python3 -m rvt2mini.train --data out/trainset/atomic --out CKPT_DIR
      [--steps N] [--minutes M] [--batch B] [--seed S] [--threads T]

Writes CKPT_DIR/last.pt every --save-every steps and at the end (atomically), CKPT_DIR/loss.png
(the loss curve) and CKPT_DIR/train_log.csv. A re-run with the same CKPT_DIR resumes from
last.pt (the model, the optimiser, the step and the loss history; every batch is drawn from a
generator seeded by (seed, step), so a resumed run draws the batches of an uninterrupted one).
"""

import argparse
import math
import os
import sys
import time

import numpy as np
import torch

from . import cache, core
from .data import DatasetError, camera_names, read_folder, workspace_of
from .geometry import farthest_from_perpendicular_axis, farthest_from_vertical_axis
from .language import Vocabulary
from .model import ModelConfig, RVT2Mini
from .runtime import set_threads


def progress(step: int, total: int, loss: float, start: float, first: int) -> None:
    done = (step - first) / max(total - first, 1)
    width = 30
    bar = "#" * int(done * width) + "-" * (width - int(done * width))
    rate = (time.time() - start) / max(step - first, 1)
    eta = rate * (total - step)
    sys.stderr.write(f"\rrvt2mini train [{bar}] {step}/{total} loss {loss:7.3f} "
                     f"{rate:5.2f} s/step eta {eta / 60:5.1f} min ")
    sys.stderr.flush()


def plot(history, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    steps = np.array([h[0] for h in history])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    keys = ["total", "trans", "goal_trans", "rot", "goal_rot", "grip", "ignore"]
    for k in keys:
        values = np.array([h[1][k] for h in history])
        if len(values) >= 20:  # running mean over 20 steps
            values = np.convolve(values, np.ones(20) / 20, mode="valid")
            x = steps[19:]
        else:
            x = steps
        ax.plot(x, values, label=k, linewidth=2 if k == "total" else 1)
    ax.set_xlabel("step")
    ax.set_ylabel("loss (cross entropy)")
    ax.set_yscale("log")
    ax.set_title("rvt2mini training loss (running mean of 20 steps)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)


def lr_at(step: int, total: int, base: float) -> float:
    warmup = max(1, min(100, total // 20))
    if step < warmup:
        return base * (step + 1) / warmup
    return base * 0.5 * (1 + math.cos(math.pi * min(1.0, (step - warmup) / max(total - warmup, 1))))


def parse(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[1].strip(),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True, help="folder of the atomic datasets (<task>.hdf5)")
    p.add_argument("--out", required=True, help="checkpoint folder (resumed when it has last.pt)")
    p.add_argument("--steps", type=int, default=3000, help="optimiser steps in total")
    p.add_argument("--stop-at", type=int, default=0,
                   help="stop (and save) after this step, as an interruption would (0: --steps)")
    p.add_argument("--minutes", type=float, default=0.0,
                   help="stop (and save) after this many minutes of this run (0: no limit)")
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--lr", type=float, default=5e-4)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    p.add_argument("--save-every", type=int, default=200)
    p.add_argument("--max-demos", type=int, default=0, help="demos per dataset file (0: all)")
    p.add_argument("--cache", default="",
                   help="folder of the samples' cache (rvt2mini/cache.py), built on first use")
    p.add_argument("--resolution", type=int, default=96, help="virtual view size, pixels")
    p.add_argument("--patch", type=int, default=12, help="patch side, pixels (divides the views)")
    p.add_argument("--dim", type=int, default=128, help="transformer width")
    p.add_argument("--view-layers", type=int, default=2, help="within-view attention layers")
    p.add_argument("--joint-layers", type=int, default=2, help="joint attention layers")
    p.add_argument("--rot-frame", choices=("auto", "tcp"), default="auto",
                   help="Euler angles of the TCP frame turned so that no training orientation is "
                        "near their singularity (auto), or of the plain TCP frame (tcp)")
    p.add_argument("--half-turn", choices=("auto", "off"), default="auto",
                   help="train on one orientation of each half-turn pair about the approach axis "
                        "(auto; the server answers the one nearer the current TCP) or as "
                        "demonstrated (off)")
    p.add_argument("--no-augment", action="store_true", help="no SE(3) augmentation")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p.parse_args(argv)


def train(args) -> dict:
    set_threads(args.threads)
    torch.manual_seed(args.seed)
    os.makedirs(args.out, exist_ok=True)
    ckpt = os.path.join(args.out, "last.pt")
    log = lambda m: print(m, file=sys.stderr)  # noqa: E731
    if args.cache:
        samples = cache.load_or_build(args.data, args.cache, args.seed, args.max_demos, log=log)
    else:
        samples = read_folder(args.data, seed=args.seed, max_demos=args.max_demos, log=log)
    if os.path.exists(ckpt):
        model, ctx, state = core.load_checkpoint(ckpt)
        for field in ("step", "optimizer", "history", "args"):
            if field not in state:
                raise core.CheckpointError(f"{ckpt}: field '{field}': missing (not a training "
                                           "checkpoint; remove it or pick another --out)")
        step, history = int(state["step"]), list(state["history"])
        previous_seconds = float(state.get("train_seconds", 0.0))
        print(f"rvt2mini: resuming {ckpt} at step {step}", file=sys.stderr)
    else:
        if isinstance(samples, cache.CachedSamples):  # without loading every point cloud
            vocab = Vocabulary.build(samples.instructions)
            poses = np.concatenate([samples.scalars["target"][:, :7], samples.scalars["goal"]])
        else:
            vocab = Vocabulary.build(s.instruction for s in samples)
            poses = np.concatenate([np.stack([s.target[:7] for s in samples]),
                                    np.stack([s.goal for s in samples])])
        centre, half = workspace_of(poses[:, :3])
        rot_axis = (1.0, 0.0, 0.0)
        if args.rot_frame == "auto":
            rot_axis = tuple(float(v) for v in farthest_from_vertical_axis(poses[:, 3:7]))
        half_axis = ()
        if args.half_turn == "auto":
            half_axis = tuple(float(v) for v in
                              farthest_from_perpendicular_axis(poses[:, 3:7]))
        if args.resolution % args.patch:
            raise ValueError(f"--resolution {args.resolution} is not a multiple of --patch "
                             f"{args.patch}")
        cfg = ModelConfig(vocab_size=len(vocab), resolution=args.resolution, patch=args.patch,
                          dim=args.dim, view_layers=args.view_layers,
                          joint_layers=args.joint_layers, rot_axis=rot_axis,
                          half_turn_axis=half_axis)
        ctx = core.Context(vocab, centre, half, cfg)
        model = RVT2Mini(cfg)
        state, step, history, previous_seconds = None, 0, [], 0.0
    model.train()
    # The heat-map prior is a table of logits, not a weight on features: Adam moves it by about
    # the learning rate per step, so it gets 30 x the rate to reach a few nats in a short budget.
    prior = [p for n, p in model.named_parameters() if n == "heat_prior"]
    rest = [p for n, p in model.named_parameters() if n != "heat_prior"]
    opt = torch.optim.AdamW([{"params": rest, "lr_scale": 1.0},
                             {"params": prior, "lr_scale": 30.0, "weight_decay": 0.0}],
                            lr=args.lr, weight_decay=1e-4)
    if state is not None:
        opt.load_state_dict(state["optimizer"])
    params = sum(p.numel() for p in model.parameters())
    print(f"rvt2mini: {len(samples)} samples, vocabulary {len(ctx.vocab)} words, workspace "
          f"centre {np.round(ctx.centre, 3).tolist()} half side {ctx.half:.3f} m, "
          f"{params / 1e6:.2f} M parameters, Euler frame axis "
          f"{np.round(ctx.cfg.rot_axis, 3).tolist()}", file=sys.stderr)

    def save():
        core.save_checkpoint(ckpt, model, ctx, {
            "step": step, "optimizer": opt.state_dict(), "history": history,
            "args": vars(args), "num_samples": len(samples),
            "camera_names": camera_names(args.data),
            "train_seconds": previous_seconds + time.time() - start})
        plot(history, os.path.join(args.out, "loss.png"))
        with open(os.path.join(args.out, "train_log.csv"), "w") as f:
            keys = list(history[0][1]) if history else []
            f.write("step," + ",".join(keys) + "\n")
            for s, h in history:
                f.write(f"{s}," + ",".join(f"{h[k]:.5f}" for k in keys) + "\n")

    start, first, cpu_start = time.time(), step, time.process_time()
    shown = 0.0
    stop = min(args.stop_at or args.steps, args.steps)
    while step < stop:
        if args.minutes and time.time() - start > args.minutes * 60:
            print(f"\nrvt2mini: --minutes {args.minutes} reached at step {step}", file=sys.stderr)
            break
        rng = np.random.default_rng([args.seed, step])
        idx = rng.choice(len(samples), size=min(args.batch, len(samples)), replace=False)
        batch = core.make_batch(ctx, [samples[i] for i in idx], rng, not args.no_augment)
        for g in opt.param_groups:
            g["lr"] = lr_at(step, args.steps, args.lr) * g["lr_scale"]
        out = core.losses(model, batch)
        opt.zero_grad()
        out["total"].backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        opt.step()
        step += 1
        history.append((step, {k: float(v) for k, v in out.items()}))
        if not args.quiet and (time.time() - shown > 1.0 or step == args.steps):
            shown = time.time()
            progress(step, args.steps, history[-1][1]["total"], start, first)
        if step % args.save_every == 0:
            save()
    save()
    elapsed = time.time() - start
    cpu = time.process_time() - cpu_start
    recent = [h[1]["total"] for h in history[-50:]]
    summary = {"steps": step, "seconds": elapsed, "samples": len(samples),
               "total_seconds": previous_seconds + elapsed, "cpu_seconds": cpu,
               "final_loss": float(np.mean(recent)) if recent else float("nan"),
               "first_loss": history[0][1]["total"] if history else float("nan")}
    per_step = cpu / max(step - first, 1)
    print(f"\nrvt2mini: {step} steps ({step - first} in this run, {elapsed:.0f} s wall, "
          f"{per_step:.2f} s of CPU per step), loss "
          f"{summary['first_loss']:.3f} at step 1 -> {summary['final_loss']:.3f} (mean of the "
          f"last 50); checkpoint {ckpt}, curve {os.path.join(args.out, 'loss.png')}",
          file=sys.stderr)
    return summary


def main(argv=None) -> int:
    args = parse(argv)
    try:
        train(args)
    except (DatasetError, core.CheckpointError, ValueError) as e:
        print(f"rvt2mini.train: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
