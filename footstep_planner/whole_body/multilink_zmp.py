# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
ZMP of the multi-link model from its linear and angular momentum (paper III-B).

For a joint trajectory, the momentum ``h_k = [P_k, L_k]`` (``kinematics``; L about the COM)
is differentiated numerically, ``hdot_k = (h_(k+1) - h_k) / dt``, and the contact force and
moment that produce it give the ZMP on the floor plane z = z_f:

    f = Pdot + M g e_z,   tau = Ldot + (c_k - o) x f,   o = (0, 0, z_f)
    p_x = -tau_y / f_z,   p_y = tau_x / f_z

(the usual ZMP from momentum, e.g. Kajita et al.; for a point mass it is
``c - (c_z - z_f) cddot / (cddot_z + g)``). With both difference quotients forward,
``zmp[k]`` uses frames k, k+1, k+2, and for a point mass moving by eq. 28 it equals the
reference ZMP ``pref_k`` exactly (test_multilink_zmp.py). Computed causally from the newest
frame these are the paper's "three samples" of delay (regulator + two differences); the
ZMP correction compensates them by this indexing.
"""
from __future__ import annotations

import math

from footstep_planner.exceptions import InfeasibleTargetError
from footstep_planner.whole_body.kinematics import com_and_momentum, RobotKinematics
import numba
import numpy as np
import pinocchio as pin

GRAVITY_MPS2 = 9.80665
#: f_z below this share of the weight: the feet would lift (the ZMP is undefined)
MIN_NORMAL_FORCE_FRACTION = 1e-3


@numba.njit(cache=True, fastmath=False, nogil=True)
def zmp_from_momentum(com, h, dt_s, start, stop, total_mass_kg, gravity_mps2, floor_z_m,
                      out):
    """
    Write the ZMP (m) of frames ``start..stop-1``; return the smallest f_z (N).

    Into ``out[0, k]``, ``out[1, k]`` (``out`` is (2, N)); needs ``h[k + 1]``. Where f_z is
    below a thousandth of the weight the ZMP is undefined and the COM is written.
    """
    fz_min = np.inf
    weight = total_mass_kg * gravity_mps2
    for k in range(start, stop):
        fx = (h[k + 1, 0] - h[k, 0]) / dt_s
        fy = (h[k + 1, 1] - h[k, 1]) / dt_s
        fz = (h[k + 1, 2] - h[k, 2]) / dt_s + weight
        ldx = (h[k + 1, 3] - h[k, 3]) / dt_s
        ldy = (h[k + 1, 4] - h[k, 4]) / dt_s
        cx, cy, cz = com[k, 0], com[k, 1], com[k, 2] - floor_z_m
        fz_min = min(fz_min, fz)
        if fz < MIN_NORMAL_FORCE_FRACTION * weight:
            out[0, k] = cx
            out[1, k] = cy
            continue
        tau_x = ldx + cy * fz - cz * fy
        tau_y = ldy + cz * fx - cx * fz
        out[0, k] = -tau_y / fz
        out[1, k] = tau_x / fz
    return fz_min


class MultiLinkZmp:
    """
    Multi-link ZMP of whole joint trajectories (compiled; ``pinocchio_reference`` checks it).

    Args:
        model: ``pinocchio.Model`` with a free-flyer root (``hrp3l_description.load_model()``).
        gravity_mps2: g (> 0). floor_z_m: height of the floor plane the ZMP lies on (m).

    """

    def __init__(self, model, gravity_mps2: float = GRAVITY_MPS2, floor_z_m: float = 0.0):
        if not (gravity_mps2 > 0.0 and math.isfinite(gravity_mps2)):
            raise ValueError(f'gravity_mps2 must be finite and > 0, got {gravity_mps2!r}')
        if not math.isfinite(floor_z_m):
            raise ValueError(f'floor_z_m must be finite, got {floor_z_m!r}')
        self.model = model
        self.kin = RobotKinematics(model)
        self.gravity_mps2 = float(gravity_mps2)
        self.floor_z_m = float(floor_z_m)

    def compute(self, base_p, base_R, q, dt_s: float) -> np.ndarray:
        """
        Return the ZMP (N-2, 2) m of an N-frame trajectory.

        Waist ``base_p`` (N,3) m, ``base_R`` (N,3,3), joints ``q`` (N,12) rad, period ``dt_s``.

        Raises
            InfeasibleTargetError: if the motion would need the floor to pull (f_z <= 0).

        """
        com, h = com_and_momentum(self.kin, base_p, base_R, q, dt_s)
        if com.shape[0] < 2:
            raise ValueError('need at least 3 frames for the ZMP')
        out = np.empty((2, com.shape[0]))
        fz_min = zmp_from_momentum(com, h, float(dt_s), 0, com.shape[0] - 1,
                                   self.kin.total_mass_kg, self.gravity_mps2, self.floor_z_m,
                                   out)
        if fz_min < MIN_NORMAL_FORCE_FRACTION * self.kin.total_mass_kg * self.gravity_mps2:
            raise InfeasibleTargetError(
                f'normal force falls to {fz_min:.1f} N: the motion would lift the robot')
        return out[:, :-1].T.copy()

    def pinocchio_reference(self, base_p, base_R, q, dt_s: float) -> np.ndarray:
        """
        Return the same ZMP computed with Pinocchio (slow; for tests and benchmarks).

        ``pinocchio.computeCentroidalMomentum`` with forward-difference velocities.
        """
        model, data = self.model, self.model.createData()
        n = q.shape[0]
        hs = np.empty((n - 1, 6))
        cs = np.empty((n - 1, 3))
        for k in range(n - 1):
            qk = np.concatenate([base_p[k], pin.Quaternion(base_R[k]).coeffs(), q[k]])
            dR = pin.log3(base_R[k].T @ base_R[k + 1]) / dt_s
            v = np.concatenate([base_R[k].T @ (base_p[k + 1] - base_p[k]) / dt_s, dR,
                                (q[k + 1] - q[k]) / dt_s])
            hg = pin.computeCentroidalMomentum(model, data, qk, v)
            hs[k, :3], hs[k, 3:] = hg.linear, hg.angular
            cs[k] = data.com[0]
        weight = pin.computeTotalMass(model) * self.gravity_mps2
        f = np.diff(hs[:, :3], axis=0) / dt_s + np.array([0.0, 0.0, weight])
        ldot = np.diff(hs[:, 3:], axis=0) / dt_s
        r = cs[:-1] - np.array([0.0, 0.0, self.floor_z_m])
        tau = ldot + np.cross(r, f)
        return np.stack([-tau[:, 1] / f[:, 2], tau[:, 0] / f[:, 2]], axis=1)
