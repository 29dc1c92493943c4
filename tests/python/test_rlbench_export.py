"""Round trip of `decobench export --format rlbench`, run by ctest (python.rlbench_export).

Generates two small open_drawer demonstrations (32 x 32 px) with the decobench binary, exports
them into RLBench's layout and reads the export back as RLBench-based training code would: the
pickles through a stand-in of RLBench's classes (tests/python/rlbench_standin), the PNGs with PIL
and an independent decoder of RLBench's 24-bit depth encoding. Checks against the HDF5 dataset
read with h5py: depth within 1 mm, RGB and masks exact, gripper poses, gripper states, joint
positions and velocities, finger joints, camera parameters (the point cloud RLBench's
unprojection makes from them), instructions, and the keyframes that RLBench's / PerAct's keyframe
rule recomputes from the exported observations; and (AtomicExportTest) the atomic datasets of
`decobench decompose`, whose atomic instructions become the variation descriptions.

DECOBENCH_CLI names the decobench binary (ctest sets it).
"""

import os
import pickle
import shutil
import subprocess
import sys
import tempfile
import unittest
from typing import Any, Dict, List

import h5py
import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(HERE, "rlbench_standin"))

CAMERAS = ["front", "left_shoulder", "right_shoulder", "wrist"]
DEPTH_SCALE = 2 ** 24 - 1


def cli() -> str:
    return os.environ.get("DECOBENCH_CLI", os.path.join(ROOT, "build", "decobench"))


def run(args: List[str]) -> subprocess.CompletedProcess:
    return subprocess.run([cli()] + args, capture_output=True, text=True, check=False)


def decode_depth_png(path: str, near: float, far: float) -> np.ndarray:
    """RLBench depth PNG → metres: 24 bits, R high and B low, normalised between near and far."""
    rgb = np.asarray(Image.open(path).convert("RGB")).astype(np.int64)
    code = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
    return near + (code / DEPTH_SCALE) * (far - near)


def decode_mask_png(path: str) -> np.ndarray:
    """RLBench's RGB-coded handles: R + 256 G + 65536 B."""
    rgb = np.asarray(Image.open(path).convert("RGB")).astype(np.int64)
    return rgb[..., 0] + 256 * rgb[..., 1] + 65536 * rgb[..., 2]


def recompute_keyframes(demo: Any, delta: float = 0.1) -> List[int]:
    """The keyframe rule of RLBench-based learners (facts sheet §3), written from its description.

    Frame i > 0 is a keyframe when the gripper state changes at i, when it is the last frame, or
    when the arm is stopped: all joint velocities within `delta` of zero, the stop buffer run out,
    the gripper state the same over i-2..i+1 and i not the second-to-last frame. A stop sets the
    buffer to 4, otherwise it counts down. Python's negative indices look back from the end for
    i < 2, as the learners' code does. Two adjacent keyframes at the end: the earlier is dropped.
    """
    n = len(demo)
    keyframes: List[int] = []
    buffer = 0
    previous = demo[0].gripper_open
    for i in range(n):
        obs = demo[i]
        steady = (i < n - 2 and obs.gripper_open == demo[i + 1].gripper_open
                  and obs.gripper_open == demo[i - 1].gripper_open
                  and demo[i - 2].gripper_open == demo[i - 1].gripper_open)
        small = bool(np.all(np.abs(obs.joint_velocities) <= delta))
        stopped = buffer <= 0 and small and i != n - 2 and steady
        buffer = 4 if stopped else buffer - 1
        if i != 0 and (obs.gripper_open != previous or i == n - 1 or stopped):
            keyframes.append(i)
        previous = obs.gripper_open
    if len(keyframes) > 1 and keyframes[-1] - 1 == keyframes[-2]:
        keyframes.pop(-2)
    return keyframes


