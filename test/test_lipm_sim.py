# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The independent LIPM simulation against the pendulum's closed-form solution."""
import math

from footstep_planner.lipm.simulator import (clip_to_polygon, convex_hull, DcmStabilizer,
                                             LipmSimulator, support_polygon)
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np


@settings(max_examples=30, deadline=None)
@given(x0=st.floats(-0.1, 0.1), v0=st.floats(-0.5, 0.5), p=st.floats(-0.1, 0.1))
def test_rk4_matches_the_closed_form_pendulum(x0, v0, p):
    sim = LipmSimulator(dt_s=0.001, com=(x0, 0.0), com_vel=(v0, 0.0))
    for _ in range(500):
        sim.step((p, 0.0))
    w, t = sim.omega, 0.5
    x = p + (x0 - p) * math.cosh(w * t) + v0 / w * math.sinh(w * t)
    assert abs(sim.com[0] - x) < 1e-9
    assert abs(sim.time_s - t) < 1e-12


def test_constant_force_shifts_the_equilibrium():
    sim = LipmSimulator(mass_kg=50.0)
    f = 20.0
    p_eq = -f / (sim.mass_kg * sim.omega ** 2)  # x'' = 0 where omega^2 (x - p) = -F/m
    sim.com[:] = (0.0, 0.0)
    sim.step((-p_eq, 0.0), (f, 0.0))
    assert abs(sim.com_acc[0]) < 1e-9


def test_stabiliser_brings_a_perturbed_dcm_back():
    sim = LipmSimulator(com_vel=(0.1, -0.05))
    stab = DcmStabilizer(sim.omega, gain_per_s=2.0)
    poly = support_polygon([(0.0, 0.1), (0.0, -0.1)])
    for _ in range(3000):
        p = clip_to_polygon(stab.zmp(sim.com, sim.com_vel, (0, 0), (0, 0), (0, 0)), poly)
        sim.step(p)
    assert np.linalg.norm(sim.dcm) < 1e-3


def test_without_support_the_pendulum_falls():
    sim = LipmSimulator(com_vel=(0.8, 0.0))
    stab = DcmStabilizer(sim.omega)
    poly = support_polygon([(0.0, 0.1), (0.0, -0.1)])
    for _ in range(2000):
        sim.step(clip_to_polygon(stab.zmp(sim.com, sim.com_vel, (0, 0), (0, 0), (0, 0)), poly))
    assert sim.com[0] > 1.0


@settings(max_examples=50, deadline=None)
@given(px=st.floats(-0.5, 0.5), py=st.floats(-0.5, 0.5))
def test_clip_keeps_inside_points_and_projects_outside_ones(px, py):
    poly = support_polygon([(0.0, 0.1), (0.05, -0.1)])
    q = clip_to_polygon((px, py), poly)
    # the result is inside (or on) the polygon, and no polygon vertex is closer to p
    edges = np.roll(poly, -1, axis=0) - poly
    rel = q - poly
    assert np.all(edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0] >= -1e-12)
    d = np.linalg.norm(q - (px, py))
    assert d <= np.min(np.linalg.norm(poly - (px, py), axis=1)) + 1e-12


def test_convex_hull_of_a_square_with_interior_points():
    pts = [(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5), (0.2, 0.7)]
    assert len(convex_hull(pts)) == 4
