"""Tests of rvt2mini's geometry conventions, sample cache, offline evaluation and threads, run by
ctest:

  python.rvt2mini_geometry  camera back-projection (OpenCV camera-to-world), heat-map decoding,
                            augmentation of cloud and targets alike, the Euler frame that keeps
                            orientations away from the x-y-z singularity; OpenBLAS threads
  python.rvt2mini_cache     the cache holds read_folder's samples; reused, rebuilt when stale;
                            training from it equals training from the HDF5 files
  python.rvt2mini_offline   offline evaluation on held-out demonstrations: metrics, the report,
                            errors for a checkpoint without held-out demos
"""

import csv
import dataclasses
import os
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PY = os.path.join(ROOT, "scripts", "python")
sys.path.insert(0, PY)
sys.path.insert(0, HERE)

import torch  # noqa: E402

import synthetic_dataset  # noqa: E402
from rvt2mini import cache, core, geometry, offline_eval, train  # noqa: E402
from rvt2mini.data import read_folder  # noqa: E402
from rvt2mini.language import Vocabulary  # noqa: E402
from rvt2mini.model import ModelConfig  # noqa: E402
from rvt2mini.runtime import set_threads  # noqa: E402

set_threads(1)
TINY = ["--batch", "6", "--resolution", "32", "--patch", "8", "--dim", "32", "--view-layers", "1",
        "--joint-layers", "1", "--lr", "2e-3", "--quiet", "--save-every", "1000"]
ENV = dict(os.environ, PYTHONPATH=PY)


def axis_angle_quat(axis, degrees: float) -> np.ndarray:
    axis = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    h = np.radians(degrees) / 2
    return np.r_[axis * np.sin(h), np.cos(h)]


def compose(q1, q2) -> np.ndarray:
    """Quaternion of R(q1) R(q2)."""
    return geometry.matrix_to_quat(geometry.quat_to_matrix(q1) @ geometry.quat_to_matrix(q2))


def bin_jump(a: np.ndarray, b: np.ndarray, n: int) -> int:
    d = np.abs(a - b)
    return int(np.minimum(d, n - d).max())


