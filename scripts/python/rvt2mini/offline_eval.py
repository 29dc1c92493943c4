"""Offline evaluation of an rvt2mini checkpoint on held-out demonstrations.

  PYTHONPATH=scripts/python python3 -m rvt2mini.offline_eval --checkpoint CKPT_DIR/last.pt \
      --data out/trainset/atomic [--first-demo N] [--demos 5] [--out report.md] [--csv report.csv]

For every sample of the held-out demonstrations (per dataset file, the successful demonstrations
from the `--first-demo`-th on; by default the first one training did not use, from the
checkpoint's `--max-demos`) the model predicts the next keyframe and the skill's goal from the
observation, without augmentation, exactly as the server does. Reported per task:

  trans_cm     distance of the predicted next keyframe position to the demonstration's (cm)
  contact_cm   the same over the keyframes that ignore collisions (grasps, pulls, pushes: the
               moves that must be precise; the others include the corners of planned paths)
  rot_deg      angle between the predicted and the true orientation (degrees)
  rot_sym_deg  the same, up to the parallel gripper's symmetry (a half turn about the TCP's
               approach axis z gives the same grasp; demonstrations use either)
  grip_acc     gripper open/closed right (fraction)
  ignore_acc   ignore-collisions flag right (fraction)
  goal_cm      goal position error (cm), goal_deg its orientation error, goal_sym_deg up to
               the gripper's symmetry
  within_3cm   fraction of next keyframes within 3 cm and 15 degrees
  const_cm     the error of always answering the task's mean next-keyframe position (a
               yardstick: a model that does not beat it has learned no scene dependence)
  floor_cm, floor_deg  the error of the decoding itself: the true target rendered as a perfect
               heat map and as its Euler bins, decoded again (the discretisation limit)

Much cheaper than a closed-loop evaluation, and it says where the model fails.
"""

import argparse
import csv
import os
import sys
from collections import OrderedDict
from typing import Dict, List, Sequence

import numpy as np
import torch

from . import core, geometry
from .data import DatasetError, Sample, read_folder
from .runtime import set_threads

COLUMNS = ("task", "samples", "trans_cm", "contact_cm", "rot_deg", "rot_sym_deg", "grip_acc",
           "ignore_acc", "goal_cm", "goal_deg", "goal_sym_deg", "within_3cm", "const_cm",
           "floor_cm", "floor_deg")


def rotation_error_deg(q1: np.ndarray, q2: np.ndarray) -> float:
    """The angle (degrees) of the rotation between two quaternions (x y z w; q and -q equal)."""
    a = np.asarray(q1, np.float64) / np.linalg.norm(q1)
    b = np.asarray(q2, np.float64) / np.linalg.norm(q2)
    return float(np.degrees(2 * np.arccos(np.clip(abs(float(a @ b)), 0.0, 1.0))))


HALF_TURN_Z = np.array([0.0, 0.0, 1.0, 0.0])  # x y z w


def symmetric_error_deg(q1: np.ndarray, q2: np.ndarray) -> float:
    """rotation_error_deg up to a half turn of q2 about its own z axis (the parallel gripper's
    symmetry: R(q2) Rz(pi) holds the same grasp)."""
    flipped = geometry.matrix_to_quat(geometry.quat_to_matrix(q2) @
                                      geometry.quat_to_matrix(HALF_TURN_Z))
    return min(rotation_error_deg(q1, q2), rotation_error_deg(q1, flipped))


def task_of(sample: Sample) -> str:
    return sample.source.split("/")[0].rsplit(".hdf5", 1)[0]


def floor_errors(ctx: core.Context, sample: Sample):
    """(cm, deg): decoding a perfect heat map of the target and its exact Euler bins."""
    pos = torch.tensor(sample.target[None, :3], dtype=torch.float32)
    uv, _ = core.world_to_pixels(pos, ctx.centre_t, ctx.half, ctx.cfg.resolution)  # (1, V, 2)
    heat = core.heat_targets(uv[None], ctx.cfg.resolution)[0, 0]                      # (V, R, R)
    decoded = core.decode_position(torch.log(heat.clamp_min(1e-30)), ctx)
    n = ctx.cfg.rot_bins
    q = geometry.bins_to_quat(geometry.quat_to_bins(sample.target[3:7], n, ctx.rot_frame), n,
                              ctx.rot_frame)
    return (float(np.linalg.norm(decoded - sample.target[:3]) * 100),
            rotation_error_deg(q, sample.target[3:7]))


def predict_all(model, ctx: core.Context, samples: Sequence[Sample], batch: int = 8) -> List[Dict]:
    out: List[Dict] = []
    for i in range(0, len(samples), batch):
        chunk = samples[i:i + batch]
        views, words, prop = core.inputs(ctx, [s.points for s in chunk], [s.colours for s in chunk],
                                         [s.instruction for s in chunk],
                                         [s.gripper_open for s in chunk],
                                         [s.keyframe_index for s in chunk])
        out.extend(core.predict(model, ctx, views, words, prop))
    return out


