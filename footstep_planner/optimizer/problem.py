# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The packed description of one replan that the compiled evaluation reads.

A numba kernel cannot take a Python object cheaply, so everything the cost needs for one
replan (measured state, model constants, limits and power tables) lives in one flat float64
array, filled once per replan and preallocated by the planner. The index names below are
the only place the layout is defined. Lengths in m, times in s, accelerations in m/s^2.
The evaluation writes per-sample values into the scratch area at the end, so a problem
array belongs to one planner (one thread) at a time.
"""
from __future__ import annotations

import math

import numba
import numpy as np

# measured state (world frame)
P0X, P0Y = 0, 1          # current ZMP p0 (m)
XI0X, XI0Y = 2, 3        # divergent component x + xdot/omega (m)
ETA0X, ETA0Y = 4, 5      # convergent component x - xdot/omega (m)
AX, AY = 6, 7            # sole of the foot that steps first ("A") (m)
BX, BY = 8, 9            # sole of the stance foot ("B") (m)
SGN = 10                 # +1 when A is the left foot, -1 when it is the right foot
# model
OMEGA, MU, DT = 11, 12, 13
N_SAMPLES, N_SWING = 14, 15
# steps, swing, limits
W_NOM, STEP_H = 16, 17
L_MAX, W_MIN, W_MAX = 18, 19, 20
HIP_Y = 21
PEN_OFF, PEN_GAIN = 22, 23
REACH = 24               # leg reach (m)
HLEG2 = 25               # (hip-to-ankle height)^2 (m^2)
T1_MIN, T1_MAX = 26, 27  # allowed first landing time after the replan (s)
# foot A already in the air (``set_state``'s ``swing``): 1.0 when it is, else 0.0 (A then
# lifts from AX, AY at LIFT_SAMPLE); its height (m) and velocity (m/s) at sample 0
AIR = 28
AZ, AVX, AVY, AVZ = 29, 30, 31, 32
HEADER = 33
#: section IV: p_ref_0 = p_ref_1 = p0, the first step's swing starts at sample 2 (a fixed
#: part of the formulation, not a parameter: eq. 30's rho^2 term in ``steps`` assumes it)
LIFT_SAMPLE = 2
#: start of the rho^m table (``table_offsets``)
RHO_POW = HEADER
# tables follow: rho^m, mu^m, rho^(N - i) (m, i = 0..N; the reversed copy lets rho^(m - j)
# be read forwards), then for every swing length m = 1..N the row cos(2 pi j / m) (j < m)
# followed by sin(2 pi j / m) (row m starts at TRIG + m (m - 1)): the evaluation reads the
# cycloid phase instead of recurring it, so its loop has no carried dependency.


@numba.njit(cache=True, nogil=True, inline='always')
def table_offsets(n: int) -> tuple:
    """Start indices of the rho^m, mu^m and reversed rho tables and of the trig rows."""
    return RHO_POW, RHO_POW + (n + 1), RHO_POW + 2 * (n + 1), RHO_POW + 3 * (n + 1)


@numba.njit(cache=True, nogil=True, inline='always')
def trig_row(n: int, m: int) -> int:
    """Index of cos(0) in the row of swing length ``m`` (the m sines follow the m cosines)."""
    return RHO_POW + 3 * (n + 1) + m * (m - 1)


@numba.njit(cache=True, nogil=True, inline='always')
def scratch_offset(n: int) -> int:
    """Start of 2 N scratch values the evaluation writes (per-sample maxima candidates)."""
    return HEADER + 3 * (n + 1) + n * (n + 1)


def problem_size(n: int) -> int:
    return scratch_offset(n) + 2 * n


def new_problem(params: dict, omega: float, lam: float, mu: float) -> np.ndarray:
    """
    Return a problem array with the model, limits and tables filled in.

    The state is set later by ``set_state`` (once per replan, no allocation).
    """
    n = int(params['planner.horizon_samples'])
    prob = np.zeros(problem_size(n))
    dt = params['dt_s']
    prob[OMEGA], prob[MU], prob[DT] = omega, mu, dt
    prob[N_SAMPLES] = n
    prob[N_SWING] = max(1, int(round(params['planner.step_duration_s'] / dt)))
    prob[W_NOM] = params['limits.nominal_width_m']
    prob[STEP_H] = params['swing.step_height_m']
    prob[L_MAX] = params['limits.step_length_max_m']
    prob[W_MIN] = params['limits.sole_width_m'] + params['limits.min_inner_distance_m']
    prob[W_MAX] = params['limits.step_width_max_m']
    reach = params['limits.leg_reach_ratio'] * (params['limits.thigh_length_m']
                                                + params['limits.shank_length_m'])
    h_leg = (params['com_height_m'] - params['limits.hip_below_com_m']
             - params['limits.ankle_height_m'])
    prob[REACH] = reach
    prob[HLEG2] = h_leg * h_leg
    prob[HIP_Y] = params['limits.hip_offset_y_m']
    prob[PEN_OFF] = params['planner.penalty_offset_mps2']
    prob[PEN_GAIN] = params['planner.penalty_gain_mps2_per_m']
    o_rho, o_mu, o_rev, _ = table_offsets(n)
    m = np.arange(n + 1, dtype=np.float64)
    prob[o_rho:o_rho + n + 1] = (1.0 / lam) ** m
    prob[o_mu:o_mu + n + 1] = mu ** m
    prob[o_rev:o_rev + n + 1] = (1.0 / lam) ** (n - m)
    for length in range(1, n + 1):
        ang = (2.0 * math.pi / length) * np.arange(length)
        row = trig_row(n, length)
        prob[row:row + length] = np.cos(ang)
        prob[row + length:row + 2 * length] = np.sin(ang)
    return prob


def set_state(prob: np.ndarray, zmp, xi, eta, sole_a, sole_b, a_is_left: bool,
              t1_min_s: float = 0.0, t1_max_s: float = 1e9, swing=None) -> None:
    """
    Write the measured state of one replan into ``prob`` in place.

    ``swing``: None when foot A is on the floor, else its height (m) and velocity (m/s)
    ``(z, vx, vy, vz)``: its first swing then continues from ``sole_a`` at sample 0
    (``swing.fill_first_swing``).
    """
    prob[T1_MIN], prob[T1_MAX] = t1_min_s, t1_max_s
    if swing is None:
        prob[AIR], prob[AZ], prob[AVX], prob[AVY], prob[AVZ] = 0.0, 0.0, 0.0, 0.0, 0.0
    else:
        prob[AIR] = 1.0
        prob[AZ], prob[AVX], prob[AVY], prob[AVZ] = swing
    prob[P0X], prob[P0Y] = zmp[0], zmp[1]
    prob[XI0X], prob[XI0Y] = xi[0], xi[1]
    prob[ETA0X], prob[ETA0Y] = eta[0], eta[1]
    prob[AX], prob[AY] = sole_a[0], sole_a[1]
    prob[BX], prob[BY] = sole_b[0], sole_b[1]
    prob[SGN] = 1.0 if a_is_left else -1.0