class GeometryTest(unittest.TestCase):
    def test_back_projection_uses_opencv_camera_to_world(self):
        # A camera at (1, 0, 2) looking down (OpenCV: z forward = world -z, y down = world -y).
        k = np.array([[50.0, 0, 15.5], [0, 50.0, 15.5], [0, 0, 1]])
        e = np.eye(4)
        e[:3, :3] = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]
        e[:3, 3] = [1, 0, 2]
        depth = np.full((32, 32), 1.5, np.float32)  # a floor 1.5 m below the camera
        depth[0, 31] = 1.0                           # one nearer pixel, top right of the image
        pts, idx = geometry.depth_to_points(depth, k, e, 0.01, 10.0)
        self.assertEqual(len(pts), 32 * 32)
        np.testing.assert_allclose(pts[:, 2][idx != 31], 0.5, atol=1e-5)
        # Image right = world +x, image up (row 0) = world +y for this camera.
        corner = pts[idx == 31][0]
        np.testing.assert_allclose(corner, [1 + 15.5 / 50, 15.5 / 50, 1.0], atol=1e-5)

    def test_perfect_heat_maps_decode_to_the_point(self):
        cfg = ModelConfig(vocab_size=3, resolution=48, patch=8)
        ctx = core.Context(Vocabulary(["<pad>", "<unk>", "x"]), np.array([0.1, -0.2, 1.0]), 0.5,
                           cfg)
        rng = np.random.default_rng(3)
        for _ in range(20):
            p = ctx.centre + rng.uniform(-0.45, 0.45, 3)
            uv, _ = core.world_to_pixels(torch.tensor(p[None], dtype=torch.float32),
                                         ctx.centre_t, ctx.half, cfg.resolution)
            heat = core.heat_targets(uv[None], cfg.resolution)[0, 0]      # (V, R, R)
            decoded = core.decode_position(torch.log(heat.clamp_min(1e-30)), ctx)
            pixel = 2 * ctx.half / cfg.resolution
            self.assertLess(np.abs(decoded - p).max(), 0.35 * pixel, (p, decoded))

    def test_augmentation_moves_cloud_and_targets_alike(self):
        rng = np.random.default_rng(0)
        centre = np.array([0.2, 0.0, 1.0])
        target = np.array([[0.4, 0.1, 0.9], [0.1, -0.2, 1.1]])
        quats = np.stack([axis_angle_quat([1, 0, 0], 180), axis_angle_quat([0, 1, 1], 40)])
        # The cloud holds the targets' points and points along each target's TCP x axis.
        axes = geometry.quat_to_matrix(quats)[:, :, 0]
        cloud = np.concatenate([target, target + 0.05 * axes]).astype(np.float32)
        for _ in range(5):
            p2, t2, q2 = geometry.augment(cloud, target, quats, centre, rng, np.pi / 8,
                                          np.full(3, 0.1))
            np.testing.assert_allclose(p2[:2], t2, atol=1e-5)
            moved_axes = (p2[2:] - p2[:2]) / 0.05
            np.testing.assert_allclose(moved_axes, geometry.quat_to_matrix(q2)[:, :, 0],
                                       atol=1e-4)
            self.assertFalse(np.allclose(t2, target))

    def test_euler_frame_keeps_orientations_off_the_singularity(self):
        self.assertTrue(np.allclose(geometry.rotation_frame((1, 0, 0)), np.eye(3)))
        n = 72
        down = axis_angle_quat([1, 0, 0], 180)              # TCP z down (top grasps)
        # Horizontal approach with the TCP x axis vertical: b = 90 deg in the plain TCP frame.
        side = geometry.matrix_to_quat(np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], float))
        poses = [compose(axis_angle_quat([0, 0, 1], yaw), q) for q in (down, side)
                 for yaw in (-60, -20, 0, 35, 80)]
        u = geometry.farthest_from_vertical_axis(np.stack(poses))
        frame = geometry.rotation_frame(u)
        vertical = geometry.quat_to_matrix(np.stack(poses))[:, 2, :] @ u
        self.assertLess(np.abs(vertical).max(), np.cos(np.radians(30)))
        rng = np.random.default_rng(1)
        plain_jumps, framed_jumps = 0, 0
        for q in poses:
            for _ in range(4):  # a 2-degree turn about a random axis
                q2 = compose(axis_angle_quat(rng.normal(size=3), 2.0), q)
                plain_jumps = max(plain_jumps, bin_jump(geometry.quat_to_bins(q, n),
                                                        geometry.quat_to_bins(q2, n), n))
                framed_jumps = max(framed_jumps,
                                   bin_jump(geometry.quat_to_bins(q, n, frame),
                                            geometry.quat_to_bins(q2, n, frame), n))
            back = geometry.bins_to_quat(geometry.quat_to_bins(q, n, frame), n, frame)
            self.assertLess(offline_eval.rotation_error_deg(back, q), 6.0)
        self.assertGreater(plain_jumps, 5)   # near the singularity the plain bins jump
        self.assertLessEqual(framed_jumps, 2)

    def test_half_turn_pairs_train_as_one_and_the_server_picks_the_nearer(self):
        n = 72
        down = axis_angle_quat([1, 0, 0], 180)
        poses = [compose(axis_angle_quat([0, 0, 1], yaw), down) for yaw in (-80, -10, 30, 95)]
        both = np.stack(poses + [geometry.half_turn(q) for q in poses])
        ref = geometry.farthest_from_perpendicular_axis(both)
        x_axes = geometry.quat_to_matrix(both)[:, :, 0]
        self.assertGreater(np.abs(x_axes @ ref).min(), 0.3)
        for q in poses:
            flipped = geometry.half_turn(q)
            self.assertAlmostEqual(offline_eval.rotation_error_deg(q, flipped), 180.0, places=4)
            self.assertAlmostEqual(offline_eval.symmetric_error_deg(q, flipped), 0.0, places=4)
            a = geometry.canonical_half_turn(q, ref)
            b = geometry.canonical_half_turn(flipped, ref)
            self.assertLess(offline_eval.rotation_error_deg(a, b), 1e-4)
            self.assertGreaterEqual(geometry.quat_to_matrix(a)[:, 0] @ ref, 0)
            # The server answers the representative nearer the current TCP orientation.
            near = compose(axis_angle_quat([0, 1, 0], 10), flipped)
            self.assertLess(offline_eval.rotation_error_deg(geometry.nearer_half_turn(a, near),
                                                            flipped), 1e-4)
        # In a batch, a target and its half turn get the same Euler bins.
        cfg = ModelConfig(vocab_size=3, resolution=32, patch=8, half_turn_axis=tuple(ref))
        ctx = core.Context(Vocabulary(["<pad>", "<unk>", "x"]), np.array([0.3, 0, 0.9]), 0.5,
                           cfg)
        with tempfile.TemporaryDirectory() as tmp:
            synthetic_dataset.write(tmp)
            s = read_folder(tmp, log=lambda m: None)[0]
        t1 = np.r_[s.target[:3], poses[1], s.target[7]]
        t2 = np.r_[s.target[:3], geometry.half_turn(poses[1]), s.target[7]]
        batch = core.make_batch(ctx, [dataclasses.replace(s, target=t1),
                                      dataclasses.replace(s, target=t2)],
                                np.random.default_rng(0), augment=False)
        self.assertTrue(torch.equal(batch["rot"][0, 0], batch["rot"][1, 0]))
        plain = core.Context(ctx.vocab, ctx.centre, ctx.half, ModelConfig(vocab_size=3,
                                                                           resolution=32,
                                                                           patch=8))
        batch = core.make_batch(plain, [dataclasses.replace(s, target=t1),
                                        dataclasses.replace(s, target=t2)],
                                np.random.default_rng(0), augment=False)
        self.assertFalse(torch.equal(batch["rot"][0, 0], batch["rot"][1, 0]))

    def test_openblas_follows_the_thread_count(self):
        # setup.sh installs libopenblas0-pthread: its pool must follow --threads.
        self.assertEqual(set_threads(1), 1)
        self.assertEqual(torch.get_num_threads(), 1)
        with self.assertRaisesRegex(ValueError, "--threads 0"):
            set_threads(0)


