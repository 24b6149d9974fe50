"""Double-support polygon test against an explicit convex hull (lipm_sim), zero-step target."""
import numpy as np
from hypothesis import given, settings, strategies as st

from footstep_planner.lipm_sim import support_polygon
from footstep_planner.singular_lq import SingularLQ
from footstep_planner.support import inside_double_support, zero_step_target

L, Wd = 0.22, 0.12


def _inside_hull(p, poly, margin):
    # inside the hull and at least `margin` from every edge
    edges = np.roll(poly, -1, axis=0) - poly
    rel = p - poly
    cross = edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]
    return bool(np.all(cross / np.hypot(*edges.T) >= margin))


@settings(max_examples=300, deadline=None)
@given(p=st.tuples(st.floats(-0.4, 0.4), st.floats(-0.4, 0.4)),
       lx=st.floats(-0.2, 0.2), dy=st.floats(0.15, 0.4), rx=st.floats(-0.2, 0.2))
def test_matches_the_convex_hull(p, lx, dy, rx):
    left, right = (lx, dy / 2), (rx, -dy / 2)
    poly = support_polygon([left, right], L, Wd)
    got = inside_double_support(p, left, right, L, Wd, 0.0)
    want = _inside_hull(np.asarray(p), poly, 0.0)
    if got != want:   # only on the boundary within rounding
        edges = np.roll(poly, -1, axis=0) - poly
        rel = np.asarray(p) - poly
        dist = np.abs(edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]) / np.hypot(*edges.T)
        assert dist.min() < 1e-9


def test_margin_shrinks_the_polygon():
    left, right = (0.0, 0.09), (0.0, -0.09)
    assert inside_double_support((0.10, 0.0), left, right, L, Wd, 0.0)
    assert not inside_double_support((0.10, 0.0), left, right, L, Wd, 0.02)
    assert inside_double_support((0.08, 0.0), left, right, L, Wd, 0.02)
    assert not inside_double_support((0.0, 0.16), left, right, L, Wd, 0.0)
    assert not inside_double_support((0.0, 0.0), left, right, L, Wd, 0.07)


def test_zero_step_target_zeroes_eq30():
    lq = SingularLQ(discretization='exact')
    p0, x0, v0 = 0.01, 0.02, 0.15
    q = zero_step_target(p0, x0 + v0 / lq.omega, lq.rho)
    ref = np.r_[p0, p0, np.full(100, q)]
    assert abs(lq.nondivergence_residual(p0, x0, v0, ref)) < 1e-15