class _Record:
    """What recompute_keyframes needs of an observation, from the HDF5 arrays."""

    def __init__(self, gripper_open: float, joint_velocities: np.ndarray) -> None:
        self.gripper_open = gripper_open
        self.joint_velocities = joint_velocities


def pixel_to_world_rlbench(depth: np.ndarray, extrinsics: np.ndarray,
                           intrinsics: np.ndarray) -> np.ndarray:
    """World points as PyRep's pointcloud_from_depth_and_camera_params computes them."""
    h, w = depth.shape
    u, v = np.meshgrid(np.arange(w), np.arange(h))
    pixels = np.stack([u * depth, v * depth, depth, np.ones_like(depth)], -1).reshape(-1, 4)
    rotation, centre = extrinsics[:3, :3], extrinsics[:3, 3:4]
    world_to_camera = np.concatenate([rotation.T, -rotation.T @ centre], 1)
    projection = np.concatenate([intrinsics @ world_to_camera, [[0, 0, 0, 1]]], 0)
    world = (np.linalg.inv(projection)[:3] @ pixels.T).T
    return world.reshape(h, w, 3)


def pixel_to_world_opencv(depth: np.ndarray, extrinsics: np.ndarray,
                          intrinsics: np.ndarray) -> np.ndarray:
    """World points from the dataset's OpenCV intrinsics and camera-to-world extrinsics."""
    h, w = depth.shape
    u, v = np.meshgrid(np.arange(w), np.arange(h))
    x = (u - intrinsics[0, 2]) / intrinsics[0, 0] * depth
    y = (v - intrinsics[1, 2]) / intrinsics[1, 1] * depth
    camera = np.stack([x, y, depth], -1).reshape(-1, 3)
    return (camera @ extrinsics[:3, :3].T + extrinsics[:3, 3]).reshape(h, w, 3)


