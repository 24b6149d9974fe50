# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Recovery plans for the whole-body tests, built independently of the optimizer.

Three steps after a push: the ZMP is a step function (eq. 30 made to hold by solving the
step scale on each axis with ``SingularLQ.nondivergence_residual``), the COM comes from
``SingularLQ.com_trajectory``, swing soles follow a cycloid.
"""
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.types import Footstep, RecoveryPlan
import numpy as np

HIP_Y = 0.09


def _cycloid(p0, p1, n, height):
    tau = (np.arange(n) + 1) / n
    s = tau - np.sin(2 * np.pi * tau) / (2 * np.pi)
    out = p0[None, :] + s[:, None] * (p1 - p0)[None, :]
    out[:, 2] = height * 0.5 * (1 - np.cos(2 * np.pi * tau))
    return out


def step_plan(vx0=0.3, vy0=0.0, first='right', t_lift=0.05, t_step=0.35, second_ratio=1.2,
              n=1000, dt=0.005, swing_height=0.05, com_height=0.62, x0=(0.0, 0.0)):
    lq = SingularLQ(dt, com_height, discretization='exact')
    ka = int(round(t_lift / dt))
    k1, k2, k3 = ka + int(round(t_step / dt)), ka + 2 * int(round(t_step / dt)), \
        ka + 3 * int(round(t_step / dt))
    sa = -1.0 if first == 'right' else 1.0           # side of the first swing foot
    a0 = np.array([0.0, sa * HIP_Y, 0.0])
    b0 = np.array([0.0, -sa * HIP_Y, 0.0])

    def reference(s, u):
        a1 = np.array([s, sa * HIP_Y + u])
        b2 = np.array([second_ratio * s, -sa * HIP_Y + u])
        a3 = np.array([second_ratio * s, sa * HIP_Y + u])
        ref = np.zeros((n, 2))
        ref[:ka] = [0.0, 0.0]
        ref[ka:k1] = b0[:2]
        ref[k1:k2] = a1
        ref[k2:k3] = b2
        ref[k3:] = 0.5 * (b2 + a3)
        return ref, a1, b2, a3

    state = np.array([x0[0], x0[1]]), np.array([vx0, vy0])
    sol = []
    for ax in range(2):
        def res(v):
            args = (v, 0.0) if ax == 0 else (0.0, v)
            ref = reference(*args)[0]
            return lq.nondivergence_residual(ref[0, ax], state[0][ax], state[1][ax], ref[:, ax])
        r0, r1 = res(0.0), res(1.0)
        sol.append(-r0 / (r1 - r0))
    ref, a1, b2, a3 = reference(*sol)
    com = np.empty((n, 2))
    vel = np.empty((n, 2))
    for ax in range(2):
        com[:, ax], vel[:, ax] = lq.com_trajectory(state[0][ax], state[1][ax], ref[:, ax])
    a = np.tile(a0, (n, 1))
    b = np.tile(b0, (n, 1))
    a1_, b2_, a3_ = (np.r_[v, 0.0] for v in (a1, b2, a3))
    a[ka:k1] = _cycloid(a0, a1_, k1 - ka, swing_height)
    a[k1:k2] = a1_
    a[k2:k3] = _cycloid(a1_, a3_, k3 - k2, swing_height)
    a[k3:] = a3_
    b[k1:k2] = _cycloid(b0, b2_, k2 - k1, swing_height)
    b[k2:] = b2_
    a_contact = np.ones(n, bool)
    a_contact[ka:k1] = False
    a_contact[k2:k3] = False
    b_contact = np.ones(n, bool)
    b_contact[k1:k2] = False
    left, right = (b, a) if first == 'right' else (a, b)
    lc, rc = (b_contact, a_contact) if first == 'right' else (a_contact, b_contact)
    names = ('right', 'left', 'right') if first == 'right' else ('left', 'right', 'left')
    steps = tuple(Footstep(side, float(p[0]), float(p[1]), k * dt)
                  for side, p, k in zip(names, (a1, b2, a3), (k1, k2, k3)))
    return RecoveryPlan(t0_s=0.0, dt_s=dt, com_height_m=com_height, footsteps=steps,
                        zmp_ref=ref, com=com, com_vel=vel, left_sole=left, right_sole=right,
                        left_contact=lc, right_contact=rc, cost=0.0, evaluations=0,
                        feasible=True)
