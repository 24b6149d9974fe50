# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Compiled forward kinematics, COM and centroidal momentum of the robot, per frame.

Pinocchio is the reference; it is too slow to call 1000 times per ILC iteration from
Python (design note doc/design/optimizer_whole_body.md, "kinematics"), so this module
reads the kinematic tree (revolute joints about x, y or z under a free-flyer root) out of
a ``pinocchio.Model`` once and evaluates it in numba. ``test/test_kinematics.py`` checks
every quantity against Pinocchio.

Velocities of a joint trajectory are forward differences over one sample (the paper's
"numerical differentiation"), on R^3 x SO(3) for the waist:
``v_k = (p_(k+1) - p_k)/dt`` (m/s, world), ``w_k = R_k log(R_k^T R_(k+1))/dt`` (rad/s,
world), ``qd_k = (q_(k+1) - q_k)/dt`` (rad/s). The momentum of frame k is the
centroidal momentum ``h_k = A_G(q_k) v_k``: linear ``P`` (kg m/s) and angular ``L`` about the
COM (kg m^2/s), world axes, as ``pinocchio.computeCentroidalMomentum`` defines it.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

_AXES = {'JointModelRX': 0, 'JointModelRY': 1, 'JointModelRZ': 2}


class KinematicTree(NamedTuple):
    """The robot's tree as flat arrays; link 0 is the waist, link j >= 1 is joint j-1's."""

    parent: np.ndarray         # (n,) int64 link index of each joint's parent
    axis: np.ndarray           # (n,) int64 rotation axis: 0 x, 1 y, 2 z
    place_R: np.ndarray        # (n, 3, 3) joint placement rotation in the parent
    place_p: np.ndarray        # (n, 3) joint placement in the parent (m)
    mass: np.ndarray           # (n + 1,) link masses (kg)
    com_local: np.ndarray      # (n + 1, 3) link COMs in the link frame (m)
    inertia_local: np.ndarray  # (n + 1, 3, 3) inertias about the link COM (kg m^2)
    flat_place: np.ndarray     # (n,) bool: placed without rotation (a shortcut)


class KinematicsScratch(NamedTuple):
    """Per-link work arrays of ``frame_state`` (n + 1 links), reused for every frame."""

    org: np.ndarray    # (n + 1, 3) link origins (m)
    rot: np.ndarray    # (n + 1, 3, 3) link orientations
    w: np.ndarray      # (n + 1, 3) link angular velocities (rad/s)
    vorg: np.ndarray   # (n + 1, 3) link origin velocities (m/s)
    rc: np.ndarray     # (n + 1, 3) link COMs (m)


class RobotKinematics:
    """
    The robot's tree as flat arrays for the numba kernels (link 0 is the waist).

    Attributes: ``n_joints``, ``joint_names``, ``total_mass_kg`` and ``arrays``, the
    ``KinematicTree`` the kernels take.
    """

    def __init__(self, model):
        if model.joints[1].shortname() != 'JointModelFreeFlyer':
            raise ValueError('model root must be a free flyer (load it with JointModelFreeFlyer)')
        n = model.njoints - 2
        parent = np.empty(n, dtype=np.int64)
        axis = np.empty(n, dtype=np.int64)
        place_R = np.empty((n, 3, 3))
        place_p = np.empty((n, 3))
        mass = np.empty(n + 1)
        com_local = np.empty((n + 1, 3))
        inertia_local = np.empty((n + 1, 3, 3))
        names = []
        for j in range(1, model.njoints):
            i = j - 1  # link index: 0 = waist (free flyer), 1.. = revolute joints
            inertia = model.inertias[j]
            mass[i] = inertia.mass
            com_local[i] = inertia.lever
            inertia_local[i] = inertia.inertia
            if j == 1:
                continue
            kind = model.joints[j].shortname()
            if kind not in _AXES:
                raise ValueError(f'joint {model.names[j]} is {kind}; only RX/RY/RZ supported')
            if model.joints[j].idx_q != 7 + (j - 2) or model.joints[j].idx_v != 6 + (j - 2):
                raise ValueError('joints must follow each other in q and v')
            parent[i - 1] = model.parents[j] - 1  # link index of the parent
            axis[i - 1] = _AXES[kind]
            place_R[i - 1] = model.jointPlacements[j].rotation
            place_p[i - 1] = model.jointPlacements[j].translation
            names.append(model.names[j])
        self.n_joints = n
        self.joint_names = tuple(names)
        self.total_mass_kg = float(mass.sum())
        flat_place = np.array([np.array_equal(r, np.eye(3)) for r in place_R], dtype=np.bool_)
        self.arrays = KinematicTree(parent, axis, place_R, place_p, mass, com_local,
                                    inertia_local, flat_place)

    def scratch(self) -> KinematicsScratch:
        """Return work arrays for ``frame_state`` (allocated once, reused for every frame)."""
        n = self.n_joints + 1
        return KinematicsScratch(np.empty((n, 3)), np.empty((n, 3, 3)), np.empty((n, 3)),
                                 np.empty((n, 3)), np.empty((n, 3)))


