"""Training samples from the atomic datasets: keyframe observation -> next keyframe action.

For every successful demonstration and every image row r (frame 0 and the keyframes, with
`--images keyframes`) except the last keyframe: the fused point cloud of the four cameras (from
depth, intrinsics and extrinsics; docs/dataset.md), the gripper state, the number of keyframes
already reached, the next keyframe's action (per-frame actions: the first keyframe after the
frame) with its ignore-collisions flag, the skill's goal (its last keyframe) and the instruction.
Nothing else of the file is read: not the simulator states, not the geom masks.
"""

import os
from dataclasses import dataclass
from typing import List

import h5py
import numpy as np

from .geometry import depth_to_points

MAX_POINTS = 20000  # per sample, a random subset (the views are 96 x 96)


class DatasetError(ValueError):
    """A dataset file lacks a field or has a wrong one; the message names file and field."""


@dataclass
class Sample:
    points: np.ndarray      # (P, 3) float32 world
    colours: np.ndarray     # (P, 3) uint8
    gripper_open: float
    keyframe_index: int     # keyframes reached since the skill started
    target: np.ndarray      # (8,) next keyframe x y z qx qy qz qw gripper_open
    ignore_collisions: bool
    goal: np.ndarray        # (7,) the skill's last keyframe pose
    instruction: str
    source: str             # file/demo/row, for messages


def _get(group, path: str, file: str):
    if path not in group:
        raise DatasetError(f"{file}: {group.name.rstrip('/')}/{path}: missing (not a DeCoBench "
                           "atomic dataset with images? see docs/dataset.md)")
    return group[path]


def _attr(obj, name: str, file: str):
    if name not in obj.attrs:
        raise DatasetError(f"{file}: {obj.name} attribute '{name}': missing (see docs/dataset.md)")
    return obj.attrs[name]


def fuse_cameras(cams: List[dict]) -> (np.ndarray, np.ndarray):
    """The world points and colours of several cameras, each a dict with rgb, depth (metres),
    intrinsics, extrinsics, near, far."""
    pts, cols = [], []
    for c in cams:
        p, idx = depth_to_points(c["depth"], c["intrinsics"], c["extrinsics"], c["near"], c["far"])
        pts.append(p)
        cols.append(c["rgb"].reshape(-1, 3)[idx])
    return np.concatenate(pts).astype(np.float32), np.concatenate(cols).astype(np.uint8)


def subsample(points, colours, rng: np.random.Generator, limit: int = MAX_POINTS):
    if len(points) <= limit:
        return points, colours
    keep = np.sort(rng.choice(len(points), limit, replace=False))
    return points[keep], colours[keep]


