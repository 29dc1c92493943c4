"""Virtual orthographic views of a fused point cloud (RVT's re-rendering, on the CPU with torch).

The workspace is a cube (centre, half side). Three views look along its axes: `top` (down the z
axis), `front` (along x, from the far side) and `side` (along y). A view's image holds, per pixel,
the point nearest the virtual camera: RGB, its depth along the view axis, its xyz in the cube and
an occupancy flag (8 channels, every one in [-1, 1] or {0, 1}).

Pixel layout: view v maps world axes (U[v], W[v]) to (column, row); DEPTH_AXIS[v] is the axis the
view looks along and NEAR_SIGN[v] which end of it is nearest the camera.
"""

from typing import List, Tuple

import warnings

import numpy as np
import torch

VIEWS = ("top", "front", "side")
U_AXIS = (0, 1, 0)      # image column
V_AXIS = (1, 2, 2)      # image row
DEPTH_AXIS = (2, 0, 1)
NEAR_SIGN = (1.0, 1.0, 1.0)  # the camera sits at +z (top), +x (front), +y (side)
CHANNELS = 8


def world_to_pixels(points: torch.Tensor, centre: torch.Tensor, half: float, res: int):
    """Continuous pixel coordinates (..., V, 2) [column, row] of world points (..., 3) in each view
    (pixel centres at integers), and the normalised cube coordinates (..., 3) in [-1, 1]."""
    n = (points - centre) / half
    cols = torch.stack([n[..., a] for a in U_AXIS], dim=-1)
    rows = torch.stack([n[..., a] for a in V_AXIS], dim=-1)
    uv = torch.stack([cols, rows], dim=-1)
    return (uv + 1) * 0.5 * res - 0.5, n


def pixels_to_world(view_uv: List[Tuple[float, float]], centre: np.ndarray, half: float, res: int):
    """Inverse of world_to_pixels for the three views' (column, row) estimates: each world axis
    is the mean of the views that see it."""
    acc = np.zeros(3)
    cnt = np.zeros(3)
    for v, (c, r) in enumerate(view_uv):
        for axis, value in ((U_AXIS[v], c), (V_AXIS[v], r)):
            acc[axis] += (value + 0.5) / res * 2 - 1
            cnt[axis] += 1
    return centre + acc / cnt * half


def render(points_list: List[torch.Tensor], colours_list: List[torch.Tensor], centre: torch.Tensor,
           half: float, res: int) -> torch.Tensor:
    """Renders a batch of point clouds (each (P_i, 3) float world, colours (P_i, 3) uint8) into
    (B, V, CHANNELS, res, res) images."""
    batch = len(points_list)
    nv = len(VIEWS)
    out = torch.zeros(batch * nv * res * res, CHANNELS)
    for b in range(batch):
        p = points_list[b].float()
        rgb = colours_list[b].float() / 127.5 - 1.0
        n = (p - centre) / half
        inside = (n.abs() <= 1.0).all(dim=1)
        n, rgb = n[inside], rgb[inside]
        if n.shape[0] == 0:
            continue
        for v in range(nv):
            col = ((n[:, U_AXIS[v]] + 1) * 0.5 * res).long().clamp(0, res - 1)
            row = ((n[:, V_AXIS[v]] + 1) * 0.5 * res).long().clamp(0, res - 1)
            depth = (1.0 - NEAR_SIGN[v] * n[:, DEPTH_AXIS[v]]) * 0.5  # 0 nearest ... 1 farthest
            flat = ((b * nv + v) * res + row) * res + col
            best = torch.full((res * res,), 2.0)
            local = flat - (b * nv + v) * res * res
            with warnings.catch_warnings():  # "scatter_reduce() is in beta" (torch 1.13)
                warnings.simplefilter("ignore")
                best = best.scatter_reduce(0, local, depth, reduce="amin", include_self=True)
            win = depth <= best[local]
            feats = torch.cat([rgb[win], (depth[win] * 2 - 1).unsqueeze(1), n[win],
                               torch.ones(int(win.sum()), 1)], dim=1)
            out[flat[win]] = feats
    return out.view(batch, nv, res, res, CHANNELS).permute(0, 1, 4, 2, 3).contiguous()