@numba.njit(cache=True, fastmath=False, nogil=True, inline='always')
def _place_joint(rot, org, j, pj, place_R, place_p, flat, ax, c, s):
    """
    Place joint j's frame from its parent's.

    ``R = R_parent R_place R_axis(q)`` with ``(c, s) = (cos q, sin q)``,
    ``origin = origin_parent + R_parent p_place``.
    """
    for i in range(3):
        if flat:  # joint placed without rotation (every joint of HRP3L-JSK)
            m0, m1, m2 = rot[pj, i, 0], rot[pj, i, 1], rot[pj, i, 2]
        else:
            pr = place_R[j - 1]
            m0 = rot[pj, i, 0] * pr[0, 0] + rot[pj, i, 1] * pr[1, 0] + rot[pj, i, 2] * pr[2, 0]
            m1 = rot[pj, i, 0] * pr[0, 1] + rot[pj, i, 1] * pr[1, 1] + rot[pj, i, 2] * pr[2, 1]
            m2 = rot[pj, i, 0] * pr[0, 2] + rot[pj, i, 1] * pr[1, 2] + rot[pj, i, 2] * pr[2, 2]
        if ax == 0:
            rot[j, i, 0], rot[j, i, 1], rot[j, i, 2] = m0, m1 * c + m2 * s, -m1 * s + m2 * c
        elif ax == 1:
            rot[j, i, 0], rot[j, i, 1], rot[j, i, 2] = m0 * c - m2 * s, m1, m0 * s + m2 * c
        else:
            rot[j, i, 0], rot[j, i, 1], rot[j, i, 2] = m0 * c + m1 * s, -m0 * s + m1 * c, m2
        pp = place_p[j - 1]
        org[j, i] = (org[pj, i] + rot[pj, i, 0] * pp[0] + rot[pj, i, 1] * pp[1]
                     + rot[pj, i, 2] * pp[2])


