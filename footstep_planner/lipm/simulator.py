# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
An independent continuous-time LIPM with a DCM stabiliser, for push benchmarks and the mock.

Not the planner's model: the COM obeys ``m x'' = m omega^2 (x - p) + F`` integrated by RK4
(zero-order hold of the ZMP over each step), so a plan made with the planner's discrete
model meets the real pendulum's dynamics here. Like a real robot, a stabiliser under the
planner moves the ZMP inside the sole to track the planned divergent component: without it
any state error grows like e^(omega t) (design note doc/design/optimizer_whole_body.md,
"simulator").
"""
from __future__ import annotations

import math

from hrp3l_description import FOOT_LENGTH_M  # one source of truth
from hrp3l_description import FOOT_WIDTH_M
import numpy as np


class LipmSimulator:
    """Point mass at constant height; state ``com`` (2,) m and ``com_vel`` (2,) m/s."""

    def __init__(self, com_height_m: float = 0.62, mass_kg: float = 53.0,
                 gravity_mps2: float = 9.80665, dt_s: float = 0.001,
                 com=(0.0, 0.0), com_vel=(0.0, 0.0)):
        for name, v in (('com_height_m', com_height_m), ('mass_kg', mass_kg),
                        ('gravity_mps2', gravity_mps2), ('dt_s', dt_s)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f'{name} must be finite and > 0, got {v!r}')
        self.omega = math.sqrt(gravity_mps2 / com_height_m)
        self.mass_kg = float(mass_kg)
        self.dt_s = float(dt_s)
        self.com = np.array(com, dtype=float)
        self.com_vel = np.array(com_vel, dtype=float)
        self.com_acc = np.zeros(2)
        self.time_s = 0.0

    def step(self, zmp, force_n=(0.0, 0.0)) -> None:
        """
        Advance ``dt_s`` (RK4) with the ZMP held and an external force on the COM.

        ``zmp`` (2,) m is held over the step; ``force_n`` (2,) N is horizontal.
        """
        p = np.asarray(zmp, dtype=float)
        f = np.asarray(force_n, dtype=float) / self.mass_kg
        w2 = self.omega ** 2

        def acc(x):
            return w2 * (x - p) + f

        h = self.dt_s
        x, v = self.com, self.com_vel
        k1x, k1v = v, acc(x)
        k2x, k2v = v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x)
        k3x, k3v = v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x)
        k4x, k4v = v + h * k3v, acc(x + h * k3x)
        self.com = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        self.com_vel = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        self.com_acc = acc(self.com)
        self.time_s += h

    @property
    def dcm(self) -> np.ndarray:
        """Divergent component of motion xi = x + xdot / omega (m)."""
        return self.com + self.com_vel / self.omega


class DcmStabilizer:
    """
    ``p = p_plan + (1 + k / omega)(xi - xi_plan)``, offset clipped to a box (m).

    Gain ``k`` (1/s) > 0 makes the DCM error decay like e^(-k t) while the ZMP stays inside
    the sole; the box keeps the correction within the foot around the planned ZMP.
    """

    def __init__(self, omega: float, gain_per_s: float = 2.0, max_offset_m=(0.08, 0.04)):
        self.omega = float(omega)
        self.gain_per_s = float(gain_per_s)
        self.max_offset_m = np.asarray(max_offset_m, dtype=float)

    def zmp(self, com, com_vel, com_plan, com_vel_plan, zmp_plan) -> np.ndarray:
        xi = np.asarray(com) + np.asarray(com_vel) / self.omega
        xi_plan = np.asarray(com_plan) + np.asarray(com_vel_plan) / self.omega
        offset = (1.0 + self.gain_per_s / self.omega) * (xi - xi_plan)
        return np.asarray(zmp_plan, dtype=float) + np.clip(offset, -self.max_offset_m,
                                                           self.max_offset_m)


def sole_corners(center_xy, yaw_rad: float = 0.0, length_m: float = FOOT_LENGTH_M,
                 width_m: float = FOOT_WIDTH_M) -> np.ndarray:
    """Return the 4 corners (4, 2) m of a rectangular sole centred on ``center_xy``."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    hl, hw = 0.5 * length_m, 0.5 * width_m
    local = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]])
    rot = np.array([[c, -s], [s, c]])
    return local @ rot.T + np.asarray(center_xy, dtype=float)


def convex_hull(points) -> np.ndarray:
    """Counter-clockwise convex hull (K, 2) of points (M, 2) (Andrew's monotone chain)."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    upper: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def support_polygon(soles_in_contact, length_m: float = FOOT_LENGTH_M,
                    width_m: float = FOOT_WIDTH_M) -> np.ndarray:
    """Convex hull of the soles in contact; each sole is (x, y) or (x, y, yaw) in m, rad."""
    corners = [sole_corners(s[:2], s[2] if len(s) > 2 else 0.0, length_m, width_m)
               for s in soles_in_contact]
    if not corners:
        raise ValueError('support_polygon needs at least one sole in contact')
    return convex_hull(np.vstack(corners))


def clip_to_polygon(point, polygon) -> np.ndarray:
    """
    Return ``point`` (2,) m, or the nearest point of ``polygon`` if it is outside.

    ``polygon`` (K, 2) m is counter-clockwise: the ZMP cannot leave the support.
    """
    p = np.asarray(point, dtype=float)
    poly = np.asarray(polygon, dtype=float)
    edges = np.roll(poly, -1, axis=0) - poly
    rel = p - poly
    if np.all(edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0] >= 0.0):
        return p.copy()
    t = np.clip(np.einsum('ij,ij->i', rel, edges) / np.einsum('ij,ij->i', edges, edges), 0, 1)
    candidates = poly + t[:, None] * edges
    return candidates[np.argmin(np.sum((candidates - p) ** 2, axis=1))]
