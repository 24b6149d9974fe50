# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The simulator's truth is kept apart: only the bridge's publisher, the judges and the drawing.

Neither the planner (runtime, optimizer, whole body, LIPM, its node) nor the robot side's
estimate and stabiliser may read ``sim/ground_truth``, ``ground_truth()`` or the judge: a
recovery that used the truth would be judged by what it already knew.
"""
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / 'footstep_planner'
KEPT_APART = ('runtime', 'optimizer', 'whole_body', 'lipm', 'bridge/drivers/stabilizer',
              'bridge/estimator.py', 'bridge/core.py', 'nodes/planner_node.py')
WORDS = ('ground_truth', 'BaseTruth', 'truth_judge', 'base_truth')


@pytest.mark.parametrize('part', KEPT_APART)
def test_no_planner_or_estimate_code_reads_the_truth(part):
    path = ROOT / part
    files = [path] if path.is_file() else sorted(path.rglob('*.py'))
    assert files
    for f in files:
        text = f.read_text()
        assert not [w for w in WORDS if w in text], f
