# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Exceptions raised by footstep_planner (one small hierarchy, as in pink)."""


class FootstepPlannerError(Exception):
    """Base class of every error raised on purpose by this package."""


class ConfigurationError(FootstepPlannerError, ValueError):
    """A parameter is missing, of the wrong type or out of range; the message names it."""


class InfeasibleTargetError(FootstepPlannerError):
    """A kinematic target (sole or waist pose) cannot be reached by the robot."""


class InputError(FootstepPlannerError, ValueError):
    """A measurement or command is non-finite, inconsistent or malformed."""


class BagError(FootstepPlannerError):
    """A bag cannot be read or written; the message says where and why."""