def metrics(ctx: core.Context, samples: Sequence[Sample], preds: Sequence[Dict]) -> List[Dict]:
    """One row per task (sorted) and an 'all' row (the mean over tasks)."""
    per_task: Dict[str, List[int]] = OrderedDict()
    for i, s in enumerate(samples):
        per_task.setdefault(task_of(s), []).append(i)
    rows = []
    for task in sorted(per_task):
        idx = per_task[task]
        t = np.array([np.linalg.norm(preds[i]["position"] - samples[i].target[:3]) * 100
                      for i in idx])
        r = np.array([rotation_error_deg(preds[i]["quaternion"], samples[i].target[3:7])
                      for i in idx])
        mean_target = np.mean([samples[i].target[:3] for i in idx], axis=0)
        floors = np.array([floor_errors(ctx, samples[i]) for i in idx])
        rows.append({
            "task": task, "samples": len(idx),
            "trans_cm": float(np.mean(t)),
            "contact_cm": float(np.mean([t[j] for j, i in enumerate(idx)
                                         if samples[i].ignore_collisions] or [np.nan])),
            "rot_deg": float(np.mean(r)),
            "rot_sym_deg": float(np.mean([symmetric_error_deg(preds[i]["quaternion"],
                                                              samples[i].target[3:7])
                                          for i in idx])),
            "grip_acc": float(np.mean([preds[i]["gripper_open"] == (samples[i].target[7] > 0.5)
                                       for i in idx])),
            "ignore_acc": float(np.mean([preds[i]["ignore_collisions"] ==
                                         samples[i].ignore_collisions for i in idx])),
            "goal_cm": float(np.mean([np.linalg.norm(preds[i]["goal_position"] -
                                                     samples[i].goal[:3]) * 100 for i in idx])),
            "goal_deg": float(np.mean([rotation_error_deg(preds[i]["goal_quaternion"],
                                                          samples[i].goal[3:7]) for i in idx])),
            "goal_sym_deg": float(np.mean([symmetric_error_deg(preds[i]["goal_quaternion"],
                                                               samples[i].goal[3:7])
                                           for i in idx])),
            "within_3cm": float(np.mean((t < 3.0) & (r < 15.0))),
            "const_cm": float(np.mean([np.linalg.norm(mean_target - samples[i].target[:3]) * 100
                                       for i in idx])),
            "floor_cm": float(floors[:, 0].mean()), "floor_deg": float(floors[:, 1].mean())})
    if rows:
        total = {"task": "all (mean over tasks)", "samples": sum(r["samples"] for r in rows)}
        for c in COLUMNS[2:]:
            total[c] = float(np.nanmean([r[c] for r in rows]))
        rows.append(total)
    return rows


def markdown(rows: List[Dict], title: str) -> str:
    lines = [f"# {title}", "", "| " + " | ".join(COLUMNS) + " |",
             "|" + "---|" * len(COLUMNS)]
    for r in rows:
        cells = [r["task"], str(r["samples"])]
        for c in COLUMNS[2:]:
            cells.append(f"{r[c]:.2f}" if c.endswith("acc") or c == "within_3cm" else
                         f"{r[c]:.1f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_atomic(path: str, text: str) -> None:
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def parse(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[1].strip(),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--checkpoint", required=True, help="checkpoint file (CKPT_DIR/last.pt)")
    p.add_argument("--data", required=True, help="folder of the atomic datasets (<task>.hdf5)")
    p.add_argument("--first-demo", type=int, default=-1,
                   help="first held-out successful demo per file (default: the checkpoint's "
                        "--max-demos, i.e. the first demo training did not read)")
    p.add_argument("--demos", type=int, default=5, help="held-out demos per file")
    p.add_argument("--out", default="", help="write the markdown table here")
    p.add_argument("--csv", default="", help="write the rows as CSV here")
    p.add_argument("--threads", type=int, default=1)
    return p.parse_args(argv)


def run(args) -> List[Dict]:
    set_threads(args.threads)
    model, ctx, state = core.load_checkpoint(args.checkpoint)
    first = args.first_demo
    if first < 0:
        trained = int((state.get("args") or {}).get("max_demos", 0))
        if trained == 0:
            raise ValueError(f"{args.checkpoint}: trained on every demo (--max-demos 0): no "
                             "held-out demo; pass --first-demo explicitly")
        first = trained
    samples = read_folder(args.data, seed=1, max_demos=args.demos, first_demo=first,
                          log=lambda m: None)
    preds = predict_all(model, ctx, samples)
    rows = metrics(ctx, samples, preds)
    title = (f"rvt2mini offline evaluation: {args.checkpoint} (step {state.get('step')}) on "
             f"held-out successful demos {first}.. (at most {args.demos} per file) of {args.data}")
    text = markdown(rows, title)
    text += (f"\nWritten by `python3 -m rvt2mini.offline_eval --checkpoint {args.checkpoint} "
             f"--data {args.data} --first-demo {first} --demos {args.demos}`.\n")
    print(text)
    if args.out:
        write_atomic(args.out, text)
    if args.csv:
        tmp = f"{args.csv}.{os.getpid()}.tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(COLUMNS))
            w.writeheader()
            for r in rows:
                w.writerow(r)
        os.replace(tmp, args.csv)
    return rows


def main(argv=None) -> int:
    args = parse(argv)
    try:
        run(args)
    except (DatasetError, core.CheckpointError, ValueError) as e:
        print(f"rvt2mini.offline_eval: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
