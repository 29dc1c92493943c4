"""Batches, losses, decoding and checkpoints of rvt2mini (shared by train, serve and tests)."""

import io
import os
from typing import Dict, List

import numpy as np
import torch
import torch.nn.functional as F

from . import geometry
from .data import Sample
from .language import Vocabulary
from .model import ModelConfig, RVT2Mini
from .render import render, world_to_pixels

CHECKPOINT_FORMAT = "rvt2mini-checkpoint"
CHECKPOINT_VERSION = 1
HEAT_SIGMA = 1.5  # pixels, the Gaussian of the target heat maps
MAX_KEYFRAME_INPUT = 20


class CheckpointError(ValueError):
    """A checkpoint is unreadable or lacks a field; the message names the file and the field."""


class Context:
    """What a batch needs besides the samples: vocabulary, workspace cube, model config."""

    def __init__(self, vocab: Vocabulary, centre: np.ndarray, half: float, cfg: ModelConfig):
        self.vocab = vocab
        self.centre = np.asarray(centre, np.float64)
        self.half = float(half)
        self.cfg = cfg
        self.centre_t = torch.tensor(self.centre, dtype=torch.float32)
        self.rot_frame = geometry.rotation_frame(cfg.rot_axis)


def proprio(gripper_open: float, keyframe_index: int) -> List[float]:
    return [2.0 * gripper_open - 1.0, min(keyframe_index, MAX_KEYFRAME_INPUT) / 10.0, 1.0]


def inputs(ctx: Context, clouds, colours, instructions, grips, keyframes):
    """Model inputs of a batch: views, word ids, proprioception."""
    views = render([torch.from_numpy(np.ascontiguousarray(c)) for c in clouds],
                   [torch.from_numpy(np.ascontiguousarray(c)) for c in colours],
                   ctx.centre_t, ctx.half, ctx.cfg.resolution)
    words = torch.tensor([ctx.vocab.encode(t, ctx.cfg.max_words) for t in instructions])
    prop = torch.tensor([proprio(g, k) for g, k in zip(grips, keyframes)], dtype=torch.float32)
    return views, words, prop


def make_batch(ctx: Context, samples: List[Sample], rng: np.random.Generator,
               augment: bool, max_yaw: float = np.pi / 8, max_shift: float = 0.1) -> Dict:
    """Inputs and targets of `samples`, with the SE(3) augmentation when `augment` (redrawn
    until the targets stay inside the workspace cube, at most 10 times)."""
    clouds, cols, targets, goals, quats = [], [], [], [], []
    shift = np.full(3, max_shift)
    for s in samples:
        pts, tgt = s.points, np.stack([s.target[:3], s.goal[:3]])
        q = np.stack([s.target[3:7], s.goal[3:7]])
        if augment:
            for _ in range(10):
                p2, t2, q2 = geometry.augment(pts, tgt, q, ctx.centre, rng, max_yaw, shift)
                if np.all(np.abs(t2 - ctx.centre) < ctx.half * 0.98):
                    pts, tgt, q = p2, t2, q2
                    break
        if len(ctx.cfg.half_turn_axis):
            q = np.stack([geometry.canonical_half_turn(x, ctx.cfg.half_turn_axis) for x in q])
        clouds.append(pts)
        cols.append(s.colours)
        targets.append(tgt[0])
        goals.append(tgt[1])
        quats.append(q)
    views, words, prop = inputs(ctx, clouds, cols, [s.instruction for s in samples],
                                [s.gripper_open for s in samples],
                                [s.keyframe_index for s in samples])
    pos = torch.tensor(np.stack([targets, goals], axis=1), dtype=torch.float32)  # (B, 2, 3)
    uv, _ = world_to_pixels(pos, ctx.centre_t, ctx.half, ctx.cfg.resolution)      # (B, 2, V, 2)
    n = ctx.cfg.rot_bins
    f = ctx.rot_frame
    rot = torch.tensor(np.stack([[geometry.quat_to_bins(q[0], n, f),      # (B, 2, 3)
                                  geometry.quat_to_bins(q[1], n, f)] for q in quats]))
    return {"views": views, "words": words, "proprio": prop, "uv": uv, "rot": rot,
            "grip": torch.tensor([int(s.target[7] > 0.5) for s in samples]),
            "ignore": torch.tensor([int(s.ignore_collisions) for s in samples])}