def read_file(path: str, rng: np.random.Generator, max_demos: int = 0,
              first_demo: int = 0) -> List[Sample]:
    """The samples of one atomic dataset file: of its successful demonstrations (in demo order)
    the ones from the `first_demo`-th on, at most `max_demos` of them (0: all)."""
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise DatasetError(f"{path}: not a readable HDF5 file ({e})") from None
    samples = []
    with f:
        version = int(_attr(f, "format_version", path))
        names = [str(n) for n in _attr(f, "camera_names", path)]
        cams = {}
        for n in names:
            g = _get(f, f"cameras/{n}", path)
            cams[n] = {k: np.asarray(_attr(g, k, path), np.float64)
                       for k in ("intrinsics", "near", "far")}
        data = _get(f, "data", path)
        demos = sorted(int(k[5:]) for k in data if k.startswith("demo_") and k[5:].isdigit())
        used, skipped = 0, 0
        for i in demos:
            d = data[f"demo_{i}"]
            if not bool(_attr(d, "success", path)):
                continue
            if skipped < first_demo:
                skipped += 1
                continue
            if max_demos and used >= max_demos:
                break
            used += 1
            instruction = str(_attr(d, "instruction", path))
            frames = _get(d, "keyframes/frame_index", path)[()]
            actions = _get(d, "keyframes/action", path)[()]
            ignore = _get(d, "keyframes/ignore_collisions", path)[()]
            if len(frames) == 0:
                continue
            if actions.shape != (len(frames), 8):
                raise DatasetError(f"{path}: {d.name}/keyframes/action: shape {actions.shape}, "
                                   f"expected ({len(frames)}, 8)")
            rows = _get(d, "obs/image_frame_index", path)[()]
            grip = _get(d, "obs/gripper_open", path)[()]
            goal = actions[-1, :7].astype(np.float64)
            for r, frame in enumerate(rows):
                nxt = np.nonzero(frames > frame)[0]
                if len(nxt) == 0:
                    continue
                k = int(nxt[0])
                views = []
                for n in names:
                    depth_ds = _get(d, f"obs/{n}_depth", path)
                    raw = depth_ds[r]
                    if version == 1:
                        depth = raw.astype(np.float32)
                    else:
                        depth = raw.astype(np.float32) * np.float32(_attr(depth_ds, "scale", path))
                        depth[raw == 0] = np.float32(cams[n]["far"])
                    views.append({"rgb": _get(d, f"obs/{n}_rgb", path)[r], "depth": depth,
                                  "intrinsics": cams[n]["intrinsics"],
                                  "extrinsics": _get(d, f"obs/{n}_extrinsics", path)[r],
                                  "near": float(cams[n]["near"]), "far": float(cams[n]["far"])})
                pts, cols = fuse_cameras(views)
                pts, cols = subsample(pts, cols, rng)
                samples.append(Sample(pts, cols, float(grip[frame]), int(np.sum(frames <= frame)),
                                      actions[k].astype(np.float64), bool(ignore[k]), goal,
                                      instruction, f"{os.path.basename(path)}/demo_{i}/row{r}"))
    return samples


def dataset_files(folder: str) -> List[str]:
    """The <task>.hdf5 files directly in `folder`, sorted by name (DatasetError if none)."""
    if not os.path.isdir(folder):
        raise DatasetError(f"{folder}: no such folder (--data wants the atomic datasets' folder)")
    names = sorted(n for n in os.listdir(folder) if n.endswith(".hdf5"))
    if not names:
        raise DatasetError(f"{folder}: no *.hdf5 dataset in it")
    return names


def read_folder(folder: str, seed: int = 0, max_demos: int = 0, log=print,
                first_demo: int = 0) -> List[Sample]:
    """The samples of every <task>.hdf5 directly in `folder` (sorted by name); per file the
    successful demonstrations from the `first_demo`-th on, at most `max_demos` (0: all)."""
    names = dataset_files(folder)
    rng = np.random.default_rng(seed)
    samples: List[Sample] = []
    for n in names:
        got = read_file(os.path.join(folder, n), rng, max_demos, first_demo)
        log(f"rvt2mini: {n}: {len(got)} samples")
        samples.extend(got)
    if not samples:
        raise DatasetError(f"{folder}: no successful demonstration with keyframes and images")
    return samples


def workspace(samples: List[Sample], margin: float = 0.12):
    """The cube the views cover: around every target and goal position, plus `margin`."""
    return workspace_of(np.concatenate([np.stack([s.target[:3] for s in samples]),
                                        np.stack([s.goal[:3] for s in samples])]), margin)


def workspace_of(pos: np.ndarray, margin: float = 0.12):
    """The cube around positions (N, 3), plus `margin`: (centre, half side)."""
    lo, hi = pos.min(0) - margin, pos.max(0) + margin
    centre = (lo + hi) / 2
    half = float((hi - lo).max() / 2)
    return centre, half


def camera_names(folder: str) -> List[str]:
    """The cameras of the first dataset of `folder` (every file of a training set has the same)."""
    names = sorted(n for n in os.listdir(folder) if n.endswith(".hdf5"))
    with h5py.File(os.path.join(folder, names[0]), "r") as f:
        return [str(n) for n in _attr(f, "camera_names", os.path.join(folder, names[0]))]
