#!/usr/bin/env python3
"""Reference policy server of the DeCoBench remote-policy protocol (docs/remote_policy.md).

The evaluator connects with `decobench eval --policy remote:ws://HOST:PORT` and drives the
policy over a WebSocket with msgpack messages (the openpi convention). To serve your own model,
adapt one class: `Policy` below (`reset(instruction)` and `act(observation)`), or write your own
class with the same methods and hand a factory to `main()` / `serve()` (as
nearest_demo_policy.py does).

  policy_server.py [--host 127.0.0.1] [--port 8000]      serve the template policy
  policy_server.py --port 0                              any free port (printed on stdout)

The server prints one line "policy_server: listening on ws://HOST:PORT" once it accepts
connections, answers GET /healthz with 200, and serves each connection with a fresh policy
object from the factory.

Fault injection, for tests of the client: --fault MODE makes act number --fault-act (1-based,
default 1) of episode number --fault-episode (1-based, counting reset_episode messages over all
connections, default 1) misbehave once:
  close        close the connection instead of answering
  drop         abort the TCP connection (no close frame)
  sleep        answer only after --fault-sleep seconds (default 30)
  malformed    answer bytes that are not msgpack
  wrong_shape  answer a tcp_pose with 6 numbers
  error        raise inside act: the server sends the traceback as a text frame and closes

Needs only Debian's python3-websockets (10.x), python3-msgpack and python3-numpy.
"""

import argparse
import asyncio
import http
import inspect
import sys
import traceback

try:
    import msgpack
    import numpy as np
    import websockets
    import websockets.exceptions
except ImportError as e:  # pragma: no cover
    sys.exit(f"policy_server.py: needs websockets, msgpack and numpy ({e}); "
             "apt-get install python3-websockets python3-msgpack python3-numpy")

PROTOCOL = "decobench-remote"
PROTOCOL_VERSION = 1
FAULTS = ("none", "close", "drop", "sleep", "malformed", "wrong_shape", "error")


class Policy:
    """The class to adapt: one instance per connection (i.e. per evaluator task run).

    reset_episode()        a new episode starts (the scene was reset)
    reset(instruction)     a new skill starts: condition on this instruction
    act(observation)       the next keyframe action (a dict, see below); an `async def act`
                           (any awaitable result) is awaited, e.g. to batch connections

    `observation` is a dict of numpy arrays and scalars (docs/remote_policy.md lists every key):
    per camera <name>_rgb (H, W, 3) uint8, <name>_depth (H, W) float32 metres, <name>_mask
    (H, W) int32 geom ids, <name>_point_cloud (H, W, 3) float32 world frame (NaN = nothing
    seen), <name>_intrinsics (3, 3), <name>_extrinsics (4, 4) camera-to-world (OpenCV axes);
    tcp_pose (7,) x y z qx qy qz qw, gripper_open bool, gripper_open_amount, joint_positions (7,),
    joint_velocities (7,), time; "cameras" lists the camera names.

    act() returns {"tcp_pose": 7 numbers (x y z qx qy qz qw, world frame, unit quaternion),
    "gripper_open": bool, "ignore_collisions": bool (optional), "motion": "auto" | "linear" |
    "planned" (optional), "goal_pose": 7 numbers (optional: where this skill will end)}.

    This template holds the current pose. Replace the bodies with your model.
    """

    name = "template_hold"
    # The observation keys this policy needs (None: all). Fewer keys = smaller messages.
    observation_keys = None

    def reset_episode(self):
        pass

    def reset(self, instruction):
        self.instruction = instruction

    def act(self, observation):
        return {
            "tcp_pose": observation["tcp_pose"],
            "gripper_open": bool(observation["gripper_open"]),
            "ignore_collisions": False,
        }


# ---- msgpack with numpy arrays (openpi's msgpack-numpy layout: bin keys) ------------------------

def _pack_default(obj):
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind not in "biuf":
            raise TypeError(f"cannot send arrays of dtype {obj.dtype}")
        a = np.ascontiguousarray(obj)
        if a.dtype.byteorder == ">":
            a = a.astype(a.dtype.newbyteorder("<"))
        return {b"__ndarray__": True, b"data": a.tobytes(), b"dtype": a.dtype.str,
                b"shape": list(a.shape)}
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"cannot send a {type(obj).__name__}")


def _unpack_hook(obj):
    if b"__ndarray__" in obj:
        return np.ndarray(buffer=obj[b"data"], dtype=np.dtype(obj[b"dtype"]),
                          shape=tuple(obj[b"shape"]))
    return obj


def packb(obj):
    return msgpack.packb(obj, default=_pack_default, use_bin_type=True)


def unpackb(data):
    return msgpack.unpackb(data, object_hook=_unpack_hook, raw=False)


