# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The whole body's plans: the input check, the result type, a standing plan."""
from __future__ import annotations

from dataclasses import dataclass, field
import math

from footstep_planner.exceptions import InputError
from footstep_planner.types import JointPlan, RecoveryPlan
import hrp3l_description as hrp
import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def _all_finite(arr) -> bool:
    """Return True when every entry of the 2-D float array is finite (one pass, no mask)."""
    for k in range(arr.shape[0]):
        for j in range(arr.shape[1]):
            if not math.isfinite(arr[k, j]):
                return False
    return True


def check_plan(plan: RecoveryPlan) -> int:
    """Return the plan's sample count; InputError names what is malformed."""
    if not isinstance(plan, RecoveryPlan):
        raise InputError(f'expected a RecoveryPlan, got {type(plan).__name__}')
    n = plan.n_samples
    if not (plan.dt_s > 0.0 and math.isfinite(plan.dt_s)) or not math.isfinite(plan.t0_s):
        raise InputError(f'plan dt_s/t0_s must be finite, dt_s > 0: {plan.dt_s}, {plan.t0_s}')
    if not (plan.com_height_m > 0.0 and math.isfinite(plan.com_height_m)):
        raise InputError(f'plan com_height_m must be finite and > 0: {plan.com_height_m}')
    if n < 3:
        raise InputError(f'plan needs at least 3 samples, has {n}')
    for name, cols in (('zmp_ref', 2), ('com', 2), ('com_vel', 2), ('left_sole', 3),
                       ('right_sole', 3)):
        arr = np.asarray(getattr(plan, name))
        if arr.shape != (n, cols):
            raise InputError(f'plan.{name} must have shape ({n}, {cols}), got {arr.shape}')
        finite = (_all_finite(arr) if arr.dtype == np.float64
                  else bool(np.all(np.isfinite(arr))))
        if not finite:
            raise InputError(f'plan.{name} contains non-finite values')
    return n


@dataclass
class WholeBodyPlan(JointPlan):
    """
    A JointPlan plus the multi-link COM and its velocity of the same frames.

    COM (M, 2) m and velocity (M, 2) m/s, from the momentum by forward differences: what
    the robot's COM does when it executes the joints, which is not the plan's point mass (the
    swing leg, the ZMP correction). The trigger compares the measured state with it.

    ``zmp_offset_m`` (2,) m: the eq. 30-weighted mean of the multi-link ZMP's error over
    the M frames (``zmp_correction.zmp_offset``); always ``zmp_error_m >= |zmp_offset_m|``.
    Over a horizon much longer than 1/omega (the full 5 s) it is the part of the error set
    by the initial state and the legs' angular momentum, which no correction removes.
    ``zmp_error_beyond_offset_m``: how far the error is from the correction's fixed point
    (``zmp_correction.beyond_offset``), i.e. what more iterations could still remove.
    """

    com_multilink: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    com_vel_multilink: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    zmp_offset_m: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    zmp_error_beyond_offset_m: float = math.nan


def standing_plan(n_samples: int = 1000, dt_s: float = 0.005, t0_s: float = 0.0) -> RecoveryPlan:
    """Return a plan that stands still in the nominal posture (warm-up, tests, benchmarks)."""
    n = int(n_samples)
    y = hrp.HIP_OFFSET_Y_M
    zeros2 = np.zeros((n, 2))
    left = np.tile([0.0, y, 0.0], (n, 1))
    right = np.tile([0.0, -y, 0.0], (n, 1))
    ones = np.ones(n, dtype=bool)
    return RecoveryPlan(t0_s=t0_s, dt_s=dt_s, com_height_m=hrp.NOMINAL_COM_HEIGHT_M,
                        footsteps=(), zmp_ref=zeros2.copy(), com=zeros2.copy(),
                        com_vel=zeros2.copy(), left_sole=left, right_sole=right,
                        left_contact=ones, right_contact=ones.copy(), cost=0.0, evaluations=0,
                        feasible=True)