@numba.njit(cache=True, fastmath=False, nogil=True)
def frame_state(base_p, base_R, q, base_v, base_w, qd, arrays, scratch, out_com, out_h):
    """
    Write the COM (3,) m and centroidal momentum ``[P, L]`` (6,) of one frame.

    One kernel on purpose: split into its three steps (place the links, their COMs, the
    momentum) it ran 10-25 % slower per frame (design note, "kinematics").

    Args:
        base_p: (3,) waist position (m); ``base_R`` (3, 3) its orientation.
        q: (n,) joint angles (rad).
        base_v: (3,) waist origin velocity (m/s, world); ``base_w`` (3,) its angular
            velocity (rad/s, world); ``qd`` (n,) joint velocities (rad/s).
        arrays: the ``KinematicTree``; ``scratch`` from ``RobotKinematics.scratch()``.
        out_com: (3,) output COM (m); ``out_h`` (6,) output momentum (kg m/s, kg m^2/s).

    Returns
        The total mass (kg).

    """
    parent, axis, place_R, place_p, mass, com_local, inertia_local, flat_place = arrays
    org, rot, w, vorg, rc = scratch
    n = q.shape[0] + 1
    for i in range(3):
        org[0, i] = base_p[i]
        w[0, i] = base_w[i]
        vorg[0, i] = base_v[i]
        for j in range(3):
            rot[0, i, j] = base_R[i, j]
    for j in range(1, n):
        pj = parent[j - 1]
        c, s = math.cos(q[j - 1]), math.sin(q[j - 1])
        ax = axis[j - 1]
        flat = flat_place[j - 1]
        _place_joint(rot, org, j, pj, place_R, place_p, flat, ax, c, s)
        dx, dy, dz = org[j, 0] - org[pj, 0], org[j, 1] - org[pj, 1], org[j, 2] - org[pj, 2]
        vorg[j, 0] = vorg[pj, 0] + w[pj, 1] * dz - w[pj, 2] * dy
        vorg[j, 1] = vorg[pj, 1] + w[pj, 2] * dx - w[pj, 0] * dz
        vorg[j, 2] = vorg[pj, 2] + w[pj, 0] * dy - w[pj, 1] * dx
        for i in range(3):
            w[j, i] = w[pj, i] + rot[j, i, ax] * qd[j - 1]
    total = 0.0
    cx = cy = cz = 0.0
    for j in range(n):
        for i in range(3):
            rc[j, i] = org[j, i] + (rot[j, i, 0] * com_local[j, 0] + rot[j, i, 1] * com_local[j, 1]
                                    + rot[j, i, 2] * com_local[j, 2])
        total += mass[j]
        cx += mass[j] * rc[j, 0]
        cy += mass[j] * rc[j, 1]
        cz += mass[j] * rc[j, 2]
    cx, cy, cz = cx / total, cy / total, cz / total
    out_com[0], out_com[1], out_com[2] = cx, cy, cz
    for i in range(6):
        out_h[i] = 0.0
    for j in range(n):
        dx, dy, dz = rc[j, 0] - org[j, 0], rc[j, 1] - org[j, 1], rc[j, 2] - org[j, 2]
        vx = vorg[j, 0] + w[j, 1] * dz - w[j, 2] * dy
        vy = vorg[j, 1] + w[j, 2] * dx - w[j, 0] * dz
        vz = vorg[j, 2] + w[j, 0] * dy - w[j, 1] * dx
        m = mass[j]
        out_h[0] += m * vx
        out_h[1] += m * vy
        out_h[2] += m * vz
        rx, ry, rz = rc[j, 0] - cx, rc[j, 1] - cy, rc[j, 2] - cz
        out_h[3] += m * (ry * vz - rz * vy)
        out_h[4] += m * (rz * vx - rx * vz)
        out_h[5] += m * (rx * vy - ry * vx)
        # R I R^T w: the link's spin about its own COM
        l0 = rot[j, 0, 0] * w[j, 0] + rot[j, 1, 0] * w[j, 1] + rot[j, 2, 0] * w[j, 2]
        l1 = rot[j, 0, 1] * w[j, 0] + rot[j, 1, 1] * w[j, 1] + rot[j, 2, 1] * w[j, 2]
        l2 = rot[j, 0, 2] * w[j, 0] + rot[j, 1, 2] * w[j, 1] + rot[j, 2, 2] * w[j, 2]
        ii = inertia_local[j]
        s0 = ii[0, 0] * l0 + ii[0, 1] * l1 + ii[0, 2] * l2
        s1 = ii[1, 0] * l0 + ii[1, 1] * l1 + ii[1, 2] * l2
        s2 = ii[2, 0] * l0 + ii[2, 1] * l1 + ii[2, 2] * l2
        for i in range(3):
            out_h[3 + i] += rot[j, i, 0] * s0 + rot[j, i, 1] * s1 + rot[j, i, 2] * s2
    return total


@numba.njit(cache=True, fastmath=False, nogil=True)
def rotation_rate(r0, r1, dt_s, out):
    """
    Write the world angular velocity (rad/s) taking ``r0`` to ``r1`` in ``dt_s``.

    ``out = r0 log(r0^T r1) / dt``.
    """
    m00 = r0[0, 0] * r1[0, 0] + r0[1, 0] * r1[1, 0] + r0[2, 0] * r1[2, 0]
    m11 = r0[0, 1] * r1[0, 1] + r0[1, 1] * r1[1, 1] + r0[2, 1] * r1[2, 1]
    m22 = r0[0, 2] * r1[0, 2] + r0[1, 2] * r1[1, 2] + r0[2, 2] * r1[2, 2]
    m21 = r0[0, 2] * r1[0, 1] + r0[1, 2] * r1[1, 1] + r0[2, 2] * r1[2, 1]
    m12 = r0[0, 1] * r1[0, 2] + r0[1, 1] * r1[1, 2] + r0[2, 1] * r1[2, 2]
    m02 = r0[0, 0] * r1[0, 2] + r0[1, 0] * r1[1, 2] + r0[2, 0] * r1[2, 2]
    m20 = r0[0, 2] * r1[0, 0] + r0[1, 2] * r1[1, 0] + r0[2, 2] * r1[2, 0]
    m10 = r0[0, 1] * r1[0, 0] + r0[1, 1] * r1[1, 0] + r0[2, 1] * r1[2, 0]
    m01 = r0[0, 0] * r1[0, 1] + r0[1, 0] * r1[1, 1] + r0[2, 0] * r1[2, 1]
    cos_t = min(1.0, max(-1.0, 0.5 * (m00 + m11 + m22 - 1.0)))
    theta = math.acos(cos_t)
    # theta / (2 sin theta) -> 1/2 as theta -> 0 (series avoids 0/0)
    k = 0.5 + theta * theta / 12.0 if theta < 1e-4 else 0.5 * theta / math.sin(theta)
    lx, ly, lz = k * (m21 - m12), k * (m02 - m20), k * (m10 - m01)
    for i in range(3):
        out[i] = (r0[i, 0] * lx + r0[i, 1] * ly + r0[i, 2] * lz) / dt_s