class CacheTest(unittest.TestCase):
    def test_cache_holds_the_samples_and_is_rebuilt_when_stale(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "atomic")
            synthetic_dataset.write(data)
            direct = read_folder(data, seed=0, max_demos=4, log=lambda m: None)
            where = os.path.join(tmp, "cache")
            cached = cache.load_or_build(data, where, seed=0, max_demos=4, log=lambda m: None)
            self.assertEqual(len(cached), len(direct))
            for a, b in zip(direct, cached):
                np.testing.assert_allclose(a.points, b.points, atol=2e-3)   # float16
                np.testing.assert_array_equal(a.colours, b.colours)
                np.testing.assert_array_equal(a.target, b.target)
                np.testing.assert_array_equal(a.goal, b.goal)
                self.assertEqual((a.gripper_open, a.keyframe_index, a.ignore_collisions,
                                  a.instruction, a.source),
                                 (b.gripper_open, b.keyframe_index, b.ignore_collisions,
                                  b.instruction, b.source))
            stamp = os.stat(os.path.join(where, "points.npy")).st_mtime_ns
            messages = []
            cache.load_or_build(data, where, seed=0, max_demos=4, log=messages.append)
            self.assertEqual(os.stat(os.path.join(where, "points.npy")).st_mtime_ns, stamp)
            self.assertIn("using", messages[-1])
            more = cache.load_or_build(data, where, seed=0, max_demos=5, log=messages.append)
            self.assertTrue(any("rebuilding" in m for m in messages), messages)
            self.assertGreater(len(more), len(cached))
            path = os.path.join(data, "pick_box.hdf5")
            os.utime(path, ns=(time.time_ns(), time.time_ns() + 10 ** 9))
            messages.clear()
            cache.load_or_build(data, where, seed=0, max_demos=5, log=messages.append)
            self.assertTrue(any("rebuilding" in m for m in messages), messages)
            self.assertFalse(any(n.endswith(".tmp") for n in os.listdir(tmp)))

    def test_training_from_the_cache_equals_training_from_the_files(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "atomic")
            synthetic_dataset.write(data)
            runs = {}
            for name, extra in (("files", []), ("cache", ["--cache", os.path.join(tmp, "c")])):
                out = os.path.join(tmp, name)
                train.train(train.parse(["--data", data, "--out", out, "--steps", "4", *TINY,
                                         *extra]))
                runs[name] = torch.load(os.path.join(out, "last.pt"))
            a, b = runs["files"], runs["cache"]
            self.assertEqual(a["model_config"], b["model_config"])
            self.assertEqual(a["workspace_centre"], b["workspace_centre"])
            # Equal but for the float16 points (a point on a pixel border may change pixel).
            self.assertEqual(len(a["history"]), 4)
            for (_, ha), (_, hb) in zip(a["history"], b["history"]):
                self.assertAlmostEqual(ha["total"], hb["total"], delta=1e-2 * ha["total"])


