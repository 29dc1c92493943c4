"""Tests of the rvt2mini neural policy (scripts/python/rvt2mini), run by ctest:

  python.rvt2mini_train     a few training steps lower the loss; resume = uninterrupted run
  python.rvt2mini_checkpoint  round trip; corrupt / foreign checkpoints name file and field
  python.rvt2mini_dataset   a dataset with a missing key names the file and the field
  python.rvt2mini_server    two concurrent connections; batching; a bad request fails only itself
  python.rvt2mini_eval      the real evaluator over loopback: an episode; a server exception
                            fails only its episode; a wrong protocol version is named

Data: a small synthetic atomic dataset in the HDF5 schema (synthetic_dataset.py), written by the
tests. DECOBENCH_CLI names the decobench binary (ctest sets it).
"""

import asyncio
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PY = os.path.join(ROOT, "scripts", "python")
sys.path.insert(0, PY)
sys.path.insert(0, HERE)

import torch  # noqa: E402

import policy_server  # noqa: E402
import synthetic_dataset  # noqa: E402
from rvt2mini import core, serve, train  # noqa: E402
from rvt2mini.data import DatasetError, read_folder  # noqa: E402

torch.set_num_threads(1)
TINY = ["--batch", "6", "--resolution", "32", "--patch", "8", "--dim", "32", "--view-layers", "1",
        "--joint-layers", "1", "--lr", "2e-3", "--quiet"]
ENV = dict(os.environ, PYTHONPATH=PY)


def train_tiny(data: str, out: str, steps: int, extra=()):
    args = train.parse(["--data", data, "--out", out, "--steps", str(steps), "--save-every", "1000",
                        *TINY, *extra])
    return train.train(args)


def history(out: str):
    state = torch.load(os.path.join(out, "last.pt"))
    return [h[1]["total"] for h in state["history"]]