class RlbenchExportTest(unittest.TestCase):
    tmp = ""
    demos = ""
    out = ""
    out_all = ""

    @classmethod
    def setUpClass(cls) -> None:
        cls.tmp = tempfile.mkdtemp(prefix="rlbench_export_")
        cls.demos = os.path.join(cls.tmp, "demos")
        cls.out = os.path.join(cls.tmp, "rlbench")
        gen = run(["generate", "--task", "open_drawer", "--episodes", "2", "--seed", "0",
                   "--width", "32", "--height", "32", "--workers", "1", "--out", cls.demos])
        if gen.returncode != 0:
            raise RuntimeError("decobench generate failed:\n" + gen.stdout + gen.stderr)
        exp = run(["export", "--format", "rlbench", "--in", cls.demos, "--out", cls.out])
        if exp.returncode != 0:
            raise RuntimeError("decobench export failed:\n" + exp.stdout + exp.stderr)
        cls.out_all = os.path.join(cls.tmp, "rlbench_all")
        exp = run(["export", "--format", "rlbench", "--variations", "all", "--in", cls.demos,
                   "--out", cls.out_all])
        if exp.returncode != 0:
            raise RuntimeError("decobench export failed:\n" + exp.stdout + exp.stderr)

    @classmethod
    def tearDownClass(cls) -> None:
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def episodes(self) -> List[Dict[str, Any]]:
        """Every exported episode with its dataset counterpart (matched by misc/demo index)."""
        found = []
        task_dir = os.path.join(self.out, "open_drawer")
        with h5py.File(os.path.join(self.demos, "open_drawer.hdf5"), "r") as f:
            for variation in sorted(os.listdir(task_dir)):
                self.assertTrue(variation.startswith("variation"), variation)
                episodes_dir = os.path.join(task_dir, variation, "episodes")
                for name in sorted(os.listdir(episodes_dir)):
                    path = os.path.join(episodes_dir, name)
                    with open(os.path.join(path, "low_dim_obs.pkl"), "rb") as p:
                        demo = pickle.load(p)
                    group = f["data/demo_%d" % demo.decobench_episode_index]
                    found.append({"variation": int(variation[len("variation"):]),
                                  "path": path, "demo": demo, "group": group,
                                  "cameras": {c: dict(f["cameras/" + c].attrs) for c in CAMERAS},
                                  "data": self.load(group)})
        self.assertEqual(len(found), 2)
        return found

    @staticmethod
    def load(group: h5py.Group) -> Dict[str, np.ndarray]:
        data = {k: group["obs/" + k][()] for k in
                ["tcp_pose", "gripper_open", "joint_positions", "joint_velocities",
                 "finger_positions", "image_frame_index"]}
        for c in CAMERAS:
            for kind in ["rgb", "depth", "mask", "extrinsics"]:
                data[c + "_" + kind] = group["obs/%s_%s" % (c, kind)][()]
            data[c + "_depth_scale"] = group["obs/%s_depth" % c].attrs["scale"]
        data["keyframes"] = group["keyframes/frame_index"][()]
        data["instruction"] = group.attrs["instruction"]
        data["variation"] = int(group.attrs["variation"])
        return data

    def test_pickles_name_rlbench_classes_and_numpy_arrays(self) -> None:
        for ep in self.episodes():
            demo = ep["demo"]
            self.assertEqual(type(demo).__module__ + "." + type(demo).__name__,
                             "rlbench.demo.Demo")
            self.assertEqual(len(demo), len(ep["data"]["tcp_pose"]))
            obs = demo[0]
            self.assertEqual(type(obs).__module__ + "." + type(obs).__name__,
                             "rlbench.backend.observation.Observation")
            for field in ["gripper_pose", "joint_positions", "joint_velocities",
                          "gripper_joint_positions", "gripper_matrix"]:
                self.assertIsInstance(getattr(obs, field), np.ndarray, field)
            for c in CAMERAS + ["overhead"]:
                for kind in ["rgb", "depth", "mask", "point_cloud"]:
                    self.assertIsNone(getattr(obs, "%s_%s" % (c, kind)))
            self.assertIsInstance(obs.gripper_open, float)
            self.assertIsInstance(obs.misc, dict)
            self.assertEqual(int(obs.ignore_collisions) in (0, 1), True)
            self.assertEqual(demo.variation_number, ep["variation"])
            self.assertEqual(demo.decobench_keyframes, list(ep["data"]["keyframes"]))

    def test_low_dim_fields_equal_the_dataset(self) -> None:
        for ep in self.episodes():
            demo, data = ep["demo"], ep["data"]
            for t, obs in enumerate(demo):
                np.testing.assert_array_equal(obs.gripper_pose, data["tcp_pose"][t])
                np.testing.assert_array_equal(obs.joint_positions, data["joint_positions"][t])
                np.testing.assert_array_equal(obs.joint_velocities, data["joint_velocities"][t])
                np.testing.assert_array_equal(obs.gripper_joint_positions,
                                              data["finger_positions"][t])
                self.assertEqual(obs.gripper_open, float(data["gripper_open"][t]))
                # gripper_matrix is the pose as a 4x4 transform.
                m = obs.gripper_matrix
                np.testing.assert_allclose(m[:3, 3], data["tcp_pose"][t][:3])
                x, y, z, w = data["tcp_pose"][t][3:]
                np.testing.assert_allclose(
                    m[:3, 2], [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)],
                    atol=1e-9)

    def test_images_decode_to_the_dataset(self) -> None:
        worst = 0.0
        for ep in self.episodes():
            data = ep["data"]
            self.assertEqual(list(data["image_frame_index"]), list(range(len(ep["demo"]))))
            for c in CAMERAS:
                near, far = float(ep["cameras"][c]["near"]), float(ep["cameras"][c]["far"])
                for t, obs in enumerate(ep["demo"]):
                    self.assertEqual(obs.misc["%s_camera_near" % c], near)
                    self.assertEqual(obs.misc["%s_camera_far" % c], far)
                    png = "%d.png" % t
                    rgb = np.asarray(Image.open(os.path.join(ep["path"], c + "_rgb", png)))
                    np.testing.assert_array_equal(rgb, data[c + "_rgb"][t])
                    stored = data[c + "_depth"][t].astype(np.float64) * data[c + "_depth_scale"]
                    stored[data[c + "_depth"][t] == 0] = far  # 0 = no surface
                    stored = np.minimum(stored, far)
                    depth = decode_depth_png(os.path.join(ep["path"], c + "_depth", png),
                                             near, far)
                    worst = max(worst, float(np.max(np.abs(depth - stored))))
                    mask = decode_mask_png(os.path.join(ep["path"], c + "_mask", png))
                    np.testing.assert_array_equal(mask - 1, data[c + "_mask"][t])
                for kind in ["rgb", "depth", "mask"]:
                    folder = os.path.join(ep["path"], "%s_%s" % (c, kind))
                    self.assertEqual(len(os.listdir(folder)), len(ep["demo"]), folder)
        self.assertLess(worst, 1e-3, "depth differs by %.6f m" % worst)

    def test_camera_parameters_give_the_datasets_point_cloud(self) -> None:
        for ep in self.episodes():
            data = ep["data"]
            for c in CAMERAS:
                intrinsics = np.asarray(ep["cameras"][c]["intrinsics"])
                for t in [0, len(ep["demo"]) // 2]:
                    obs = ep["demo"][t]
                    depth = data[c + "_depth"][t].astype(np.float64) * data[c + "_depth_scale"]
                    ours = pixel_to_world_opencv(depth, data[c + "_extrinsics"][t], intrinsics)
                    theirs = pixel_to_world_rlbench(depth, obs.misc["%s_camera_extrinsics" % c],
                                                    obs.misc["%s_camera_intrinsics" % c])
                    np.testing.assert_allclose(theirs, ours, atol=1e-6)
                    self.assertLess(obs.misc["%s_camera_intrinsics" % c][0, 0], 0)  # PyRep's sign

    def test_recomputed_keyframes_are_the_same(self) -> None:
        for ep in self.episodes():
            data = ep["data"]
            exported = recompute_keyframes(ep["demo"])
            records = [_Record(float(g), v)
                       for g, v in zip(data["gripper_open"], data["joint_velocities"])]
            self.assertEqual(exported, recompute_keyframes(records))
            # Every keyframe the demonstrator executed is one the rule finds (give or take the
            # frames the arm needs to settle).
            for k in data["keyframes"]:
                self.assertLessEqual(min(abs(k - e) for e in exported), 5,
                                     "demonstrator keyframe %d, rule %s" % (k, exported))

    def test_variation_files(self) -> None:
        for ep in self.episodes():
            var_dir = os.path.dirname(os.path.dirname(ep["path"]))
            for folder in [var_dir, ep["path"]]:
                with open(os.path.join(folder, "variation_descriptions.pkl"), "rb") as f:
                    descriptions = pickle.load(f)
                with open(os.path.join(folder, "variation_number.pkl"), "rb") as f:
                    number = pickle.load(f)
                self.assertIsInstance(descriptions, list)
                self.assertIn(ep["data"]["instruction"], descriptions)
                # Every paraphrase of the task's variation (tasks/), not only the one used.
                self.assertGreaterEqual(len(descriptions), 2, descriptions)
                self.assertEqual(number, ep["data"]["variation"])
                self.assertEqual(number, ep["variation"])

    def test_all_variations_layout_holds_the_same_episodes(self) -> None:
        root = os.path.join(self.out_all, "open_drawer")
        self.assertEqual(os.listdir(root), ["all_variations"])
        by_index = {ep["demo"].decobench_episode_index: ep for ep in self.episodes()}
        episodes = os.path.join(root, "all_variations", "episodes")
        self.assertEqual(sorted(os.listdir(episodes)), ["episode0", "episode1"])
        for k in range(2):  # episode k is demo k, as in PerAct's pre-generated data
            path = os.path.join(episodes, "episode%d" % k)
            with open(os.path.join(path, "variation_number.pkl"), "rb") as f:
                self.assertEqual(pickle.load(f), by_index[k]["variation"])
            for name in ["low_dim_obs.pkl", "variation_descriptions.pkl", "front_depth/5.png"]:
                with open(os.path.join(path, name), "rb") as a, \
                        open(os.path.join(by_index[k]["path"], name), "rb") as b:
                    self.assertEqual(a.read(), b.read(), name)

    def test_a_corrupt_image_chunk_stops_the_export_and_leaves_nothing(self) -> None:
        folder = os.path.join(self.tmp, "corrupt")
        os.makedirs(folder)
        path = os.path.join(folder, "open_drawer.hdf5")
        shutil.copy(os.path.join(self.demos, "open_drawer.hdf5"), path)
        # One byte inside the last episode's first RGB chunk: the file opens, and the first
        # episode exports, before the read of that chunk fails.
        with h5py.File(path, "r") as f:
            last = sorted(f["data"].keys())[-1]
            chunk = f["data/%s/obs/front_rgb" % last].id.get_chunk_info(0)
            offset = chunk.byte_offset + chunk.size // 2
        with open(path, "r+b") as f:
            f.seek(offset)
            byte = f.read(1)
            f.seek(offset)
            f.write(bytes([byte[0] ^ 0xFF]))
        out = os.path.join(folder, "rlbench")
        result = run(["export", "--format", "rlbench", "--in", path, "--out", out])
        self.assertNotEqual(result.returncode, 0, result.stdout)
        self.assertIn(path, result.stderr)
        self.assertIn("nothing was written", result.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertEqual(os.listdir(folder), ["open_drawer.hdf5"])  # no temporary folder left


class AtomicExportTest(unittest.TestCase):
    """The atomic datasets of `decobench decompose`: the atomic instruction is the description."""

    def test_atomic_datasets_export_with_their_instructions(self) -> None:
        with tempfile.TemporaryDirectory(prefix="rlbench_atomic_") as tmp:
            demos, atomic, out = (os.path.join(tmp, d) for d in ["demos", "atomic", "rlbench"])
            for args in (["generate", "--task", "put_item_in_drawer", "--episodes", "1",
                          "--seed", "0", "--width", "32", "--height", "32", "--workers", "1",
                          "--out", demos],
                         ["decompose", "--in", demos, "--out", atomic, "--granularity", "full"],
                         ["export", "--format", "rlbench", "--in", atomic, "--out", out]):
                result = run(args)
                self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            datasets = sorted(n[:-len(".hdf5")] for n in os.listdir(atomic) if n.endswith(".hdf5"))
            self.assertGreaterEqual(len(datasets), 2)
            self.assertEqual(sorted(os.listdir(out)), datasets)
            for task in datasets:
                with h5py.File(os.path.join(atomic, task + ".hdf5"), "r") as f:
                    for name in f["data"]:
                        group = f["data"][name]
                        var_dir = os.path.join(out, task, "variation%d" % group.attrs["variation"])
                        with open(os.path.join(var_dir, "variation_descriptions.pkl"), "rb") as p:
                            self.assertIn(group.attrs["instruction"], pickle.load(p))
                        episodes = os.path.join(var_dir, "episodes")
                        matched = []
                        for episode in os.listdir(episodes):
                            pkl = os.path.join(episodes, episode, "low_dim_obs.pkl")
                            with open(pkl, "rb") as p:
                                demo = pickle.load(p)
                            if demo.decobench_episode_index == int(name[len("demo_"):]):
                                matched.append(demo)
                        self.assertEqual(len(matched), 1, name)
                        np.testing.assert_array_equal(
                            np.stack([o.gripper_pose for o in matched[0]]),
                            group["obs/tcp_pose"][()])


if __name__ == "__main__":
    unittest.main()