class OfflineEvalTest(unittest.TestCase):
    def test_metrics_of_perfect_and_wrong_predictions(self):
        self.assertAlmostEqual(offline_eval.rotation_error_deg(
            axis_angle_quat([0, 0, 1], 30), -axis_angle_quat([0, 0, 1], 30)), 0.0, places=5)
        self.assertAlmostEqual(offline_eval.rotation_error_deg(
            axis_angle_quat([0, 1, 0], 0), axis_angle_quat([0, 1, 0], 90)), 90.0, places=5)
        down = axis_angle_quat([1, 0, 0], 180)
        turned = compose(down, axis_angle_quat([0, 0, 1], 170))   # 170 deg about the TCP z
        self.assertAlmostEqual(offline_eval.rotation_error_deg(turned, down), 170.0, places=4)
        self.assertAlmostEqual(offline_eval.symmetric_error_deg(turned, down), 10.0, places=4)
        tilted = compose(down, axis_angle_quat([1, 0, 0], 170))   # about x: no symmetry
        self.assertAlmostEqual(offline_eval.symmetric_error_deg(tilted, down), 170.0, places=4)
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "atomic")
            synthetic_dataset.write(data)
            samples = read_folder(data, log=lambda m: None)
            cfg = ModelConfig(vocab_size=3, resolution=32, patch=8)
            ctx = core.Context(Vocabulary(["<pad>", "<unk>", "x"]), np.array([0.3, 0, 0.9]),
                               0.5, cfg)
            perfect = [{"position": s.target[:3], "quaternion": s.target[3:7],
                        "gripper_open": s.target[7] > 0.5,
                        "ignore_collisions": s.ignore_collisions,
                        "goal_position": s.goal[:3], "goal_quaternion": s.goal[3:7]}
                       for s in samples]
            rows = offline_eval.metrics(ctx, samples, perfect)
            self.assertEqual([r["task"] for r in rows], ["pick_box", "all (mean over tasks)"])
            self.assertEqual(rows[0]["samples"], len(samples))
            for key in ("trans_cm", "contact_cm", "rot_deg", "rot_sym_deg", "goal_cm", "goal_deg",
                        "goal_sym_deg"):
                self.assertAlmostEqual(rows[0][key], 0.0, places=4)
            for key in ("grip_acc", "ignore_acc", "within_3cm"):
                self.assertEqual(rows[0][key], 1.0)
            self.assertGreater(rows[0]["const_cm"], 1.0)      # the boxes move between demos
            self.assertLess(rows[0]["floor_cm"], 0.35 * 100 * 2 * 0.5 / 32)
            off = [dict(p, position=p["position"] + [0.03, 0, 0.04], gripper_open=not
                        p["gripper_open"]) for p in perfect]
            rows = offline_eval.metrics(ctx, samples, off)
            self.assertAlmostEqual(rows[0]["trans_cm"], 5.0, places=4)
            self.assertAlmostEqual(rows[0]["contact_cm"], 5.0, places=4)
            self.assertEqual(rows[0]["grip_acc"], 0.0)
            self.assertEqual(rows[0]["within_3cm"], 0.0)

    def test_report_on_held_out_demos(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "atomic")
            synthetic_dataset.write(data)             # 6 demos
            out = os.path.join(tmp, "ckpt")
            train.train(train.parse(["--data", data, "--out", out, "--steps", "3",
                                     "--max-demos", "4", *TINY]))
            md, table = os.path.join(tmp, "report.md"), os.path.join(tmp, "report.csv")
            r = subprocess.run([sys.executable, "-m", "rvt2mini.offline_eval", "--checkpoint",
                                os.path.join(out, "last.pt"), "--data", data, "--out", md,
                                "--csv", table], env=ENV, capture_output=True, text=True,
                               timeout=120)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(md) as f:
                text = f.read()
            self.assertIn("held-out successful demos 4.. (at most 5 per file)", text)
            with open(table) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(rows[0]["task"], "pick_box")
            self.assertEqual(int(rows[0]["samples"]), 4)       # demos 4, 5: two samples each
            self.assertLessEqual(float(rows[0]["grip_acc"]), 1.0)
            # Trained on every demo: nothing is held out unless --first-demo says so.
            every = os.path.join(tmp, "every")
            train.train(train.parse(["--data", data, "--out", every, "--steps", "1", *TINY]))
            r = subprocess.run([sys.executable, "-m", "rvt2mini.offline_eval", "--checkpoint",
                                os.path.join(every, "last.pt"), "--data", data], env=ENV,
                               capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 1)
            self.assertIn("no held-out demo; pass --first-demo", r.stderr)


if __name__ == "__main__":
    unittest.main()
