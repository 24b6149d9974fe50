# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The stabiliser's control laws: the desired ZMP, its split, the corrections' integrators.

The desired ZMP comes from the DCM, is split between the feet, and leaky integrators turn
the force and posture errors into pose corrections:

* DCM feedback (the form of ``lipm.simulator.DcmStabilizer``): with the LIPM (paper eq. 1)
  the DCM ``xi = c + c'/omega`` diverges from the ZMP as ``xi' = omega (xi - p)``, so the
  ZMP ``p_d = p_ref + (1 + k/omega)(xi - xi_ref)`` makes its error decay as ``e^(-k t)``;
* distribution (as lipm_walking_controller's and hrpsys-base's stabilisers split the
  wrench): in double support the normal force is shared by where ``p_d`` projects on the
  segment between the sole centres; each sole's centre of pressure takes what lies off it;
* every correction (ankle rotations, foot height difference, waist shift and rotation) is a
  leaky integrator ``x' = rate - x / T``, clipped: the error drives its rate, the leak
  brings it back to the plan when the error is gone (Kajita et al. 2010's damping and
  force difference controls, hrpsys-base's body attitude control).
"""
from __future__ import annotations

import math

import numpy as np


def desired_zmp(zmp_ref, dcm_ref, dcm_measured, omega_per_s: float,
                gain_per_s: float) -> np.ndarray:
    """
    Return the ZMP (2,) m that makes the DCM error decay at ``gain_per_s``.

    Args:
        zmp_ref: the commanded ZMP (2,) m.
        dcm_ref: the commanded DCM (2,) m.
        dcm_measured: the estimated DCM (2,) m.
        omega_per_s: the pendulum's ``sqrt(g / z)`` (1/s).
        gain_per_s: the decay rate ``k`` of the DCM error (1/s).

    Returns:
        ``p_ref + (1 + k/omega)(xi - xi_ref)`` (2,) m, unclipped.

    """
    gain = 1.0 + gain_per_s / omega_per_s
    return np.asarray(zmp_ref) + gain * (np.asarray(dcm_measured) - np.asarray(dcm_ref))


def clip_to_sole(point_xy, half_length_m: float, half_width_m: float, centre_x_m: float,
                 margin_m: float) -> np.ndarray:
    """Return ``point_xy`` (m, sole frame) clipped into the sole rectangle less ``margin_m``."""
    hx = max(0.0, half_length_m - margin_m)
    hy = max(0.0, half_width_m - margin_m)
    return np.array([min(max(point_xy[0], centre_x_m - hx), centre_x_m + hx),
                     min(max(point_xy[1], -hy), hy)])


def distribute(zmp_xy, centres_xy, supporting) -> tuple:
    """
    Split a desired ZMP between the supporting soles.

    Args:
        zmp_xy: the desired ZMP (2,) m, world.
        centres_xy: the soles' centres (2, 2) m, world, left then right.
        supporting: two booleans, whether each sole supports.

    Returns:
        ``(share (2,), cop (2, 2))``: each sole's share of the normal force (summing to 1;
        0 for a sole in the air) and its desired centre of pressure (m, world). With no
        support both shares are 0 and the centres of pressure are the soles' centres.

    """
    p = np.asarray(zmp_xy, dtype=np.float64)
    centres = np.asarray(centres_xy, dtype=np.float64)
    if supporting[0] and supporting[1]:
        axis = centres[0] - centres[1]
        length2 = float(axis @ axis)
        along = float((p - centres[1]) @ axis) / length2 if length2 >= 1e-12 else 0.5
        alpha = min(1.0, max(0.0, along))
        on_segment = centres[1] + alpha * axis
        return np.array([alpha, 1.0 - alpha]), centres + (p - on_segment)
    share = np.array([1.0 if supporting[0] else 0.0, 1.0 if supporting[1] else 0.0])
    cop = centres.copy()
    for i in range(2):
        if supporting[i]:
            cop[i] = p
    return share, cop


def leaky_step(state, rate, return_s: float, limit: float, dt_s: float) -> np.ndarray:
    """
    Advance leaky integrators ``x' = rate - x / T`` by ``dt_s`` and clip them to +-``limit``.

    Args:
        state: the integrators' values (any shape, in place and returned).
        rate: what drives them (same shape, per second).
        return_s: the leak's time constant ``T`` (s).
        limit: the bound on ``|x|``.
        dt_s: the time step (s).

    Returns:
        ``state``, updated in place.

    """
    decay = math.exp(-dt_s / return_s)
    state *= decay
    state += np.asarray(rate) * dt_s
    np.clip(state, -limit, limit, out=state)
    return state


def ankle_rates(cop_desired, cop_measured, normal_n: float,
                damping_nms_per_rad: float) -> np.ndarray:
    """
    Return the sole rotation rates (roll, pitch) rad/s that move a foot's CoP as desired.

    Damping control: the torque error about the sole origin, ``f_z (cop_d - cop)``,
    over the damping. Rotating the sole about +y presses its toe (moves the CoP forward),
    rotating it about +x lifts its left edge (moves the CoP right).

    Args:
        cop_desired: desired centre of pressure (2,) m, sole frame.
        cop_measured: measured centre of pressure (2,) m, sole frame.
        normal_n: the foot's normal force (N).
        damping_nms_per_rad: the damping (N m s/rad).

    Returns:
        ``(roll rate, pitch rate)`` (2,) rad/s.

    """
    error = np.asarray(cop_desired) - np.asarray(cop_measured)
    scale = max(normal_n, 0.0) / damping_nms_per_rad
    return np.array([-scale * error[1], scale * error[0]])
