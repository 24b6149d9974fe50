# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""msg_adapters.markers: footsteps as a MarkerArray."""
import math

from footstep_planner.types import Footstep
import msg_adapters as ma
import pytest
from visualization_msgs.msg import Marker

STEPS = (Footstep('right', 0.1, -0.1, 0.8), Footstep('left', 0.25, 0.12, 1.3))


def test_markers_clear_then_one_cube_and_label_per_step():
    arr = ma.footsteps_to_markers(STEPS, 'odom', sole_length_m=0.2, sole_width_m=0.1)
    kinds = [(m.type, m.action) for m in arr.markers]
    assert kinds[0][1] == Marker.DELETEALL
    cubes = [m for m in arr.markers if m.type == Marker.CUBE]
    labels = [m for m in arr.markers if m.type == Marker.TEXT_VIEW_FACING]
    assert len(cubes) == len(labels) == 2
    assert [(c.pose.position.x, c.pose.position.y) for c in cubes] == [
        (0.1, -0.1), (0.25, 0.12)]
    assert (cubes[0].scale.x, cubes[0].scale.y) == (0.2, 0.1)
    assert cubes[0].color != cubes[1].color  # left and right are told apart
    assert labels[1].text.startswith('2 L') and 't=1.300' in labels[1].text
    ids = [(m.ns, m.id) for m in arr.markers[1:]]
    assert len(set(ids)) == len(ids)  # RViz replaces markers sharing (ns, id)
    assert all(m.header.frame_id == 'odom' for m in arr.markers)


def test_no_steps_still_clears_the_display():
    arr = ma.footsteps_to_markers((), 'odom')
    assert len(arr.markers) == 1 and arr.markers[0].action == Marker.DELETEALL


@pytest.mark.parametrize('steps, kwargs', [
    ((Footstep('left', math.nan, 0.0, 1.0),), {}),
    ((Footstep('up', 0.0, 0.0, 1.0),), {}),
    (STEPS, {'sole_length_m': 0.0}),
    (STEPS, {'sole_width_m': math.inf})])
def test_bad_input_is_refused(steps, kwargs):
    with pytest.raises(ma.AdapterError):
        ma.footsteps_to_markers(steps, 'odom', **kwargs)
