"""The network: RVT-2's multi-view transformer, reduced in size for a 2-core CPU.

views (B, V, C, R, R) --patchify--> tokens per view --within-view attention--> joint attention
with the instruction's tokens (own word encoder) and a proprioception token --> per view:
translation heat maps for the next keyframe and for the skill's goal (each token's patch of logits),
and from the tokens at the heat maps' peaks: Euler-angle bins, gripper
open, ignore collisions (next keyframe) and Euler-angle bins of the goal.
"""

from dataclasses import asdict, dataclass
from typing import Tuple

import torch
import torch.nn as nn
import torch.nn.functional as F

from .render import CHANNELS


@dataclass
class ModelConfig:
    vocab_size: int
    resolution: int = 96
    patch: int = 12
    dim: int = 128
    heads: int = 4
    view_layers: int = 2
    joint_layers: int = 2
    text_layers: int = 1
    max_words: int = 24
    rot_bins: int = 72
    proprio: int = 3
    # The TCP-frame direction that is the Euler angles' x axis (geometry.rotation_frame); the
    # default (1, 0, 0) is the plain TCP frame (checkpoints before this field).
    rot_axis: Tuple[float, float, float] = (1.0, 0.0, 0.0)
    # Empty: targets as demonstrated. A world direction: every target orientation is replaced by
    # the one of it and its half turn about the approach axis whose x axis points along it
    # (geometry.canonical_half_turn); the server then answers the one nearer the current TCP.
    half_turn_axis: Tuple[float, ...] = ()

    def to_dict(self):
        d = asdict(self)
        d["rot_axis"] = [float(v) for v in self.rot_axis]
        d["half_turn_axis"] = [float(v) for v in self.half_turn_axis]
        return d


def _layer(dim: int, heads: int) -> nn.TransformerEncoderLayer:
    return nn.TransformerEncoderLayer(dim, heads, dim * 2, dropout=0.0, batch_first=True,
                                      norm_first=True)


