"""Serves an rvt2mini checkpoint over the DeCoBench remote-policy protocol.

  PYTHONPATH=scripts/python python3 -m rvt2mini.serve --checkpoint CKPT_DIR/last.pt [--port 8000]
  build/decobench eval --policy remote:ws://127.0.0.1:8000 --policy-name rvt2-mini ...

The reference server (policy_server.py) does the protocol; this module adds the policy. One
model is loaded; every connection (each evaluator worker opens its own) gets a small per-connection
policy object (instruction, keyframes since the skill started) that hands its observations to a
shared batcher: the requests waiting when the model becomes free are run as one batch in a worker
thread, so simultaneous requests of several workers share a forward pass and the event loop keeps
serving while the model runs.
"""

import argparse
import asyncio
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Dict, List

import numpy as np

from . import core, geometry
from .data import fuse_cameras, subsample
from .runtime import set_threads

import policy_server  # noqa: E402  (scripts/python, put on sys.path by the package)

PER_CAMERA_KEYS = ("rgb", "depth", "intrinsics", "extrinsics", "near", "far")


def observation_cloud(obs: Dict, cameras: List[str], rng: np.random.Generator):
    """The fused point cloud of an observation, exactly as training fuses the datasets' frames."""
    views = []
    for name in cameras:
        def get(key):
            field = f"{name}_{key}"
            if field not in obs:
                raise KeyError(f"observation field '{field}' missing (the checkpoint was trained "
                               f"on cameras {cameras})")
            return obs[field]
        views.append({"rgb": np.asarray(get("rgb")), "depth": np.asarray(get("depth"), np.float32),
                      "intrinsics": np.asarray(get("intrinsics"), np.float64),
                      "extrinsics": np.asarray(get("extrinsics"), np.float64),
                      "near": float(get("near")), "far": float(get("far"))})
    pts, cols = fuse_cameras(views)
    return subsample(pts, cols, rng)


class Engine:
    """The one model in memory and the batcher of the requests of every connection."""

    def __init__(self, checkpoint: str, threads: int = 1, max_batch: int = 8):
        set_threads(threads)
        self.model, self.ctx, state = core.load_checkpoint(checkpoint)
        self.cameras = list(state.get("camera_names") or
                            ["front", "left_shoulder", "right_shoulder", "wrist"])
        self.max_batch = max_batch
        self.queue: asyncio.Queue = None
        self.pool = ThreadPoolExecutor(max_workers=1)
        self.batches: List[int] = []  # size of every batch run (for tests and the bench)
        self.step = state.get("step")

    def observation_keys(self) -> List[str]:
        extra = ["tcp_pose"] if len(self.ctx.cfg.half_turn_axis) else []
        return ["cameras", "gripper_open"] + extra + [f"{c}_{k}" for c in self.cameras
                                                      for k in PER_CAMERA_KEYS]

    async def infer(self, obs: Dict, instruction: str, keyframe_index: int) -> Dict:
        if self.queue is None:
            self.queue = asyncio.Queue()
            asyncio.get_running_loop().create_task(self._run())
        future = asyncio.get_running_loop().create_future()
        await self.queue.put((obs, instruction, keyframe_index, future))
        return await future

    def _forward(self, items) -> List:
        """Preprocessing and one batched forward pass (in the worker thread). An item whose
        observation is bad gets its exception; the others still get their actions."""
        results: List = [None] * len(items)
        good = []
        clouds, cols, texts, grips, keys = [], [], [], [], []
        for i, (obs, text, k, _) in enumerate(items):
            try:
                rng = np.random.default_rng(0)  # the same subset for the same observation
                p, c = observation_cloud(obs, self.cameras, rng)
                grips.append(float(bool(obs["gripper_open"])))
            except Exception as e:  # noqa: BLE001  (reported to that connection only)
                results[i] = e
                continue
            good.append(i)
            clouds.append(p)
            cols.append(c)
            texts.append(text)
            keys.append(k)
        if good:
            views, words, prop = core.inputs(self.ctx, clouds, cols, texts, grips, keys)
            for i, out in zip(good, core.predict(self.model, self.ctx, views, words, prop)):
                out["batch"] = len(good)
                results[i] = out
        return results

    async def _run(self) -> None:
        loop = asyncio.get_running_loop()
        while True:
            items = [await self.queue.get()]
            while not self.queue.empty() and len(items) < self.max_batch:
                items.append(self.queue.get_nowait())
            self.batches.append(len(items))
            try:
                results = await loop.run_in_executor(self.pool, self._forward, items)
            except Exception as e:  # noqa: BLE001
                results = [e] * len(items)
            for (_, _, _, future), r in zip(items, results):
                if future.cancelled():
                    continue
                if isinstance(r, Exception):
                    future.set_exception(r)
                else:
                    future.set_result(r)


class RVT2MiniPolicy:
    """The per-connection state: instruction and keyframes since the skill started."""

    name = "rvt2-mini"

    def __init__(self, engine: Engine):
        self.engine = engine
        self.observation_keys = engine.observation_keys()
        self.instruction = ""
        self.keyframes = 0

    def metadata(self) -> Dict:
        return {"model": "rvt2mini", "checkpoint_step": self.engine.step}

    def reset_episode(self) -> None:
        self.instruction, self.keyframes = "", 0

    def reset(self, instruction: str) -> None:
        self.instruction, self.keyframes = instruction, 0

    async def act(self, observation: Dict) -> Dict:
        t0 = time.perf_counter()
        out = await self.engine.infer(observation, self.instruction, self.keyframes)
        self.keyframes += 1
        q, gq = out["quaternion"], out["goal_quaternion"]
        if len(self.engine.ctx.cfg.half_turn_axis):  # trained on one of each half-turn pair
            if "tcp_pose" not in observation:
                raise KeyError("observation field 'tcp_pose' missing (this checkpoint answers "
                               "the half turn nearer the current TCP orientation)")
            current = np.asarray(observation["tcp_pose"], np.float64)[3:7]
            q = geometry.nearer_half_turn(q, current)
            gq = geometry.nearer_half_turn(gq, current)
        pose = np.concatenate([out["position"], q]).astype(np.float64)
        goal = np.concatenate([out["goal_position"], gq]).astype(np.float64)
        return {"tcp_pose": pose, "gripper_open": out["gripper_open"],
                "ignore_collisions": out["ignore_collisions"],
                # The demonstrator's contact moves are straight lines; the rest may be planned.
                "motion": "linear" if out["ignore_collisions"] else "auto",
                "goal_pose": goal,
                "server_timing": {"act_ms": (time.perf_counter() - t0) * 1000,
                                  "batch": out["batch"]}}


def make_factory(args):
    try:
        engine = Engine(args.checkpoint, args.threads, args.max_batch)
    except core.CheckpointError as e:
        sys.exit(f"rvt2mini.serve: {e}")
    print(f"rvt2mini.serve: {args.checkpoint} (step {engine.step}), cameras "
          f"{', '.join(engine.cameras)}", file=sys.stderr, flush=True)
    return lambda: RVT2MiniPolicy(engine)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="Serve an rvt2mini checkpoint (remote protocol)")
    parser.add_argument("--checkpoint", required=True, help="checkpoint file (CKPT_DIR/last.pt)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--max-batch", type=int, default=8, help="largest batch of requests")
    policy_server.main(make_factory, parser, argv)


if __name__ == "__main__":
    main()
