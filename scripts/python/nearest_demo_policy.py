#!/usr/bin/env python3
"""Example remote policy: nearest-demonstration replay from atomic datasets, served over the
DeCoBench remote-policy protocol.

  nearest_demo_policy.py --data out/trainset/atomic [--port 8000]
  decobench eval --policy remote:ws://127.0.0.1:8000 --tasks atomic --deco off

For an instruction it takes the demonstrations of the best-matching dataset instruction (exact
match ignoring case and blanks, else the highest Jaccard overlap of word sets; then every demo of
that task and variation). At the skill's first act it compares the observation's segmentation
masks with each candidate's first recorded masks (per camera and geom, the pixel bounding box;
distance = sum of |edge differences|, or width + height for a geom only one side shows) and
replays the nearest demonstration's keyframes open loop, holding the last one afterwards.

It is the same policy as the C++ policy::NearestDemoPolicy (include/decobench/policy/
nearest_demo_policy.h), decision for decision: every step is integer arithmetic or a copy of the
dataset's float64 keyframes, so both return identical actions. It is a baseline that shows the
protocol, not a learned model: it generalises only as far as the nearest demonstration's scene
resembles the current one.
"""

import argparse
import re
import sys

import numpy as np

import dataset_reader
import policy_server

STOP_WORDS = {b"a", b"an", b"the", b"please", b"s"}


def tokens(text):
    """Words as the C++ MatchInstruction sees them: ASCII letters/digits, lower case."""
    return [t for t in re.findall(rb"[0-9a-z]+", text.encode("utf-8").lower()) if t not in STOP_WORDS]


def normalise(text):
    return b" ".join(text.encode("utf-8").lower().split())


def match_instruction(texts, instruction):
    """Index of the best entry of `texts` for `instruction`, or -1 (see docs/evaluation.md)."""
    wanted = normalise(instruction)
    for i, t in enumerate(texts):
        if normalise(t) == wanted:
            return i
    query = set(tokens(instruction))
    best, best_score = -1, 0.0
    for i, t in enumerate(texts):
        entry = set(tokens(t))
        shared = len(query & entry)
        union = len(query) + len(entry) - shared
        if shared == 0 or union == 0:
            continue
        score = shared / union
        if score > best_score:  # ties keep the earlier entry
            best, best_score = i, score
    return best


def mask_boxes(mask):
    """{geom id: (row_min, row_max, col_min, col_max)} of an (H, W) int32 mask."""
    boxes = {}
    for g in np.unique(mask):
        if g < 0:
            continue
        rows, cols = np.nonzero(mask == g)
        boxes[int(g)] = (int(rows.min()), int(rows.max()), int(cols.min()), int(cols.max()))
    return boxes


def mask_distance(a, b):
    """Distance between {camera: (h, w, boxes)} maps; -1 when no camera (name and size) is
    shared."""
    total, shared = 0, False
    for name, (h, w, boxes_a) in a.items():
        if name not in b or b[name][:2] != (h, w):
            continue
        shared = True
        boxes_b = b[name][2]
        for g in set(boxes_a) | set(boxes_b):
            if g in boxes_a and g in boxes_b:
                total += sum(abs(x - y) for x, y in zip(boxes_a[g], boxes_b[g]))
            else:
                total += w + h
    return total if shared else -1


class DemoIndex:
    """The successful demonstrations (with keyframes) of a folder of datasets."""

    def __init__(self, folder):
        self.demos = []
        for ds in dataset_reader.open_folder(folder):
            for d in ds.demos():
                k = d.keyframes()
                if not d.success or len(k["frame_index"]) == 0:
                    continue
                if d.num_image_rows() == 0:
                    raise ValueError(f"{ds.path}: demo_{d.index} has no images "
                                     "(generate with --images keyframes or all)")
                masks = {}
                for name in ds.camera_names:
                    cam = ds.cameras[name]
                    masks[name] = (cam.height, cam.width, mask_boxes(d.mask(name, 0)))
                self.demos.append({"task": d.task_id, "variation": d.variation,
                                   "instruction": d.instruction, "masks": masks,
                                   "actions": k["action"], "ignore": k["ignore_collisions"],
                                   "name": f"{ds.task_id}/demo_{d.index}"})
            ds.close()
        if not self.demos:
            raise ValueError(f"no successful demonstration with keyframes in {folder}")
        self.texts, self.first = [], []
        for i, d in enumerate(self.demos):
            if d["instruction"] not in self.texts:
                self.texts.append(d["instruction"])
                self.first.append(i)


class NearestDemoPolicy:
    name = "nearest_demo"

    def __init__(self, index):
        self.index = index
        # Only the masks are needed: the evaluator then sends ~0.26 MB per act instead of ~1.5 MB.
        cameras = sorted({name for d in index.demos for name in d["masks"]})
        self.observation_keys = ["cameras"] + [f"{name}_mask" for name in cameras]
        self.reset_episode()

    def reset_episode(self):
        self.instruction, self.candidates, self.chosen, self.next = "", [], None, 0

    def reset(self, instruction):
        self.instruction, self.candidates, self.chosen, self.next = instruction, [], None, 0
        m = match_instruction(self.index.texts, instruction)
        if m < 0:
            return
        best = self.index.demos[self.index.first[m]]
        self.candidates = [i for i, d in enumerate(self.index.demos)
                           if d["task"] == best["task"] and d["variation"] == best["variation"]]

    def act(self, observation):
        if not self.candidates:
            raise ValueError(f"no demonstration instruction shares a word with {self.instruction!r}")
        if self.chosen is None:
            live = {}
            for name in observation.get("cameras", []):
                mask = observation.get(f"{name}_mask")
                if mask is not None:
                    live[name] = (mask.shape[0], mask.shape[1], mask_boxes(mask))
            best = -1
            for c in self.candidates:
                d = mask_distance(self.index.demos[c]["masks"], live)
                if d >= 0 and (best < 0 or d < best):
                    best, self.chosen = d, c
            if self.chosen is None:
                raise ValueError("the observation has no segmentation mask of a camera the "
                                 "demonstrations have (same name and size)")
        demo = self.index.demos[self.chosen]
        actions = demo["actions"]
        k = min(self.next, len(actions) - 1)
        self.next = min(self.next + 1, len(actions))
        ignore = bool(demo["ignore"][k])
        return {
            "tcp_pose": np.ascontiguousarray(actions[k, :7], np.float64),
            "gripper_open": int(actions[k, 7]) != 0,  # as the C++ reader: truncation
            "ignore_collisions": ignore,
            "motion": "linear" if ignore else "auto",
            "goal_pose": np.ascontiguousarray(actions[-1, :7], np.float64),
        }


def make_factory(args):
    index = DemoIndex(args.data)
    print(f"nearest_demo_policy: {len(index.demos)} demonstrations, {len(index.texts)} "
          f"instructions from {args.data}", file=sys.stderr, flush=True)
    return lambda: NearestDemoPolicy(index)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", required=True, help="folder of atomic datasets (*.hdf5)")
    policy_server.main(make_factory, parser)
