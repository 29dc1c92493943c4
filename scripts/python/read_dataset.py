#!/usr/bin/env python3
"""Inspects or validates a DeCoBench demonstration file (HDF5, see docs/dataset.md) with h5py.

  read_dataset.py FILE                   summary of the file and its episodes
  read_dataset.py FILE --demo 3          every dataset of demo_3 with shape, dtype, filters
  read_dataset.py --check FILE [...]     validate the schema; exit 0 if valid, 1 otherwise
  read_dataset.py --check --expect-demos 5 FILE

Works on the merged <task_id>.hdf5 and on per-episode files <task_id>/demo_<i>.hdf5, of format
version 2 (depth as uint16 millimetres, 0 = no surface) and 1 (depth as float32 metres).
Only h5py and numpy are needed (Debian: python3-h5py python3-numpy).

Depth in metres, whatever the version: depth_metres(f, demo, camera, row).
"""

import argparse
import json
import re
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover
    sys.exit(f"read_dataset.py: needs h5py and numpy ({e}); apt-get install python3-h5py")

FORMAT_VERSIONS = (1, 2)  # 2: depth uint16 millimetres; 1: depth float32 metres
DEPTH_SCALE = 0.001      # metres per stored unit in format 2
DEMO_RE = re.compile(r"^demo_(0|[1-9][0-9]*)$")


class Checker:
    """Collects schema violations as '<hdf5 path>: <problem>' strings."""

    def __init__(self, path):
        self.path = path
        self.errors = []

    def fail(self, where, what):
        self.errors.append(f"{self.path}: {where}: {what}")

    def attr(self, obj, name, kind):
        """Returns attribute `name` of `obj` checked to be of `kind` (str/int/float/bool/json)."""
        where = obj.name
        if name not in obj.attrs:
            self.fail(where, f"attribute '{name}' missing")
            return None
        v = obj.attrs[name]
        ok = {
            "str": lambda x: isinstance(x, str),
            "int": lambda x: isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)),
            "uint": lambda x: isinstance(x, np.unsignedinteger),
            "float": lambda x: isinstance(x, (float, np.floating)),
            "bool": lambda x: isinstance(x, (bool, np.bool_)),
            "json": lambda x: isinstance(x, str),
        }[kind](v)
        if not ok:
            self.fail(where, f"attribute '{name}' should be {kind}, is {type(v).__name__} ({v!r:.60})")
            return None
        if kind == "json":
            try:
                return json.loads(v)
            except json.JSONDecodeError as e:
                self.fail(where, f"attribute '{name}' is not JSON ({e})")
                return None
        return v

    def dataset(self, group, name, shape, dtype):
        """Returns group[name] if it is a dataset of `shape` (None = any length) and `dtype`."""
        where = f"{group.name}/{name}"
        if name not in group:
            self.fail(where, "missing")
            return None
        ds = group[name]
        if not isinstance(ds, h5py.Dataset):
            self.fail(where, "is not a dataset")
            return None
        if len(ds.shape) != len(shape) or any(
                want is not None and got != want for got, want in zip(ds.shape, shape)):
            self.fail(where, f"shape {ds.shape}, expected {tuple('*' if s is None else s for s in shape)}")
            return None
        if ds.dtype != np.dtype(dtype):
            self.fail(where, f"dtype {ds.dtype}, expected {np.dtype(dtype)}")
            return None
        return ds


def next_keyframe_actions(frame_index, kf_actions, n):
    """Per-frame actions: the first keyframe with frame_index > t (the last one after it)."""
    out = np.zeros((n, 8))
    k = 0
    for t in range(n):
        while k + 1 < len(frame_index) and frame_index[k] <= t:
            k += 1
        out[t] = kf_actions[k]
    return out


