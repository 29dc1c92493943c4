"""Latency bench of the rvt2mini server: `act` per keyframe, on real dataset observations.

  PYTHONPATH=scripts/python python3 -m rvt2mini.bench --checkpoint CKPT_DIR/last.pt \
      --data out/trainset/atomic [--acts 40] [--out results/perf_neural.md]

Measures (1) the model side alone (point-cloud fusion, rendering, forward pass, decoding: what
`act` costs inside the server), (2) the round trip of one act through the server over loopback
(msgpack + WebSocket, the observation keys the policy asks for), (3) two clients acting at the same
time (what the evaluator's two workers do), with the batch sizes the server ran. Writes a markdown
table to --out (and stdout).
"""

import argparse
import asyncio
import os
import platform
import subprocess
import sys
import time

import numpy as np
import torch

from . import core, serve
from .runtime import set_threads

import dataset_reader  # noqa: E402
import policy_server  # noqa: E402


def observations(folder: str, count: int):
    """Live-style observations (the protocol's keys) from the first image rows of the datasets."""
    out = []
    datasets = dataset_reader.open_folder(folder)
    while len(out) < count:
        added = False
        for ds in datasets:
            for d in ds.demos():
                r = len(out) % max(d.num_image_rows(), 1)
                if d.num_image_rows() == 0:
                    continue
                frame = d.image_frame_index[r]
                obs = {"cameras": ds.camera_names,
                       "gripper_open": bool(d.obs("gripper_open")[frame]),
                       "tcp_pose": np.asarray(d.obs("tcp_pose")[frame], np.float64),
                       "instruction": d.instruction}
                for name in ds.camera_names:
                    cam = ds.cameras[name]
                    obs.update({f"{name}_rgb": d.rgb(name, r), f"{name}_depth": d.depth(name, r),
                                f"{name}_intrinsics": cam.intrinsics,
                                f"{name}_extrinsics": d.extrinsics(name, r),
                                f"{name}_near": cam.near, f"{name}_far": cam.far})
                out.append(obs)
                added = True
                if len(out) >= count:
                    return out
                break
        if not added:
            raise ValueError(f"{folder}: no demonstration with images")
    return out


def stats(ms):
    a = np.asarray(ms)
    return f"{np.median(a):.1f} | {np.percentile(a, 90):.1f} | {a.min():.1f}"


async def _client(url, obs_list, keys, timings, batches, server_ms=None):
    import websockets
    async with websockets.connect(url, max_size=None, compression=None) as ws:
        await ws.recv()
        for obs in obs_list:
            await ws.send(policy_server.packb({"type": "reset_skill",
                                               "instruction": obs["instruction"]}))
            await ws.recv()
            msg = policy_server.packb({"type": "act", "instruction": obs["instruction"],
                                       "observation": {k: obs[k] for k in keys}})
            t0 = time.perf_counter()
            await ws.send(msg)
            reply = policy_server.unpackb(await ws.recv())
            timings.append((time.perf_counter() - t0) * 1000)
            batches.append(reply["server_timing"]["batch"])
            if server_ms is not None:
                server_ms.append(reply["server_timing"]["act_ms"])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="rvt2mini act latency bench")
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--data", required=True, help="atomic datasets (observations to act on)")
    p.add_argument("--acts", type=int, default=40)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default="", help="markdown file to write")
    args = p.parse_args(argv)
    set_threads(args.threads)
    obs_list = observations(args.data, args.acts)
    engine = serve.Engine(args.checkpoint, args.threads)
    keys = engine.observation_keys()
    model_ms, model_cpu_ms = [], []
    for obs in obs_list:
        t0, c0 = time.perf_counter(), time.thread_time()
        engine._forward([(obs, obs["instruction"], 0, None)])
        model_ms.append((time.perf_counter() - t0) * 1000)
        model_cpu_ms.append((time.thread_time() - c0) * 1000)
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    proc = subprocess.Popen([sys.executable, "-m", "rvt2mini.serve", "--checkpoint",
                             args.checkpoint, "--port", "0", "--threads", str(args.threads)],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        url = proc.stdout.readline().split()[-1]
        one: list = []
        server_ms: list = []
        asyncio.run(_client(url, obs_list, keys, one, [], server_ms))
        two_a: list = []
        two_b: list = []
        batches: list = []

        async def both():
            await asyncio.gather(_client(url, obs_list, keys, two_a, batches),
                                 _client(url, obs_list[::-1], keys, two_b, batches))
        asyncio.run(both())
    finally:
        proc.stdout.close()
        proc.terminate()
        proc.wait(timeout=30)
    _, _, state = core.load_checkpoint(args.checkpoint)
    msg_mb = len(policy_server.packb({k: obs_list[0][k] for k in keys})) / 2 ** 20
    load = os.getloadavg()[0]
    lines = [
        "# rvt2mini: act latency",
        "",
        f"Produced by `PYTHONPATH=scripts/python python3 -m rvt2mini.bench --checkpoint "
        f"{args.checkpoint} --data {args.data} --acts {args.acts} --threads {args.threads}"
        f"{' --out ' + args.out if args.out else ''}` on {platform.node() or 'this machine'}, "
        f"{os.cpu_count()} cores, torch {torch.__version__}, {args.threads} torch thread(s), load "
        f"average {load:.1f} at the end (other jobs running: figures are upper bounds).",
        "",
        f"Checkpoint: step {state.get('step')}, trained {state.get('train_seconds', 0) / 60:.1f} "
        f"min on {state.get('num_samples')} samples; views "
        f"{engine.ctx.cfg.resolution}x{engine.ctx.cfg.resolution}, "
        f"{sum(p.numel() for p in engine.model.parameters()) / 1e6:.2f} M parameters. "
        f"One act request: {msg_mb:.2f} MiB ({len(keys)} observation keys).",
        "",
        "| measured, per act (ms) | median | p90 | min |",
        "|---|---|---|---|",
        f"| model side (fusion, rendering, forward, decoding), batch 1, wall | {stats(model_ms)} |",
        f"| the same, CPU time of the thread (independent of the load) | {stats(model_cpu_ms)} |",
        f"| one client, inside the server (queue, fusion, rendering, forward) | {stats(server_ms)} |",
        f"| one client, round trip over loopback | {stats(one)} |",
        f"| two clients at once, round trip | {stats(two_a + two_b)} |",
        "",
        f"With two clients, {100 * np.mean(np.asarray(batches) == 2):.0f} % of the acts ran in a "
        f"batch of two. Target: median act <= 150 ms per keyframe -> "
        f"{'met' if np.median(one) <= 150 else 'NOT met'} ({np.median(one):.1f} ms).",
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        tmp = args.out + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