@numba.njit(cache=True, fastmath=False, nogil=True)
def trajectory_momentum(base_p, base_R, q, dt_s, start, stop, arrays, scratch, out_com, out_h):
    """
    COM and momentum (forward-difference velocities) for frames ``start..stop-1``.

    Needs frame ``k + 1`` for frame k, so ``stop <= N - 1`` for N frames. Writes
    ``out_com[k]`` (3,) m and ``out_h[k]`` (6,) ``[P, L]``.
    """
    n = q.shape[1]
    v = np.empty(3)
    w = np.empty(3)
    qd = np.empty(n)
    for k in range(start, stop):
        for i in range(3):
            v[i] = (base_p[k + 1, i] - base_p[k, i]) / dt_s
        rotation_rate(base_R[k], base_R[k + 1], dt_s, w)
        for i in range(n):
            qd[i] = (q[k + 1, i] - q[k, i]) / dt_s
        frame_state(base_p[k], base_R[k], q[k], v, w, qd, arrays, scratch, out_com[k], out_h[k])


def com_and_momentum(kin: RobotKinematics, base_p, base_R, q, dt_s: float):
    """
    COM (N-1, 3) m and momentum (N-1, 6) of an N-frame trajectory (forward differences).

    ``base_p`` (N,3) m, ``base_R`` (N,3,3), ``q`` (N, n_joints) rad, ``dt_s`` > 0.
    """
    base_p = np.ascontiguousarray(base_p, dtype=np.float64)
    base_R = np.ascontiguousarray(base_R, dtype=np.float64)
    q = np.ascontiguousarray(q, dtype=np.float64)
    n = q.shape[0]
    if (base_p.shape != (n, 3) or base_R.shape != (n, 3, 3) or q.shape[1] != kin.n_joints
            or n < 2):
        raise ValueError(f'need N >= 2 frames: base_p (N,3), base_R (N,3,3), q (N,'
                         f'{kin.n_joints}); got {base_p.shape}, {base_R.shape}, {q.shape}')
    if not (dt_s > 0.0 and math.isfinite(dt_s)):
        raise ValueError(f'dt_s must be finite and > 0, got {dt_s!r}')
    for name, arr in (('base_p', base_p), ('base_R', base_R), ('q', q)):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f'{name} contains non-finite values')
    com = np.empty((n - 1, 3))
    h = np.empty((n - 1, 6))
    trajectory_momentum(base_p, base_R, q, float(dt_s), 0, n - 1, kin.arrays, kin.scratch(),
                        com, h)
    return com, h


@numba.njit(cache=True, fastmath=False, nogil=True)
def frame_com(base_p, base_R, q, arrays, scratch, out_com):
    """COM (3,) m of one frame (positions only: cheaper than ``frame_state``)."""
    parent, axis, place_R, place_p, mass, com_local, _, flat_place = arrays
    org, rot = scratch.org, scratch.rot
    n = q.shape[0] + 1
    total = mass[0]
    cx = cy = cz = 0.0
    for i in range(3):
        org[0, i] = base_p[i]
        for j in range(3):
            rot[0, i, j] = base_R[i, j]
    for j in range(n):
        if j > 0:
            pj = parent[j - 1]
            c, s = math.cos(q[j - 1]), math.sin(q[j - 1])
            ax = axis[j - 1]
            flat = flat_place[j - 1]
            _place_joint(rot, org, j, pj, place_R, place_p, flat, ax, c, s)
            total += mass[j]
        m = mass[j]
        cx += m * (org[j, 0] + rot[j, 0, 0] * com_local[j, 0] + rot[j, 0, 1] * com_local[j, 1]
                   + rot[j, 0, 2] * com_local[j, 2])
        cy += m * (org[j, 1] + rot[j, 1, 0] * com_local[j, 0] + rot[j, 1, 1] * com_local[j, 1]
                   + rot[j, 1, 2] * com_local[j, 2])
        cz += m * (org[j, 2] + rot[j, 2, 0] * com_local[j, 0] + rot[j, 2, 1] * com_local[j, 1]
                   + rot[j, 2, 2] * com_local[j, 2])
    out_com[0], out_com[1], out_com[2] = cx / total, cy / total, cz / total