def check_file(path, expect_demos=None):
    c = Checker(path)
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        c.fail("/", f"cannot open ({e})")
        return c.errors, None
    with open(path, "rb") as raw:
        head = raw.read(9)
    if len(head) == 9 and head[8] < 2:
        c.fail("/", f"HDF5 superblock version {head[8]}: metadata without checksums "
               "(DeCoBench writes and reads version 2 or later)")
    with f:
        version = c.attr(f, "format_version", "int")
        if version is not None and version not in FORMAT_VERSIONS:
            c.fail("/", f"format_version {version}, this checker knows {FORMAT_VERSIONS}")
        task_id = c.attr(f, "task_id", "str")
        c.attr(f, "scene_xml", "str")
        rate = c.attr(f, "control_rate_hz", "float")
        if rate is not None and not rate > 0:
            c.fail("/", f"control_rate_hz {rate} is not positive")
        keyframes_only = c.attr(f, "images_at_keyframes_only", "bool")
        c.attr(f, "created_by", "str")
        names = f.attrs.get("camera_names")
        if names is None:
            c.fail("/", "attribute 'camera_names' missing")
            names = []
        names = [str(n) for n in names]
        cameras = {}
        for name in names:
            if f"cameras/{name}" not in f:
                c.fail(f"/cameras/{name}", "missing")
                continue
            g = f[f"cameras/{name}"]
            w, h = c.attr(g, "width", "int"), c.attr(g, "height", "int")
            c.attr(g, "near", "float")
            c.attr(g, "far", "float")
            k = g.attrs.get("intrinsics")
            if k is None or np.shape(k) != (3, 3):
                c.fail(g.name, "attribute 'intrinsics' missing or not 3x3")
            if w is not None and h is not None:
                cameras[name] = (int(h), int(w))

        if "data" not in f:
            c.fail("/data", "missing")
            return c.errors, None
        data = f["data"]
        total = c.attr(data, "total", "int")
        env = c.attr(data, "env_args", "json")
        if env is not None:
            if env.get("env_name") != task_id:
                c.fail("/data", f"env_args.env_name {env.get('env_name')!r} != task_id {task_id!r}")
            if env.get("env_kwargs", {}).get("camera_names") != names:
                c.fail("/data", "env_args.env_kwargs.camera_names differs from camera_names")
        demos = sorted((int(m.group(1)), key) for key in data for m in [DEMO_RE.match(key)] if m)
        if expect_demos is not None and len(demos) != expect_demos:
            c.fail("/data", f"{len(demos)} demos, expected {expect_demos}")
        frames = 0
        depth_dtype = "f4" if version == 1 else "u2"
        for index, key in demos:
            frames += check_demo(c, data[key], index, task_id, cameras, names, keyframes_only,
                                 depth_dtype)
        if total is not None and total != frames:
            c.fail("/data", f"total {total} != sum of num_samples {frames}")
        summary = dict(task_id=task_id, demos=len(demos), frames=frames, cameras=names,
                       images_at_keyframes_only=bool(keyframes_only))
    return c.errors, summary


def check_demo(c, d, index, task_id, cameras, names, keyframes_only, depth_dtype="u2"):
    n = c.attr(d, "num_samples", "int")
    if n is None or n <= 0:
        c.fail(d.name, f"num_samples {n} is not a positive integer")
        return 0
    n = int(n)
    if c.attr(d, "task_id", "str") not in (None, task_id):
        c.fail(d.name, "task_id differs from the file's")
    ep_index = c.attr(d, "episode_index", "int")
    if ep_index is not None and ep_index != index:
        c.fail(d.name, f"episode_index {ep_index} != {index}")
    c.attr(d, "variation", "int")
    c.attr(d, "variation_name", "str")
    c.attr(d, "seed", "uint")
    c.attr(d, "instruction", "str")
    chain = c.attr(d, "skill_chain", "json")
    instr = c.attr(d, "skill_instructions", "json")
    for name, v in (("skill_chain", chain), ("skill_instructions", instr)):
        if v is not None and not (isinstance(v, list) and all(isinstance(s, str) for s in v)):
            c.fail(d.name, f"{name} is not a JSON list of strings")
    c.attr(d, "success", "bool")

    if "obs" not in d:
        c.fail(f"{d.name}/obs", "missing")
        return n
    obs = d["obs"]
    for name, shape, dtype in (("time", (n,), "f8"), ("tcp_pose", (n, 7), "f8"),
                               ("gripper_open_amount", (n,), "f8"), ("gripper_open", (n,), "i4"),
                               ("joint_positions", (n, 7), "f8"), ("joint_velocities", (n, 7), "f8"),
                               ("finger_positions", (n, 2), "f8"), ("skill_index", (n,), "i4")):
        c.dataset(obs, name, shape, dtype)
    time = obs["time"][()] if "time" in obs else None
    if time is not None and np.any(np.diff(time) < 0):
        c.fail(f"{obs.name}/time", "decreases")
    c.dataset(d, "states", (n, None), "f8")

    fi = None
    if "keyframes" not in d:
        c.fail(f"{d.name}/keyframes", "missing")
    else:
        fi = c.dataset(d["keyframes"], "frame_index", (None,), "i4")
    k = 0
    if fi is not None:
        fi = fi[()]
        k = len(fi)
        if np.any(fi < 0) or np.any(fi >= n) or np.any(np.diff(fi) <= 0):
            c.fail(f"{d.name}/keyframes/frame_index", "not increasing frame indices in [0, num_samples)")
        kg = d["keyframes"]
        act = c.dataset(kg, "action", (k, 8), "f8")
        c.dataset(kg, "ignore_collisions", (k,), "i4")
        c.dataset(kg, "skill_index", (k,), "i4")
        actions = c.dataset(d, "actions", (n if k else 0, 8), "f8")
        if act is not None and actions is not None and k:
            if not np.array_equal(actions[()], next_keyframe_actions(fi, act[()], n)):
                c.fail(f"{d.name}/actions", "is not the next keyframe's action of each frame")
    ends = c.dataset(d, "subtask_end_frames", (None,), "i4")
    if ends is not None and (np.any(ends[()] < 0) or np.any(ends[()] >= n)):
        c.fail(ends.name, "frame index out of range")

    if not names:
        return n
    rows = None
    ifi = c.dataset(obs, "image_frame_index", (None,), "i4")
    if ifi is not None:
        ifi = ifi[()]
        rows = len(ifi)
        if np.any(ifi < 0) or np.any(ifi >= n) or np.any(np.diff(ifi) <= 0):
            c.fail(f"{obs.name}/image_frame_index", "not increasing frame indices in [0, num_samples)")
        if not keyframes_only and rows != n:
            c.fail(f"{obs.name}/image_frame_index", f"{rows} rows but images are recorded at every frame")
    for name in names:
        if name not in cameras:
            continue
        h, w = cameras[name]
        for suffix, shape, dtype in (("rgb", (rows, h, w, 3), "u1"),
                                     ("depth", (rows, h, w), depth_dtype),
                                     ("mask", (rows, h, w), "i4")):
            ds = c.dataset(obs, f"{name}_{suffix}", shape, dtype)
            if ds is None or not rows:
                continue
            if ds.chunks != (1,) + shape[1:]:
                c.fail(ds.name, f"chunks {ds.chunks}, expected one frame per chunk")
            if ds.compression not in ("gzip", None) or (ds.compression and not ds.shuffle):
                c.fail(ds.name, f"compression {ds.compression} shuffle {ds.shuffle}, expected gzip + shuffle")
            if suffix == "mask" and ds[0].min() < -1:
                c.fail(ds.name, "geom ids below -1")
            if suffix == "depth" and depth_dtype == "u2" and ds.attrs.get("scale") != DEPTH_SCALE:
                c.fail(ds.name, f"attribute 'scale' is {ds.attrs.get('scale')!r}, expected {DEPTH_SCALE}")
        e = c.dataset(obs, f"{name}_extrinsics", (rows, 4, 4), "f8")
        if e is not None and rows and not np.allclose(e[:, 3, :], [0, 0, 0, 1]):
            c.fail(e.name, "last row of a camera-to-world transform is not [0 0 0 1]")
    return n


