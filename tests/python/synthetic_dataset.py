"""A small synthetic atomic dataset in the DeCoBench HDF5 schema (docs/dataset.md), for the
rvt2mini tests: one top-down camera over a table with one red box at a random place; the two
keyframes go above the box and down to it. No simulator needed; the same arguments always give
the same files."""

import json
import os

import h5py
import numpy as np

TABLE_Z = 0.752
BOX = 0.06
CAM_HEIGHT = 1.2  # above the table


def _camera(size: int):
    f = size / (2 * np.tan(np.radians(30)))
    k = np.array([[f, 0, (size - 1) / 2], [0, f, (size - 1) / 2], [0, 0, 1]])
    e = np.eye(4)
    e[:3, :3] = np.array([[1, 0, 0], [0, -1, 0], [0, 0, -1]])  # looking down, OpenCV axes
    e[:3, 3] = [0.3, 0.0, TABLE_Z + CAM_HEIGHT]
    return k, e


def _images(size: int, box_xy: np.ndarray, k: np.ndarray, e: np.ndarray):
    """RGB and uint16 millimetre depth of the table with the box."""
    rows, cols = np.mgrid[0:size, 0:size].astype(np.float64)
    # A pixel's ray hits the table at depth CAM_HEIGHT: world x = cx + u d / f, y = cy - v d / f.
    def world(d):
        x = e[0, 3] + (cols - k[0, 2]) * d / k[0, 0]
        y = e[1, 3] - (rows - k[1, 2]) * d / k[1, 1]
        return x, y
    depth = np.full((size, size), CAM_HEIGHT)
    rgb = np.zeros((size, size, 3), np.uint8)
    rgb[...] = (120, 120, 110)
    top = CAM_HEIGHT - BOX
    x, y = world(top)
    inside = (np.abs(x - box_xy[0]) < BOX / 2) & (np.abs(y - box_xy[1]) < BOX / 2)
    depth[inside] = top
    rgb[inside] = (200, 30, 30)
    return rgb, np.round(depth * 1000).astype(np.uint16)


def write(folder: str, task: str = "pick_box", demos: int = 6, size: int = 32, seed: int = 0,
          instruction: str = "pick up the red box") -> str:
    """Writes FOLDER/TASK.hdf5 and returns its path."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, f"{task}.hdf5")
    rng = np.random.default_rng(seed)
    k, e = _camera(size)
    with h5py.File(path, "w", libver="latest") as f:  # as the C++ writer: checksummed
        f.attrs["format_version"] = np.int32(2)
        f.attrs["task_id"] = task
        f.attrs["camera_names"] = ["front"]
        f.attrs["images_at_keyframes_only"] = True
        c = f.create_group("cameras/front")
        c.attrs["width"] = np.int32(size)
        c.attrs["height"] = np.int32(size)
        c.attrs["intrinsics"] = k
        c.attrs["near"] = 0.01
        c.attrs["far"] = 5.0
        for i in range(demos):
            box = np.array([rng.uniform(0.15, 0.45), rng.uniform(-0.15, 0.15)])
            top = TABLE_Z + BOX
            down = np.array([1.0, 0, 0, 0])  # x y z w: TCP pointing down
            actions = np.array([[box[0], box[1], top + 0.1, *down, 1.0],
                                [box[0], box[1], top - 0.01, *down, 0.0]])
            d = f.create_group(f"data/demo_{i}")
            d.attrs["success"] = True
            d.attrs["instruction"] = instruction
            d.attrs["skill_chain"] = json.dumps([task])
            d.attrs["skill_instructions"] = json.dumps([instruction])
            d.attrs["task_id"] = task
            d.attrs["variation"] = np.int32(0)
            d.attrs["variation_name"] = "red"
            d.attrs["seed"] = np.uint64(i)
            d.attrs["episode_index"] = np.int32(i)
            d.attrs["num_samples"] = np.int64(3)
            rgb, depth = _images(size, box, k, e)
            n = 3
            d["obs/front_rgb"] = np.stack([rgb] * n)
            dd = d.create_dataset("obs/front_depth", data=np.stack([depth] * n))
            dd.attrs["scale"] = 0.001
            d["obs/front_extrinsics"] = np.stack([e] * n)
            d["obs/image_frame_index"] = np.arange(n, dtype=np.int32)
            d["obs/gripper_open"] = np.array([1, 1, 0], np.int32)
            d["keyframes/frame_index"] = np.array([1, 2], np.int32)
            d["keyframes/action"] = actions
            d["keyframes/ignore_collisions"] = np.array([0, 1], np.int32)
            d["keyframes/skill_index"] = np.zeros(2, np.int32)
    return path
