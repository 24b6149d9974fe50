# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The mock robot's balance loop on Python floats: stabiliser, support clip, LIPM step.

Same mathematics as ``footstep_planner.lipm.simulator`` (``DcmStabilizer``, ``clip_to_polygon``,
``LipmSimulator.step``: RK4 of the paper's eq. 1 plus the push, ``x'' = omega^2 (x - p) +
F/m`` with ``omega^2 = g / z_h``, the ZMP ``p`` and the force ``F`` held over the step),
which the tests use as the reference. Written on scalars because numpy's per-call overhead
on 2-vectors is more than the bridge's tick can afford (the design note has the figures).
Lengths in m, times in s, forces in N.
"""
from __future__ import annotations

import math


class ScalarBalance:
    """
    COM state (x, y, vx, vy) of a LIPM at constant height (eq. 1), with a DCM stabiliser.

    The stabiliser sets ``p = p_cmd + clip((1 + k/omega)(xi - xi_cmd), +-max_offset)``, and
    the ZMP is clipped to a convex support polygon (counter-clockwise corners).
    """

    def __init__(self, omega: float, mass_kg: float, gain_per_s: float, max_offset_m,
                 com_xy=(0.0, 0.0)):
        self.omega = float(omega)
        self.w2 = self.omega * self.omega
        self.mass_kg = float(mass_kg)
        self.gain_factor = 1.0 + float(gain_per_s) / self.omega
        self.max_dx, self.max_dy = (float(v) for v in max_offset_m)
        self.x, self.y = float(com_xy[0]), float(com_xy[1])
        self.vx = self.vy = 0.0
        self.ax = self.ay = 0.0
        self._edges: list = []

    def set_polygon(self, polygon) -> None:
        """Set the support polygon, corners (K, 2) counter-clockwise."""
        pts = [(float(p[0]), float(p[1])) for p in polygon]
        self._edges = []
        for i, (x0, y0) in enumerate(pts):
            x1, y1 = pts[(i + 1) % len(pts)]
            ex, ey = x1 - x0, y1 - y0
            self._edges.append((x0, y0, ex, ey, ex * ex + ey * ey))

    def clip(self, px: float, py: float) -> tuple:
        """Return ``(x, y, clipped)``: the point if inside the polygon, else the nearest edge."""
        inside = True
        for x0, y0, ex, ey, _ in self._edges:
            if ex * (py - y0) - ey * (px - x0) < 0.0:
                inside = False
                break
        if inside:
            return px, py, False
        best = (math.inf, px, py)
        for x0, y0, ex, ey, ee in self._edges:
            t = ((px - x0) * ex + (py - y0) * ey) / ee
            t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
            qx, qy = x0 + t * ex, y0 + t * ey
            d = (qx - px) ** 2 + (qy - py) ** 2
            if d < best[0]:
                best = (d, qx, qy)
        return best[1], best[2], True

    def zmp(self, cx: float, cy: float, cvx: float, cvy: float, pcx: float,
            pcy: float) -> tuple:
        """
        Return the stabilised, support-clipped ZMP ``(x, y, clipped)`` (m).

        For the commanded COM ``(cx, cy)``, its velocity and the commanded ZMP ``(pcx, pcy)``.
        """
        w = self.omega
        g = self.gain_factor
        dx = g * ((self.x + self.vx / w) - (cx + cvx / w))
        dy = g * ((self.y + self.vy / w) - (cy + cvy / w))
        dx = -self.max_dx if dx < -self.max_dx else (self.max_dx if dx > self.max_dx else dx)
        dy = -self.max_dy if dy < -self.max_dy else (self.max_dy if dy > self.max_dy else dy)
        return self.clip(pcx + dx, pcy + dy)

    def step(self, px: float, py: float, fx: float, fy: float, h: float) -> None:
        """Integrate eq. 1 by RK4 over ``h`` s, the ZMP and the external force (N) held."""
        self.x, self.vx, self.ax = self._rk4(self.x, self.vx, px, fx / self.mass_kg, h)
        self.y, self.vy, self.ay = self._rk4(self.y, self.vy, py, fy / self.mass_kg, h)

    def _rk4(self, x: float, v: float, p: float, f: float, h: float) -> tuple:
        w2 = self.w2
        k1x, k1v = v, w2 * (x - p) + f
        k2x, k2v = v + 0.5 * h * k1v, w2 * (x + 0.5 * h * k1x - p) + f
        k3x, k3v = v + 0.5 * h * k2v, w2 * (x + 0.5 * h * k2x - p) + f
        k4x, k4v = v + h * k3v, w2 * (x + h * k3x - p) + f
        x_new = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        v_new = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
        return x_new, v_new, w2 * (x_new - p) + f

    def distance_outside(self, px: float, py: float) -> float:
        """Distance (m) of a point outside the polygon (0 inside)."""
        qx, qy, clipped = self.clip(px, py)
        return math.hypot(qx - px, qy - py) if clipped else 0.0