def depth_metres(f, demo, camera, row):
    """Depth image `row` of `camera` in demo `demo` in metres (no surface = the camera's far)."""
    ds = f[f"data/demo_{demo}/obs/{camera}_depth"]
    far = float(f[f"cameras/{camera}"].attrs["far"])
    image = ds[row]
    if f.attrs["format_version"] == 1:
        return image
    metres = image.astype(np.float32) * np.float32(ds.attrs["scale"])
    metres[image == 0] = far
    return metres


def describe(obj, indent="  "):
    def visit(name, item):
        depth = name.count("/")
        if isinstance(item, h5py.Dataset):
            comp = f", {item.compression}" + ("+shuffle" if item.shuffle else "") if item.compression else ""
            chunks = f", chunks {item.chunks}" if item.chunks else ""
            print(f"{indent * (depth + 1)}{name.split('/')[-1]}: {item.shape} {item.dtype}{chunks}{comp}")
        else:
            print(f"{indent * (depth + 1)}{name.split('/')[-1]}/")
    obj.visititems(visit)


def summarize(path, demo=None):
    with h5py.File(path, "r") as f:
        a = f.attrs
        print(f"{path}: task {a.get('task_id')!r}, format v{a.get('format_version')}, "
              f"{a.get('control_rate_hz')} Hz, images_at_keyframes_only={a.get('images_at_keyframes_only')}")
        print(f"  created by: {a.get('created_by')}")
        for name in a.get("camera_names", []):
            g = f[f"cameras/{name}"]
            print(f"  camera {name}: {g.attrs['width']}x{g.attrs['height']}, "
                  f"near {g.attrs['near']}, far {g.attrs['far']}")
        data = f["data"]
        demos = sorted((int(m.group(1)), k) for k in data for m in [DEMO_RE.match(k)] if m)
        print(f"  {len(demos)} demos, {data.attrs.get('total')} frames")
        for index, key in demos:
            d = data[key]
            if demo is not None and index != demo:
                continue
            print(f"  {key}: {d.attrs['num_samples']} frames, {len(d['keyframes/frame_index'])} keyframes, "
                  f"variation {d.attrs['variation']} ({d.attrs['variation_name']}), "
                  f"success={d.attrs['success']}, {d.attrs['instruction']!r}")
            if demo is not None:
                for name, value in sorted(d.attrs.items()):
                    print(f"    @{name} = {value!r:.100}")
                describe(d, "  ")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", help="dataset files (.hdf5)")
    p.add_argument("--check", action="store_true", help="validate the schema; exit 1 on any problem")
    p.add_argument("--expect-demos", type=int, help="with --check: required number of demos")
    p.add_argument("--demo", type=int, help="show every dataset of this demo")
    args = p.parse_args()
    if not args.check:
        for path in args.files:
            summarize(path, args.demo)
        return 0
    status = 0
    for path in args.files:
        try:
            errors, summary = check_file(path, args.expect_demos)
        except (OSError, KeyError, ValueError, RuntimeError) as e:  # h5py on a corrupt file
            errors, summary = [f"{path}: unreadable ({e})"], None
        if errors:
            status = 1
            for e in errors:
                print(f"ERROR {e}")
        else:
            print(f"OK {path}: {summary['demos']} demos, {summary['frames']} frames, "
                  f"cameras {summary['cameras']}, images_at_keyframes_only={summary['images_at_keyframes_only']}")
    return status


if __name__ == "__main__":
    sys.exit(main())
