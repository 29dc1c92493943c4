"""Point clouds from depth and calibration, quaternions, Euler bins and the SE(3) augmentation."""

from typing import Tuple

import numpy as np


def depth_to_points(depth: np.ndarray, intrinsics: np.ndarray, extrinsics: np.ndarray,
                    near: float, far: float) -> Tuple[np.ndarray, np.ndarray]:
    """World points (P, 3) of an (H, W) depth image (metres along the optical axis) and the flat
    pixel indices they come from; pixels at or beyond `far` or before `near` are dropped.

    Pixel (r, c) with depth d is ((c - cx) d / fx, (r - cy) d / fy, d) in the camera frame (OpenCV
    axes); `extrinsics` is camera-to-world (docs/remote_policy.md)."""
    h, w = depth.shape
    d = depth.reshape(-1).astype(np.float32)
    keep = np.nonzero((d < far * 0.9999) & (d > near) & np.isfinite(d))[0]
    d = d[keep]
    rows = (keep // w).astype(np.float32)
    cols = (keep % w).astype(np.float32)
    fx, fy, cx, cy = intrinsics[0, 0], intrinsics[1, 1], intrinsics[0, 2], intrinsics[1, 2]
    cam = np.stack([(cols - cx) * d / fx, (rows - cy) * d / fy, d], axis=1)
    rot = extrinsics[:3, :3].astype(np.float32)
    trans = extrinsics[:3, 3].astype(np.float32)
    return cam @ rot.T + trans, keep


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion x y z w (any leading batch shape)."""
    q = np.asarray(q, np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    m = np.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=-1)
    return m.reshape(q.shape[:-1] + (3, 3))


def matrix_to_quat(m: np.ndarray) -> np.ndarray:
    """Quaternion x y z w (w >= 0) of a 3 x 3 rotation matrix."""
    m = np.asarray(m, np.float64)
    t = np.trace(m)
    if t > 0:
        s = np.sqrt(t + 1.0) * 2
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    q = np.asarray(q)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def matrix_to_euler_xyz(m: np.ndarray) -> np.ndarray:
    """Extrinsic x-y-z Euler angles (radians, each in [-pi, pi)) with R = Rz(c) Ry(b) Rx(a), the
    convention of scipy's 'xyz' that RVT and PerAct discretise."""
    b = np.arcsin(np.clip(-m[2, 0], -1.0, 1.0))
    if abs(m[2, 0]) < 1 - 1e-6:
        a = np.arctan2(m[2, 1], m[2, 2])
        c = np.arctan2(m[1, 0], m[0, 0])
    else:  # gimbal lock: put everything into a
        a = np.arctan2(-m[1, 2], m[1, 1])
        c = 0.0
    return np.array([a, b, c])


def euler_xyz_to_matrix(e: np.ndarray) -> np.ndarray:
    a, b, c = e
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    return rz @ ry @ rx


def rotation_frame(axis) -> np.ndarray:
    """The 3 x 3 rotation C whose first column is the unit vector `axis` (TCP frame): the Euler
    angles are those of R C. x-y-z Euler angles are singular (b = +-90 deg: a and c only
    determined together) where R C's x axis is vertical, i.e. where the TCP direction `axis`
    points up or down. `axis` (1, 0, 0) gives the identity (the plain TCP frame)."""
    a = np.asarray(axis, np.float64)
    a = a / np.linalg.norm(a)
    hint = np.array([0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    b = np.cross(hint, a)
    b /= np.linalg.norm(b)
    return np.stack([a, b, np.cross(a, b)], axis=1)


def farthest_from_vertical_axis(quats: np.ndarray, candidates: int = 4000) -> np.ndarray:
    """The TCP-frame direction u (unit, from a fixed Fibonacci grid over a hemisphere) whose
    world direction R u stays farthest from vertical over every orientation in `quats` (N, 4
    x y z w): with rotation_frame(u), none of them is near the Euler singularity."""
    grid = _hemisphere(candidates)
    vertical = quat_to_matrix(np.asarray(quats, np.float64).reshape(-1, 4))[:, 2, :]  # (N, 3)
    worst = np.abs(vertical @ grid.T).max(axis=0)
    return grid[int(np.argmin(worst))]


def _hemisphere(candidates: int) -> np.ndarray:
    """A fixed Fibonacci grid of unit vectors over the upper hemisphere (u and -u equivalent)."""
    i = np.arange(candidates) + 0.5
    z = i / candidates
    phi = np.pi * (1 + 5 ** 0.5) * i
    r = np.sqrt(1 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def half_turn(q: np.ndarray) -> np.ndarray:
    """q turned half a turn about its own z axis (the approach axis): R Rz(pi). A parallel gripper
    holds the same grasp either way."""
    return matrix_to_quat(quat_to_matrix(q) @ np.diag([-1.0, -1.0, 1.0]))


def farthest_from_perpendicular_axis(quats: np.ndarray, candidates: int = 4000) -> np.ndarray:
    """The world direction d (from a fixed grid) that is farthest from perpendicular to the TCP x
    axis of every orientation in `quats` (N, 4): canonical_half_turn's choice is then clear-cut
    for all of them (the x axis flips sign under a half turn)."""
    grid = _hemisphere(candidates)
    x_axes = quat_to_matrix(np.asarray(quats, np.float64).reshape(-1, 4))[:, :, 0]    # (N, 3)
    worst = np.abs(x_axes @ grid.T).min(axis=0)
    return grid[int(np.argmax(worst))]


def canonical_half_turn(q: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Of q and half_turn(q), the one whose TCP x axis points along `reference` (dot >= 0)."""
    return q if quat_to_matrix(q)[:, 0] @ np.asarray(reference) >= 0 else half_turn(q)


def nearer_half_turn(q: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Of q and half_turn(q), the one nearer the orientation `current` (the smaller wrist turn)."""
    flipped = half_turn(q)
    cq = np.asarray(current, np.float64) / np.linalg.norm(current)
    return q if abs(float(q @ cq)) >= abs(float(flipped @ cq)) else flipped


def quat_to_bins(q: np.ndarray, num_bins: int, frame: np.ndarray = None) -> np.ndarray:
    """The three Euler-angle bin indices of quaternion `q` (x y z w), of R C when `frame` C is
    given (rotation_frame)."""
    m = quat_to_matrix(q)
    if frame is not None:
        m = m @ frame
    e = matrix_to_euler_xyz(m)
    width = 2 * np.pi / num_bins
    return (np.floor((e + np.pi) / width).astype(np.int64)) % num_bins


def bins_to_quat(bins: np.ndarray, num_bins: int, frame: np.ndarray = None) -> np.ndarray:
    """The quaternion (x y z w) at the centres of three Euler-angle bins (of R C when `frame`
    C is given: R = (R C) C^T)."""
    width = 2 * np.pi / num_bins
    e = -np.pi + (np.asarray(bins, np.float64) + 0.5) * width
    m = euler_xyz_to_matrix(e)
    if frame is not None:
        m = m @ frame.T
    return matrix_to_quat(m)


def rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def augment(points: np.ndarray, targets: np.ndarray, quats: np.ndarray, centre: np.ndarray,
            rng: np.random.Generator, max_yaw: float, max_shift: np.ndarray):
    """The SE(3) augmentation of RVT / PerAct: one random rotation about the vertical axis through
    `centre` and one random translation, applied to the point cloud (P, 3), the target positions
    (T, 3) and the target orientations (T, 4 xyzw) alike. Returns the transformed copies."""
    yaw = rng.uniform(-max_yaw, max_yaw)
    shift = rng.uniform(-max_shift, max_shift)
    r = rot_z(yaw)
    rf = r.astype(np.float32)
    c = centre.astype(np.float32)
    new_points = (points - c) @ rf.T + c + shift.astype(np.float32)
    new_targets = (targets - centre) @ r.T + centre + shift
    new_quats = np.stack([matrix_to_quat(r @ quat_to_matrix(q)) for q in quats])
    return new_points, new_targets, new_quats
