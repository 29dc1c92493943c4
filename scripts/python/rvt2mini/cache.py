"""A compact on-disk cache of the training samples, so training steps do no HDF5 decoding.

Reading a sample from the atomic datasets (gzip-decoding four cameras' depth and RGB,
back-projecting and fusing them, subsampling) costs ~16 ms of CPU; a training run draws each
sample many times. The cache holds exactly what `data.read_folder` returns (the same fixed-seed
subsets of points), once:

  CACHE_DIR/meta.json         version, the key (dataset files with size and mtime, seed,
                              max_demos, first_demo, points per sample), the instructions
  CACHE_DIR/points.npy        (total points, 3) float16 world metres (~1 mm steps below 2 m,
                              2 mm below 4 m: the views' pixels are ~14 mm)
  CACHE_DIR/colours.npy       (total points, 3) uint8
  CACHE_DIR/offsets.npy       (samples + 1,) int64: sample i is points[offsets[i]:offsets[i+1]]
  CACHE_DIR/scalars.npz       gripper_open, keyframe_index, target (8), ignore_collisions,
                              goal (7), instruction id, source

It is written to a temporary folder and renamed; a cache whose key does not match the request
(other files, other demos, other seed) is rebuilt, never silently used.
"""

import json
import os
import shutil
from typing import Callable, Dict, List, Sequence

import numpy as np

from .data import MAX_POINTS, DatasetError, Sample, dataset_files, read_file

CACHE_VERSION = 1


def cache_key(folder: str, seed: int, max_demos: int, first_demo: int = 0) -> Dict:
    """What the cached samples depend on."""
    files = []
    for name in dataset_files(folder):
        st = os.stat(os.path.join(folder, name))
        files.append([name, st.st_size, st.st_mtime_ns])
    return {"version": CACHE_VERSION, "folder": os.path.abspath(folder), "files": files,
            "seed": seed, "max_demos": max_demos, "first_demo": first_demo,
            "max_points": MAX_POINTS}


class CachedSamples(Sequence):
    """The samples of a cache, as `Sample`s (points memory-mapped, converted on access)."""

    def __init__(self, folder: str):
        with open(os.path.join(folder, "meta.json")) as f:
            self.meta = json.load(f)
        self.points = np.load(os.path.join(folder, "points.npy"), mmap_mode="r")
        self.colours = np.load(os.path.join(folder, "colours.npy"), mmap_mode="r")
        self.offsets = np.load(os.path.join(folder, "offsets.npy"))
        with np.load(os.path.join(folder, "scalars.npz")) as z:
            self.scalars = {k: z[k] for k in z.files}
        self.instructions: List[str] = list(self.meta["instructions"])

    def __len__(self) -> int:
        return len(self.offsets) - 1

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(i)
        a, b = int(self.offsets[i]), int(self.offsets[i + 1])
        s = self.scalars
        return Sample(np.asarray(self.points[a:b], np.float32), np.array(self.colours[a:b]),
                      float(s["gripper_open"][i]), int(s["keyframe_index"][i]),
                      s["target"][i].astype(np.float64), bool(s["ignore_collisions"][i]),
                      s["goal"][i].astype(np.float64),
                      self.instructions[int(s["instruction"][i])], str(s["source"][i]))


def build(folder: str, out: str, seed: int = 0, max_demos: int = 0, first_demo: int = 0,
          log: Callable[[str], None] = print) -> None:
    """Reads the datasets of `folder` as `read_folder` does and writes the cache to `out`."""
    key = cache_key(folder, seed, max_demos, first_demo)
    tmp = f"{out.rstrip('/')}.{os.getpid()}.tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    rng = np.random.default_rng(seed)
    pts, cols, offsets = [], [], [0]
    scal = {k: [] for k in ("gripper_open", "keyframe_index", "target", "ignore_collisions",
                            "goal", "instruction", "source")}
    instructions: Dict[str, int] = {}
    try:
        for name in dataset_files(folder):
            got = read_file(os.path.join(folder, name), rng, max_demos, first_demo)
            for s in got:
                pts.append(s.points.astype(np.float16))
                cols.append(s.colours)
                offsets.append(offsets[-1] + len(s.points))
                scal["gripper_open"].append(s.gripper_open)
                scal["keyframe_index"].append(s.keyframe_index)
                scal["target"].append(s.target)
                scal["ignore_collisions"].append(s.ignore_collisions)
                scal["goal"].append(s.goal)
                scal["instruction"].append(instructions.setdefault(s.instruction,
                                                                   len(instructions)))
                scal["source"].append(s.source)
            log(f"rvt2mini cache: {name}: {len(got)} samples")
        if len(offsets) == 1:
            raise DatasetError(f"{folder}: no successful demonstration with keyframes and images")
        np.save(os.path.join(tmp, "points.npy"), np.concatenate(pts))
        np.save(os.path.join(tmp, "colours.npy"), np.concatenate(cols))
        np.save(os.path.join(tmp, "offsets.npy"), np.asarray(offsets, np.int64))
        np.savez(os.path.join(tmp, "scalars.npz"),
                 gripper_open=np.asarray(scal["gripper_open"], np.float32),
                 keyframe_index=np.asarray(scal["keyframe_index"], np.int32),
                 target=np.asarray(scal["target"], np.float64),
                 ignore_collisions=np.asarray(scal["ignore_collisions"], np.bool_),
                 goal=np.asarray(scal["goal"], np.float64),
                 instruction=np.asarray(scal["instruction"], np.int32),
                 source=np.asarray(scal["source"]))
        meta = dict(key=key, instructions=sorted(instructions, key=instructions.get),
                    samples=len(offsets) - 1)
        with open(os.path.join(tmp, "meta.json"), "w") as f:
            json.dump(meta, f, indent=1)
        shutil.rmtree(out, ignore_errors=True)
        os.replace(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def load_or_build(folder: str, out: str, seed: int = 0, max_demos: int = 0, first_demo: int = 0,
                  log: Callable[[str], None] = print) -> CachedSamples:
    """The cached samples of `folder` in `out`, (re)built first when missing or stale."""
    key = cache_key(folder, seed, max_demos, first_demo)
    meta_path = os.path.join(out, "meta.json")
    if os.path.isfile(meta_path):
        try:
            with open(meta_path) as f:
                stored = json.load(f).get("key")
        except (OSError, ValueError):
            stored = None
        if stored == key:
            log(f"rvt2mini cache: using {out}")
            return CachedSamples(out)
        log(f"rvt2mini cache: {out} is for other data or settings: rebuilding it")
    else:
        log(f"rvt2mini cache: building {out}")
    build(folder, out, seed, max_demos, first_demo, log)
    return CachedSamples(out)