def _apply_mask(data, mask):
    """RFC 6455 unmasking with numpy, 8 bytes at a time. Debian's websockets lacks its C
    speedups module, and the pure-Python fallback dominates the time of a 1.5 MB observation."""
    n = len(data) // 8 * 8
    head = (np.frombuffer(data, np.uint64, n // 8) ^ np.frombuffer(mask * 2, np.uint64)[0]).tobytes()
    return head + bytes(b ^ mask[i % 4] for i, b in enumerate(data[n:]))


try:
    import websockets.speedups  # noqa: F401  (the C version is there: keep it)
except ImportError:
    import websockets.frames
    import websockets.legacy.framing
    websockets.frames.apply_mask = _apply_mask
    websockets.legacy.framing.apply_mask = _apply_mask


# ---- the server --------------------------------------------------------------------------------

class Faults:
    """Counts episodes over all connections and fires the configured fault once."""

    def __init__(self, mode="none", episode=1, act=1, sleep=30.0):
        self.mode, self.episode, self.act, self.sleep = mode, episode, act, sleep
        self.episodes = 0
        self.acts = 0
        self.fired = False

    def new_episode(self):
        self.episodes += 1
        self.acts = 0

    def next_act(self):
        """The fault mode for this act, or "none"."""
        self.acts += 1
        if (self.mode != "none" and not self.fired and self.episodes == self.episode
                and self.acts == self.act):
            self.fired = True
            return self.mode
        return "none"


def _healthz(path, request_headers):
    if path.split("?")[0] == "/healthz":
        return http.HTTPStatus.OK, [("Content-Type", "text/plain")], b"ok\n"
    return None  # go on with the WebSocket handshake


async def _handle(ws, make_policy, faults, log):
    policy = make_policy()
    meta = {"protocol": PROTOCOL, "protocol_version": PROTOCOL_VERSION,
            "policy": getattr(policy, "name", type(policy).__name__)}
    keys = getattr(policy, "observation_keys", None)
    if keys is not None:
        meta["observation_keys"] = list(keys)
    meta.update(getattr(policy, "metadata", lambda: {})())
    await ws.send(packb(meta))
    try:
        async for message in ws:
            if isinstance(message, str):
                raise ValueError("expected binary msgpack messages, got a text frame")
            request = unpackb(message)
            kind = request.get("type") if isinstance(request, dict) else None
            if kind == "reset_episode":
                faults.new_episode()
                policy.reset_episode()
                await ws.send(packb({"ok": True}))
            elif kind == "reset_skill":
                policy.reset(request["instruction"])
                await ws.send(packb({"ok": True}))
            elif kind == "act":
                fault = faults.next_act()
                if fault != "none":
                    log(f"policy_server: fault '{fault}' at episode {faults.episodes} act {faults.acts}")
                if fault == "close":
                    await ws.close(code=1011, reason="fault injection: close")
                    return
                if fault == "drop":
                    ws.transport.abort()
                    return
                if fault == "sleep":
                    await asyncio.sleep(faults.sleep)
                if fault == "malformed":
                    await ws.send(b"\xc1 this is not msgpack")
                    continue
                if fault == "error":
                    raise RuntimeError("fault injection: error inside act")
                reply = policy.act(request["observation"])
                if inspect.isawaitable(reply):  # a policy may batch requests across connections
                    reply = await reply
                if fault == "wrong_shape":
                    reply = dict(reply, tcp_pose=np.asarray(reply["tcp_pose"], np.float64)[:6])
                await ws.send(packb(reply))
            else:
                raise ValueError(f"unknown request type {kind!r}")
    except websockets.exceptions.ConnectionClosed:
        pass
    except Exception:  # protocol convention: the error as a text frame, then close
        text = traceback.format_exc()
        log(text)
        try:
            await ws.send(text)
            await ws.close(code=1011, reason="policy error")
        except websockets.exceptions.ConnectionClosed:
            pass


async def serve(make_policy, host="127.0.0.1", port=8000, faults=None, log=None):
    """Serves `make_policy()` instances until cancelled; prints the listening line."""
    faults = faults or Faults()
    log = log or (lambda text: print(text, file=sys.stderr, flush=True))

    async def handler(ws, path=None):
        await _handle(ws, make_policy, faults, log)

    # No size limit (an observation with point clouds is ~1.5 MB), no compression, and no
    # keep-alive pings: the evaluator does not read the socket while the simulator executes.
    async with websockets.serve(handler, host, port, max_size=None, compression=None,
                                ping_interval=None, process_request=_healthz) as server:
        bound = server.sockets[0].getsockname()[1]
        print(f"policy_server: listening on ws://{host}:{bound}", flush=True)
        await asyncio.Future()


def add_arguments(parser):
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on")
    parser.add_argument("--port", type=int, default=8000, help="port (0: any free port)")
    parser.add_argument("--fault", choices=FAULTS, default="none", help="inject one fault")
    parser.add_argument("--fault-episode", type=int, default=1, help="episode of the fault (1-based)")
    parser.add_argument("--fault-act", type=int, default=1, help="act of the fault (1-based)")
    parser.add_argument("--fault-sleep", type=float, default=30.0, help="seconds of the sleep fault")


def main(make_factory=lambda args: Policy, parser=None, argv=None):
    """Parses the server options (plus any the caller added to `parser`), then serves the
    policies of `make_factory(args)`, a function returning a zero-argument policy factory."""
    parser = parser or argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_arguments(parser)
    args = parser.parse_args(argv)
    faults = Faults(args.fault, args.fault_episode, args.fault_act, args.fault_sleep)
    factory = make_factory(args)
    try:
        asyncio.run(serve(factory, args.host, args.port, faults))
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
