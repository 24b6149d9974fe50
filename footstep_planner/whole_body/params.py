# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Every parameter of the whole-body generation, declared once (ParamSpec); units in the names."""
from __future__ import annotations

from footstep_planner.config import ParamSpec
import hrp3l_description as hrp

WHOLE_BODY_PARAMS = (
    ParamSpec('whole_body.zmp_tolerance_m', 0.005,
              'ZMP correction stops when the multi-link ZMP is this close to the plan (m)',
              min=1e-5, max=0.1),
    ParamSpec('whole_body.max_zmp_error_m', 0.08,
              'a trajectory whose corrected multi-link ZMP stays further than this from the '
              'plan is infeasible (m)', min=0.001, max=1.0),
    ParamSpec('whole_body.max_iterations', 5, 'cap on ZMP-correction iterations', min=0, max=50),
    ParamSpec('whole_body.window_max_iterations', 50,
              "cap on the first window's ZMP-correction iterations, within max_iterations",
              min=0, max=50),
    ParamSpec('whole_body.stall_ratio', 0.9,
              'stop the correction when an iteration leaves more than this share of the '
              'error (1 = never stop early)', min=0.1, max=1.0),
    ParamSpec('whole_body.height_gain', 1.0,
              "share of the multi-link COM's height change taken off the waist height per "
              'iteration (0 = the waist stays at body_height_m)', min=0.0, max=1.5),
    ParamSpec('whole_body.ilc_gain', 0.8, 'share of the ZMP error fed back per iteration',
              min=0.05, max=1.5),
    ParamSpec('whole_body.body_height_m', round(hrp.standing_waist_height_m(), 4),
              'waist height above the floor, designed in advance (m)', min=0.4, max=0.7),
    ParamSpec('whole_body.floor_height_m', 0.0, 'height of the floor the ZMP lies on (m)',
              min=-1.0, max=1.0),
    ParamSpec('whole_body.window_s', 0.2, 'first window, published in the trigger tick (s)',
              min=0.01, max=1.0),
    ParamSpec('whole_body.horizon_s', 5.0, 'length of the full joint trajectory (s)',
              min=0.1, max=20.0),
    ParamSpec('whole_body.com_alignment_passes', 4,
              "Newton steps putting the first frame's multi-link COM on the measured COM",
              min=0, max=20),
    ParamSpec('whole_body.velocity_alignment_s', 0.1,
              'time constant of the waist lead that starts the multi-link COM at the measured '
              'velocity (s; 0 = no lead)', min=0.0, max=2.0),
    ParamSpec('whole_body.chunk_frames', 100,
              'frames per incremental step of the full trajectory', min=5, max=2000),
)
STRICT_PREFIXES = ('whole_body.',)
