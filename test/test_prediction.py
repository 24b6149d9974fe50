# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""prediction: the LIPM run forward under a command's ZMP plus the measured offset."""
import math

from footstep_planner.lipm.prediction import command_zmp_pieces, lipm_forward
from footstep_planner.lipm.simulator import LipmSimulator
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np

OMEGA = math.sqrt(9.80665 / 0.62)


def test_lipm_forward_matches_an_rk4_simulation_with_the_zmp_held():
    """Against the independent RK4 pendulum of lipm_sim, 1 kHz, ZMP held for 80 ms."""
    sim = LipmSimulator(com_height_m=0.62, mass_kg=53.0, gravity_mps2=9.80665, dt_s=1e-4)
    sim.com[:] = (0.03, -0.01)
    sim.com_vel[:] = (0.4, 0.1)
    for _ in range(800):
        sim.step(np.array([0.08, 0.0]), (0.0, 0.0))
    com, vel = lipm_forward((0.03, -0.01), (0.4, 0.1), [((0.08, 0.0), 0.08)], OMEGA)
    assert np.allclose(com, sim.com, atol=1e-7) and np.allclose(vel, sim.com_vel, atol=1e-6)


def test_standing_holds_the_measured_zmp():
    (zmp, h), = command_zmp_pieces((0.05, 0.01), 1.0, 1.02)
    assert zmp == (0.05, 0.01) and math.isclose(h, 0.02)
    assert command_zmp_pieces((0.05, 0.01), 1.0, 1.0) == []


@settings(max_examples=200, deadline=None)
@given(t0=st.floats(0.0, 2e9), start=st.integers(-50, 1100), lead_ms=st.floats(0.0, 300.0),
       frac=st.floats(0.0, 1.0))
def test_pieces_cover_the_interval_and_carry_the_offset(t0, start, lead_ms, frac):
    """
    Check that the pieces tile [from, to] exactly and carry the offset.

    The loop ends for any times, also on sample boundaries far from 0 where the floor of
    (t - t0)/dt rounds; each piece is the command's ZMP plus the offset measured at the
    start.
    """
    dt = 0.005
    ref = np.stack([np.arange(1001) * 1e-3, np.zeros(1001)], axis=1)
    t_from = t0 + (start + frac) * dt
    t_to = t_from + lead_ms * 1e-3
    pieces = command_zmp_pieces((0.3, 0.02), t_from, t_to, (t0, dt, ref))
    total = sum(h for _, h in pieces)
    assert math.isclose(total, max(t_to - t_from, 0.0), rel_tol=1e-9, abs_tol=1e-6)
    assert all(h > 0 for _, h in pieces) and len(pieces) <= 1001 + 2
    if pieces:
        assert math.isclose(pieces[0][0][1], 0.02, abs_tol=1e-12)
