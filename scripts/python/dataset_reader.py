#!/usr/bin/env python3
"""Reads DeCoBench demonstration datasets (HDF5, docs/dataset.md) with h5py, for policies and
training scripts written in Python.

    from dataset_reader import open_folder
    for ds in open_folder("out/trainset/atomic"):          # every <task>.hdf5, by file name
        for demo in ds.demos():                            # by episode index
            print(demo.task_id, demo.variation, demo.instruction, demo.success)
            k = demo.keyframes()                           # actions (K, 8), ignore_collisions, ...
            rgb = demo.rgb("front", 0)                     # (H, W, 3) uint8 of image row 0
            depth = demo.depth("front", 0)                 # (H, W) float32 metres
            mask = demo.mask("front", 0)                   # (H, W) int32 geom ids, -1 = none
            frame = demo.image_frame_index[0]              # ... belongs to this frame
            pose = demo.obs("tcp_pose")[frame]             # x y z qx qy qz qw

  dataset_reader.py FOLDER_OR_FILE     lists the demonstrations (task, variation, keyframes,
                                       instruction)

Format versions 1 and 2 (depth float32 metres / uint16 millimetres) read alike. Only h5py and
numpy are needed (Debian: python3-h5py python3-numpy).
"""

import json
import os
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover
    sys.exit(f"dataset_reader.py: needs h5py and numpy ({e}); apt-get install python3-h5py")


class Camera:
    """A dataset camera: name, image size, pinhole intrinsics (3, 3) and clipping planes."""

    def __init__(self, name, group):
        self.name = name
        self.width = int(group.attrs["width"])
        self.height = int(group.attrs["height"])
        self.intrinsics = np.asarray(group.attrs["intrinsics"], np.float64).reshape(3, 3)
        self.near = float(group.attrs["near"])
        self.far = float(group.attrs["far"])


class Demo:
    """One episode (data/demo_<i>) of a dataset file; arrays are read on demand."""

    def __init__(self, dataset, index):
        self.dataset = dataset
        self.index = index
        self.group = dataset.file[f"data/demo_{index}"]
        a = self.group.attrs
        self.task_id = str(a["task_id"])
        self.variation = int(a["variation"])
        self.variation_name = str(a["variation_name"])
        self.seed = int(a["seed"])
        self.instruction = str(a["instruction"])
        self.skill_chain = json.loads(a["skill_chain"])
        self.skill_instructions = json.loads(a["skill_instructions"])
        self.success = bool(a["success"])
        self.num_samples = int(a["num_samples"])
        obs = self.group["obs"]
        if "image_frame_index" in obs:
            self.image_frame_index = obs["image_frame_index"][()]
        else:  # older files without cameras
            self.image_frame_index = np.zeros(0, np.int32)

    def obs(self, name):
        """A low-dimensional observation over all frames, e.g. obs("tcp_pose") -> (N, 7)."""
        return self.group["obs"][name][()]

    def actions(self):
        """Per-frame actions (N, 8): the next keyframe's [x y z qx qy qz qw gripper_open]."""
        return self.group["actions"][()]

    def keyframes(self):
        """Dict of the keyframes: frame_index (K,), action (K, 8), ignore_collisions (K,),
        skill_index (K,)."""
        k = self.group["keyframes"]
        return {name: k[name][()] for name in ("frame_index", "action", "ignore_collisions",
                                                 "skill_index")}

    def num_image_rows(self):
        return len(self.image_frame_index)

    def rgb(self, camera, row):
        return self.group["obs"][f"{camera}_rgb"][row]

    def mask(self, camera, row):
        return self.group["obs"][f"{camera}_mask"][row]

    def extrinsics(self, camera, row):
        return self.group["obs"][f"{camera}_extrinsics"][row]

    def depth(self, camera, row):
        """Depth image `row` in metres (float32); the camera's far plane where there is no
        surface, as the renderer and the live observation have it."""
        ds = self.group["obs"][f"{camera}_depth"]
        image = ds[row]
        if self.dataset.format_version == 1:
            return image
        metres = image.astype(np.float32) * np.float32(ds.attrs["scale"])
        metres[image == 0] = np.float32(self.dataset.cameras[camera].far)
        return metres


class Dataset:
    """One dataset file (<task_id>.hdf5 or a staging demo_<i>.hdf5)."""

    def __init__(self, path):
        self.path = path
        self.file = h5py.File(path, "r")
        a = self.file.attrs
        if "format_version" not in a or "data" not in self.file:
            raise ValueError(f"{path}: not a DeCoBench dataset (no format_version or /data)")
        self.format_version = int(a["format_version"])
        self.task_id = str(a["task_id"])
        self.camera_names = [str(n) for n in a["camera_names"]]
        self.cameras = {n: Camera(n, self.file[f"cameras/{n}"]) for n in self.camera_names}
        self.images_at_keyframes_only = bool(a["images_at_keyframes_only"])
        indices = []
        for name in self.file["data"]:
            if name.startswith("demo_") and name[5:].isdigit():
                indices.append(int(name[5:]))
        self.indices = sorted(indices)

    def demos(self):
        return [Demo(self, i) for i in self.indices]

    def demo(self, index):
        if index not in self.indices:
            raise KeyError(f"{self.path}: no demo_{index}")
        return Demo(self, index)

    def close(self):
        self.file.close()


def open_folder(path):
    """The datasets of a folder (every *.hdf5 directly in it, sorted by file name), or of one
    file."""
    if os.path.isfile(path):
        return [Dataset(path)]
    if not os.path.isdir(path):
        raise FileNotFoundError(f"{path}: no such file or folder")
    names = sorted(n for n in os.listdir(path)
                   if n.endswith(".hdf5") and os.path.isfile(os.path.join(path, n)))
    return [Dataset(os.path.join(path, n)) for n in names]


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    for ds in open_folder(argv[1]):
        print(f"{os.path.basename(ds.path)}: task {ds.task_id}, {len(ds.indices)} demos, "
              f"cameras {', '.join(ds.camera_names)}")
        for d in ds.demos():
            k = d.keyframes()
            print(f"  demo_{d.index}: variation {d.variation} ({d.variation_name}), "
                  f"{len(k['frame_index'])} keyframes, {d.num_samples} frames, "
                  f"{'ok' if d.success else 'FAILED'}: {d.instruction}")


if __name__ == "__main__":
    main(sys.argv)