def heat_targets(uv: torch.Tensor, res: int) -> torch.Tensor:
    """Normalised Gaussian heat maps (B, H, V, res, res) around continuous pixels uv (B, H, V, 2)."""
    grid = torch.arange(res, dtype=torch.float32)
    dc = (grid.view(1, 1, 1, 1, res) - uv[..., 0][..., None, None]) ** 2
    dr = (grid.view(1, 1, 1, res, 1) - uv[..., 1][..., None, None]) ** 2
    g = torch.exp(-(dc + dr) / (2 * HEAT_SIGMA ** 2))
    return g / g.sum(dim=(-2, -1), keepdim=True).clamp_min(1e-12)


def losses(model: RVT2Mini, batch: Dict) -> Dict[str, torch.Tensor]:
    """The training losses (cross entropies) of a batch; teacher forcing: the rotation heads read
    the features at the true pixels, as RVT trains them."""
    heat, feats = model.encode(batch["views"], batch["words"], batch["proprio"])
    res = model.cfg.resolution
    target = heat_targets(batch["uv"], res)
    logp = F.log_softmax(heat.flatten(-2), dim=-1)
    heat_loss = -(target.flatten(-2) * logp).sum(-1)          # (B, 2, V)
    rot, grip, ign, goal_rot = model.heads(feats, batch["uv"][:, 0], batch["uv"][:, 1])
    n = model.cfg.rot_bins
    rot_loss = F.cross_entropy(rot.reshape(-1, n), batch["rot"][:, 0].reshape(-1))
    goal_rot_loss = F.cross_entropy(goal_rot.reshape(-1, n), batch["rot"][:, 1].reshape(-1))
    out = {"trans": heat_loss[:, 0].mean() * 3, "goal_trans": heat_loss[:, 1].mean() * 3,
           "rot": rot_loss * 3, "goal_rot": goal_rot_loss * 3,
           "grip": F.cross_entropy(grip, batch["grip"]),
           "ignore": F.cross_entropy(ign, batch["ignore"])}
    out["total"] = sum(out.values())
    return out


def decode_position(logp: torch.Tensor, ctx: Context) -> np.ndarray:
    """The 3-D point whose projections have the highest summed log-probability over the views
    (logp (V, R, R) for top, front, side), refined by a soft arg-max over its 3 x 3 x 3
    neighbourhood."""
    res = ctx.cfg.resolution
    top, front, side = logp[0], logp[1], logp[2]   # top[y, x], front[z, y], side[z, x]
    score = top.t()[:, :, None] + front.t()[None, :, :] + side.t()[:, None, :]   # [x, y, z]
    flat = int(torch.argmax(score))
    ix, iy, iz = flat // (res * res), (flat // res) % res, flat % res
    lo = [max(i - 1, 0) for i in (ix, iy, iz)]
    win = score[lo[0]:ix + 2, lo[1]:iy + 2, lo[2]:iz + 2]
    w = torch.softmax(win.flatten(), 0).view(win.shape)
    idx = [torch.arange(lo[a], lo[a] + win.shape[a], dtype=torch.float32) for a in range(3)]
    sub = [float((w.sum(dim=tuple(b for b in range(3) if b != a)) * idx[a]).sum())
           for a in range(3)]
    n = (np.array(sub) + 0.5) / res * 2 - 1
    return ctx.centre + n * ctx.half


