"""Support polygon tests and the zero-step plan's ZMP target.

With both soles flat and axis-aligned (the planner does not turn the feet), the support
polygon is the convex hull of two equal rectangles, which is exactly the Minkowski sum of
one rectangle with the segment joining the sole centres. A point is inside it when some
point of the segment is within the rectangle's half sizes of it, a 1-D interval test per
axis, with no hull to build.
"""
from __future__ import annotations



def inside_double_support(point, left_xy, right_xy, sole_length_m: float,
                          sole_width_m: float, margin_m: float = 0.0) -> bool:
    """True when ``point`` (m) lies in the double-support polygon shrunk by ``margin_m``."""
    half = (0.5 * sole_length_m - margin_m, 0.5 * sole_width_m - margin_m)
    if half[0] < 0.0 or half[1] < 0.0:
        return False
    t_lo, t_hi = 0.0, 1.0
    for axis in range(2):
        start = left_xy[axis]
        d = right_xy[axis] - start
        rel = point[axis] - start
        # need |rel - t d| <= half[axis]
        if abs(d) < 1e-12:
            if abs(rel) > half[axis]:
                return False
            continue
        a = (rel - half[axis]) / d
        b = (rel + half[axis]) / d
        if a > b:
            a, b = b, a
        t_lo, t_hi = max(t_lo, a), min(t_hi, b)
    return t_lo <= t_hi


def zero_step_target(p0: float, xi0: float, rho: float, centre: float = 0.0,
                     rho_return: float = 0.0) -> float:
    """ZMP (m) held from sample 2 until the return sample ``k_r`` (then the ZMP goes back
    to ``centre``) that satisfies eq. 30 without any step:

        0 = p0 - xi0 + rho^2 (q - p0) + rho^k_r (centre - q)

    ``rho_return`` = rho^k_r; 0 means never return (``q = p0 + (xi0 - p0) / rho^2``).
    """
    r2 = rho * rho
    return (xi0 - p0 + r2 * p0 - rho_return * centre) / (r2 - rho_return)