class RVT2Mini(nn.Module):
    NUM_VIEWS = 3
    HEATMAPS = 2  # 0: next keyframe, 1: the skill's goal (last keyframe)

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.cfg = cfg
        d, r, p = cfg.dim, cfg.resolution, cfg.patch
        self.grid = r // p
        tokens_per_view = self.grid * self.grid
        self.patch_embed = nn.Conv2d(CHANNELS, d, kernel_size=p, stride=p)
        self.view_pos = nn.Parameter(torch.zeros(self.NUM_VIEWS, tokens_per_view, d))
        self.word_embed = nn.Embedding(cfg.vocab_size, d, padding_idx=0)
        self.word_pos = nn.Parameter(torch.zeros(cfg.max_words, d))
        self.text = nn.ModuleList([_layer(d, cfg.heads) for _ in range(cfg.text_layers)])
        self.proprio = nn.Linear(cfg.proprio, d)
        self.view_blocks = nn.ModuleList([_layer(d, cfg.heads) for _ in range(cfg.view_layers)])
        self.joint_blocks = nn.ModuleList([_layer(d, cfg.heads) for _ in range(cfg.joint_layers)])
        self.norm = nn.LayerNorm(d)
        # Heat maps straight from the tokens (each token's patch of logits, pixel-shuffled), not
        # RVT-2's convolutional upsampler: per-pixel layers on 3 x 96 x 96 pixels per sample
        # cost seconds per batch on this CPU.
        self.up = nn.Linear(d, self.HEATMAPS * p * p)
        # A learned prior over each view's pixels (where targets usually are), added to the
        # logits: it takes the bulk of the heat-map loss in the first steps, so the tokens learn
        # the scene- and instruction-dependent part. Not in RVT-2.
        self.heat_prior = nn.Parameter(torch.zeros(self.HEATMAPS, self.NUM_VIEWS, r, r))
        feat = self.NUM_VIEWS * d + d + d
        self.action_head = nn.Sequential(nn.Linear(feat, 256), nn.ReLU(),
                                         nn.Linear(256, 3 * cfg.rot_bins + 2 + 2))
        self.goal_head = nn.Sequential(nn.Linear(feat, 256), nn.ReLU(),
                                       nn.Linear(256, 3 * cfg.rot_bins))
        nn.init.normal_(self.view_pos, std=0.02)
        nn.init.normal_(self.word_pos, std=0.02)

    def encode(self, views: torch.Tensor, words: torch.Tensor, proprio: torch.Tensor):
        """Heat-map logits (B, 2, V, R, R) and the features the rotation heads read."""
        cfg = self.cfg
        b, nv = views.shape[:2]
        r, p, g = cfg.resolution, cfg.patch, self.grid
        x = self.patch_embed(views.flatten(0, 1))                   # (B V, d, g, g)
        x = x.flatten(2).transpose(1, 2).reshape(b, nv, g * g, -1) + self.view_pos
        w = self.word_embed(words) + self.word_pos[: words.shape[1]]
        pad = words == 0
        pad = pad & ~pad.all(dim=1, keepdim=True)  # an empty instruction attends to its padding
        for layer in self.text:
            w = layer(w, src_key_padding_mask=pad)
        x = x.flatten(0, 1)
        for layer in self.view_blocks:
            x = layer(x)
        x = x.reshape(b, nv * g * g, -1)
        prop = self.proprio(proprio).unsqueeze(1)
        seq = torch.cat([w, prop, x], dim=1)
        keep = torch.cat([pad, torch.zeros(b, 1 + nv * g * g, dtype=torch.bool)], dim=1)
        for layer in self.joint_blocks:
            seq = layer(seq, src_key_padding_mask=keep)
        seq = self.norm(seq)
        lw = words.shape[1]
        text_feat = seq[:, :lw].masked_fill(pad.unsqueeze(-1), -1e4).max(dim=1).values
        tokens = seq[:, lw + 1:].reshape(b, nv, g, g, -1)            # (B, V, g, g, d)
        heat = self.up(tokens).view(b, nv, g, g, self.HEATMAPS, p, p)
        heat = heat.permute(0, 4, 1, 2, 5, 3, 6).reshape(b, self.HEATMAPS, nv, r, r)
        heat = heat + self.heat_prior
        global_feat = tokens.flatten(1, 3).max(dim=1).values
        return heat, {"tokens": tokens, "global": global_feat,
                      "text": text_feat}

    def _gather(self, feats, uv: torch.Tensor) -> torch.Tensor:
        """Per view, the token of pixel uv (B, V, 2) [col, row], plus the global and text
        features: (B, feat)."""
        cfg = self.cfg
        b, nv = uv.shape[:2]
        col = uv[..., 0].round().long().clamp(0, cfg.resolution - 1)
        row = uv[..., 1].round().long().clamp(0, cfg.resolution - 1)
        bi = torch.arange(b).unsqueeze(1).expand(b, nv)
        vi = torch.arange(nv).unsqueeze(0).expand(b, nv)
        tok = feats["tokens"][bi, vi, row // cfg.patch, col // cfg.patch]       # (B, V, d)
        return torch.cat([tok.flatten(1), feats["global"], feats["text"]], dim=1)

    def heads(self, feats, action_uv: torch.Tensor, goal_uv: torch.Tensor):
        """Rotation bins (B, 3, bins), gripper (B, 2), collision (B, 2) logits of the next keyframe
        at its pixels, and the goal's rotation bins (B, 3, bins) at the goal's pixels."""
        n = self.cfg.rot_bins
        a = self.action_head(self._gather(feats, action_uv))
        g = self.goal_head(self._gather(feats, goal_uv))
        return (a[:, : 3 * n].view(-1, 3, n), a[:, 3 * n: 3 * n + 2], a[:, 3 * n + 2:],
                g.view(-1, 3, n))