@torch.no_grad()
def predict(model: RVT2Mini, ctx: Context, views, words, prop) -> List[Dict]:
    """The decoded keyframe action and goal pose of each batch element."""
    heat, feats = model.encode(views, words, prop)
    b = heat.shape[0]
    res = ctx.cfg.resolution
    logp = F.log_softmax(heat.flatten(-2), dim=-1).view(heat.shape)   # (B, 2, V, R, R)
    positions = np.stack([[decode_position(logp[i, h], ctx) for h in range(2)] for i in range(b)])
    pos_t = torch.tensor(positions, dtype=torch.float32)
    uv, _ = world_to_pixels(pos_t, ctx.centre_t, ctx.half, res)
    rot, grip, ign, goal_rot = model.heads(feats, uv[:, 0], uv[:, 1])
    n = ctx.cfg.rot_bins
    out = []
    for i in range(b):
        q = geometry.bins_to_quat(rot[i].argmax(-1).numpy(), n, ctx.rot_frame)
        gq = geometry.bins_to_quat(goal_rot[i].argmax(-1).numpy(), n, ctx.rot_frame)
        out.append({"position": positions[i, 0], "quaternion": q,
                    "gripper_open": bool(grip[i].argmax() == 1),
                    "ignore_collisions": bool(ign[i].argmax() == 1),
                    "goal_position": positions[i, 1], "goal_quaternion": gq})
    return out


# ---- checkpoints --------------------------------------------------------------------------------

def save_checkpoint(path: str, model: RVT2Mini, ctx: Context, extra: Dict) -> None:
    """Writes the checkpoint atomically (temporary file, fsync, rename)."""
    state = {"format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION,
             "model_config": ctx.cfg.to_dict(), "vocabulary": ctx.vocab.tokens,
             "workspace_centre": ctx.centre.tolist(), "workspace_half": ctx.half,
             "model": model.state_dict()}
    state.update(extra)
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "wb") as f:
        torch.save(state, f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _field(state: Dict, name: str, path: str, kind):
    if name not in state:
        raise CheckpointError(f"{path}: field '{name}': missing (not an rvt2mini checkpoint of "
                              f"version {CHECKPOINT_VERSION}; retrain with rvt2mini.train)")
    value = state[name]
    if not isinstance(value, kind):
        raise CheckpointError(f"{path}: field '{name}': is a {type(value).__name__}, expected "
                              f"{kind if isinstance(kind, type) else kind[0]}")
    return value


def load_checkpoint(path: str):
    """(model, context, state) of a checkpoint file; CheckpointError naming the file and field."""
    if not os.path.isfile(path):
        raise CheckpointError(f"{path}: no such checkpoint file")
    try:
        with open(path, "rb") as f:
            state = torch.load(io.BytesIO(f.read()), map_location="cpu")
    except Exception as e:  # torch raises many kinds for a truncated or foreign file
        raise CheckpointError(f"{path}: not a readable checkpoint (corrupt or truncated: "
                              f"{type(e).__name__}: {e})") from None
    if not isinstance(state, dict):
        raise CheckpointError(f"{path}: not an rvt2mini checkpoint (holds a {type(state).__name__})")
    fmt = _field(state, "format", path, str)
    if fmt != CHECKPOINT_FORMAT:
        raise CheckpointError(f"{path}: field 'format': is {fmt!r}, expected {CHECKPOINT_FORMAT!r}")
    version = _field(state, "version", path, int)
    if version != CHECKPOINT_VERSION:
        raise CheckpointError(f"{path}: field 'version': is {version}, this code reads version "
                              f"{CHECKPOINT_VERSION} (retrain with rvt2mini.train)")
    cfg_dict = _field(state, "model_config", path, dict)
    try:
        cfg = ModelConfig(**cfg_dict)
    except TypeError as e:
        raise CheckpointError(f"{path}: field 'model_config': {e}") from None
    vocab = Vocabulary(_field(state, "vocabulary", path, list))
    centre = np.asarray(_field(state, "workspace_centre", path, list), np.float64)
    if centre.shape != (3,):
        raise CheckpointError(f"{path}: field 'workspace_centre': {len(centre)} numbers, expected 3")
    half = float(_field(state, "workspace_half", path, float))
    model = RVT2Mini(cfg)
    try:
        model.load_state_dict(_field(state, "model", path, dict))
    except RuntimeError as e:
        raise CheckpointError(f"{path}: field 'model': does not fit the model_config ({e})") from None
    model.eval()
    return model, Context(vocab, centre, half, cfg), state