class Fixture(unittest.TestCase):
    """A synthetic dataset and a checkpoint trained on it for a few steps (shared by a class)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="rvt2mini_test_")
        cls.data = os.path.join(cls.tmp.name, "atomic")
        synthetic_dataset.write(cls.data)
        cls.ckpt_dir = os.path.join(cls.tmp.name, "ckpt")
        train_tiny(cls.data, cls.ckpt_dir, 6)
        cls.ckpt = os.path.join(cls.ckpt_dir, "last.pt")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()


class TrainTest(unittest.TestCase):
    def test_loss_decreases_and_resume_equals_uninterrupted(self):
        # 24 steps in one run; the same interrupted at step 0 and 10 and resumed: same weights.
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "atomic")
            synthetic_dataset.write(data)
            full = os.path.join(tmp, "full")
            summary = train_tiny(data, full, 24)
            losses = history(full)
            self.assertEqual(len(losses), 24)
            self.assertLess(np.mean(losses[-4:]), 0.8 * np.mean(losses[:4]), losses)
            self.assertTrue(os.path.getsize(os.path.join(full, "loss.png")) > 1000)
            self.assertEqual(summary["steps"], 24)
            split = os.path.join(tmp, "split")
            train_tiny(data, split, 24, ["--minutes", "1e-9"])  # stops before the first step
            self.assertEqual(history(split), [])
            train_tiny(data, split, 24, ["--stop-at", "10"])
            self.assertEqual(len(history(split)), 10)
            train_tiny(data, split, 24)
            a = torch.load(os.path.join(full, "last.pt"))["model"]
            b = torch.load(os.path.join(split, "last.pt"))["model"]
            for k in a:
                self.assertTrue(torch.allclose(a[k], b[k], atol=1e-5), k)


class CheckpointTest(Fixture):
    def test_round_trip_gives_the_same_actions(self):
        model, ctx, state = core.load_checkpoint(self.ckpt)
        other = os.path.join(self.tmp.name, "copy.pt")
        core.save_checkpoint(other, model, ctx, {"step": state["step"]})
        model2, ctx2, _ = core.load_checkpoint(other)
        samples = read_folder(self.data, log=lambda m: None)[:3]
        inputs = core.inputs(ctx, [s.points for s in samples], [s.colours for s in samples],
                             [s.instruction for s in samples], [1.0] * 3, [0, 1, 2])
        a = core.predict(model, ctx, *inputs)
        b = core.predict(model2, ctx2, *inputs)
        for x, y in zip(a, b):
            np.testing.assert_allclose(x["position"], y["position"])
            np.testing.assert_allclose(x["quaternion"], y["quaternion"])
            self.assertEqual(x["gripper_open"], y["gripper_open"])
            # Every position lies inside the workspace cube, every quaternion is unit.
            self.assertTrue(np.all(np.abs(x["position"] - ctx.centre) <= ctx.half + 1e-9))
            self.assertAlmostEqual(float(np.linalg.norm(x["quaternion"])), 1.0, places=6)
        self.assertEqual(ctx2.vocab.tokens, ctx.vocab.tokens)

    def test_corrupt_checkpoint_names_the_file(self):
        bad = os.path.join(self.tmp.name, "truncated.pt")
        with open(self.ckpt, "rb") as f:
            blob = f.read()
        with open(bad, "wb") as f:
            f.write(blob[: len(blob) // 2])
        with self.assertRaisesRegex(core.CheckpointError, r"truncated\.pt: not a readable"):
            core.load_checkpoint(bad)
        r = subprocess.run([sys.executable, "-m", "rvt2mini.serve", "--checkpoint", bad,
                            "--port", "0"], env=ENV, capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("truncated.pt: not a readable checkpoint", r.stderr)

    def test_missing_and_wrong_fields_are_named(self):
        state = torch.load(self.ckpt)
        for field, value, message in (("vocabulary", None, "field 'vocabulary': missing"),
                                      ("version", 99, "field 'version': is 99"),
                                      ("workspace_half", "x", "field 'workspace_half': is a str")):
            broken = dict(state)
            if value is None:
                del broken[field]
            else:
                broken[field] = value
            path = os.path.join(self.tmp.name, f"broken_{field}.pt")
            torch.save(broken, path)
            with self.assertRaisesRegex(core.CheckpointError, f"broken_{field}.pt: {message}"):
                core.load_checkpoint(path)


class DatasetTest(unittest.TestCase):
    def test_missing_key_names_file_and_field(self):
        import h5py
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "atomic")
            path = synthetic_dataset.write(data)
            with h5py.File(path, "a") as f:
                del f["data/demo_2/keyframes/action"]
            with self.assertRaisesRegex(DatasetError,
                                        r"pick_box\.hdf5: /data/demo_2/keyframes/action: missing"):
                read_folder(data, log=lambda m: None)
            r = subprocess.run([sys.executable, "-m", "rvt2mini.train", "--data", data, "--out",
                                os.path.join(tmp, "out"), "--steps", "1", "--quiet"], env=ENV,
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("pick_box.hdf5: /data/demo_2/keyframes/action: missing", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "out", "last.pt")))
            with open(os.path.join(data, "pick_box.hdf5"), "wb") as f:
                f.write(b"not hdf5")
            with self.assertRaisesRegex(DatasetError, r"pick_box\.hdf5: not a readable HDF5"):
                read_folder(data, log=lambda m: None)


def observation(data: str, demo: int = 0, row: int = 0):
    """A live-style observation (the protocol's keys) made from a dataset row."""
    import h5py
    with h5py.File(os.path.join(data, "pick_box.hdf5"), "r") as f:
        d = f[f"data/demo_{demo}/obs"]
        cam = f["cameras/front"].attrs
        depth = d["front_depth"][row].astype(np.float32) * 0.001
        return {"cameras": ["front"], "front_rgb": d["front_rgb"][row], "front_depth": depth,
                "front_intrinsics": np.asarray(cam["intrinsics"]),
                "front_extrinsics": d["front_extrinsics"][row], "front_near": float(cam["near"]),
                "front_far": float(cam["far"]), "gripper_open": True,
                "tcp_pose": np.array([0.3, 0.0, 1.1, 1.0, 0.0, 0.0, 0.0])}


class ServerTest(Fixture):
    def test_batches_simultaneous_requests_and_isolates_a_bad_one(self):
        engine = serve.Engine(self.ckpt)
        obs = observation(self.data)
        bad = dict(obs)
        del bad["front_depth"]

        async def run():
            return await asyncio.gather(engine.infer(obs, "pick up the red box", 0),
                                        engine.infer(obs, "pick up the red box", 0),
                                        engine.infer(bad, "pick up the red box", 0),
                                        return_exceptions=True)
        a, b, c = asyncio.run(run())
        self.assertEqual(engine.batches, [3])
        np.testing.assert_allclose(a["position"], b["position"], atol=1e-6)  # float32 batch
        self.assertIsInstance(c, KeyError)
        self.assertIn("front_depth", str(c))

    def test_two_concurrent_connections(self):
        import websockets
        proc = subprocess.Popen([sys.executable, "-m", "rvt2mini.serve", "--checkpoint", self.ckpt,
                                 "--port", "0"], env=ENV, stdout=subprocess.PIPE, text=True)
        try:
            line = proc.stdout.readline()
            self.assertIn("listening on ws://", line)
            url = line.split()[-1]
            obs = observation(self.data)

            async def client(instruction):
                async with websockets.connect(url, max_size=None) as ws:
                    meta = policy_server.unpackb(await ws.recv())
                    for msg in ({"type": "reset_episode"},
                                {"type": "reset_skill", "instruction": instruction}):
                        await ws.send(policy_server.packb(msg))
                        self.assertEqual(policy_server.unpackb(await ws.recv()), {"ok": True})
                    replies = []
                    for _ in range(2):
                        await ws.send(policy_server.packb(
                            {"type": "act", "instruction": instruction, "observation": obs}))
                        replies.append(policy_server.unpackb(await ws.recv()))
                    return meta, replies

            async def both():
                return await asyncio.gather(client("pick up the red box"),
                                            client("pick up the red box"))
            results = asyncio.run(both())
            for meta, replies in results:
                self.assertEqual(meta["protocol_version"], 1)
                self.assertEqual(meta["policy"], "rvt2-mini")
                self.assertIn("front_depth", meta["observation_keys"])
                for r in replies:
                    self.assertEqual(r["tcp_pose"].shape, (7,))
                    self.assertAlmostEqual(float(np.linalg.norm(r["tcp_pose"][3:])), 1, places=6)
                    self.assertEqual(r["goal_pose"].shape, (7,))
                    self.assertIsInstance(r["gripper_open"], bool)
            # Same observation, same step: both connections get the same action.
            np.testing.assert_allclose(results[0][1][0]["tcp_pose"], results[1][1][0]["tcp_pose"],
                                       atol=1e-6)
        finally:
            proc.terminate()
            proc.wait(timeout=30)
            proc.stdout.close()


class EvalTest(Fixture):
    """The real evaluator (decobench eval --policy remote:...) over loopback."""

    def start(self, *args):
        proc = subprocess.Popen([sys.executable, *args], env=ENV, stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL, text=True)
        line = proc.stdout.readline()
        self.addCleanup(lambda: (proc.terminate(), proc.wait(timeout=30), proc.stdout.close()))
        self.assertIn("listening on ws://", line)
        return line.split()[-1]

    def evaluate(self, url, episodes, name):
        cli = os.environ.get("DECOBENCH_CLI", os.path.join(ROOT, "build", "decobench"))
        out = os.path.join(self.tmp.name, name)
        r = subprocess.run([cli, "eval", "--policy", f"remote:{url}?retries=0",
                            "--policy-name", "rvt2-mini", "--tasks", "open_drawer", "--deco", "off",
                            "--episodes", str(episodes), "--seeds", "1", "--first-seed", "1000",
                            "--workers", "1", "--skill-budget", "3", "--out", out,
                            "--tables", os.path.join(out, "tables")],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        with open(os.path.join(out, "episodes.jsonl")) as f:
            return [json.loads(line) for line in f if line.strip()]

    def test_answers_a_real_episode(self):
        url = self.start("-m", "rvt2mini.serve", "--checkpoint", self.ckpt, "--port", "0")
        records = self.evaluate(url, 1, "episode")
        self.assertEqual(len(records), 1)
        self.assertGreaterEqual(records[0]["keyframes"], 1, records[0])
        self.assertFalse(records[0].get("failure_reason", "").startswith("policy_error"),
                         records[0])

    def test_server_exception_fails_only_its_episode(self):
        url = self.start("-m", "rvt2mini.serve", "--checkpoint", self.ckpt, "--port", "0",
                         "--fault", "error", "--fault-episode", "1")
        records = self.evaluate(url, 2, "fault")
        self.assertEqual(len(records), 2)
        reason = records[0]["failure_reason"]
        self.assertRegex(reason, r"^policy_error: error: .*server error: .*fault injection")
        self.assertIn("Traceback", reason)
        self.assertFalse(records[1].get("failure_reason", "").startswith("policy_error"),
                         records[1])
        self.assertGreaterEqual(records[1]["keyframes"], 1)

    def test_wrong_protocol_version_is_named(self):
        code = ("import policy_server\n"
                "class P(policy_server.Policy):\n"
                "    def metadata(self):\n"
                "        return {'protocol_version': 2}\n"
                "policy_server.main(lambda args: P, argv=['--port', '0'])\n")
        url = self.start("-c", code)
        records = self.evaluate(url, 1, "version")
        self.assertIn("protocol_version", records[0]["failure_reason"])
        self.assertIn("malformed", records[0]["failure_reason"])


if __name__ == "__main__":
    unittest.main()
