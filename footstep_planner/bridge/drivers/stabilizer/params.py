# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The stabiliser's gains, with their units: one table gives the NamedTuple and the ParamSpecs.

The bridge will declare them as ROS parameters (prefix ``stabilizer.``) from
:func:`param_specs`; a driver takes a :class:`StabilizerParams`. The laws they tune are in
:mod:`~footstep_planner.bridge.drivers.stabilizer.feedback`; the design note
(doc/design/stabiliser.md) says why each default is what it is.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from footstep_planner.config import ParamSpec

#: (name, default, description, min, max); the name carries the unit
_TABLE = (
    ('dcm_gain_per_s', 4.0, 'DCM feedback: the DCM error decays at this rate, the desired '
     'ZMP moving (1 + k/omega) times the error (1/s).', 0.0, 50.0),
    ('zmp_margin_m', 0.01, 'the desired ZMP stays this far inside each sole edge (m).',
     0.0, 0.05),
    ('reference_filter_s', 0.01, 'time constant of the low-pass on the reference ZMP (s).',
     0.0, 0.2),
    ('ankle_damping_nms_per_rad', 150.0, 'damping of the ankle admittance: torque error per '
     'sole rotation rate (N m s/rad).', 1.0, 1.0e5),
    ('ankle_return_s', 1.0, 'time constant pulling the ankle correction back to zero (s).',
     0.01, 1.0e3),
    ('ankle_limit_rad', 0.15, 'largest ankle correction, per axis (rad).', 0.0, 0.5),
    ('force_difference_gain_m_per_ns', 2.0e-6, 'foot height rate per newton of '
     'left-minus-right force error, double support only (m/(N s)).', 0.0, 1.0e-3),
    ('force_difference_return_s', 0.5, 'time constant pulling the foot height difference '
     'back to zero (s).', 0.01, 1.0e3),
    ('force_difference_limit_m', 0.02, 'largest foot height difference (m).', 0.0, 0.1),
    ('com_gain_per_s', 0.5, 'waist shift rate per metre of COM error (1/s).', 0.0, 50.0),
    ('com_admittance_per_s', 5.0, 'waist shift rate per metre of ZMP the ankles did not '
     'realise (1/s).', 0.0, 50.0),
    ('waist_return_s', 20.0, 'time constant pulling the waist shift back to zero (s).',
     0.01, 1.0e4),
    ('waist_limit_m', 0.04, 'largest horizontal waist shift (m).', 0.0, 0.2),
    ('waist_rate_limit_mps', 0.3, 'largest speed of the waist shift (m/s): a waist pulled '
     'back fast over feet rolled onto their toes throws the robot off the floor.', 0.0, 10.0),
    ('attitude_gain_per_s', 1.0, 'waist rotation rate per radian of trunk tilt error (1/s).',
     0.0, 50.0),
    ('attitude_return_s', 10.0, 'time constant pulling the waist rotation back to zero (s).',
     0.01, 1.0e4),
    ('attitude_limit_rad', 0.1, 'largest waist rotation, roll and pitch (rad).', 0.0, 0.5),
    ('servo_kp_nm_per_rad', 6000.0, 'servo stiffness the sag feed-forward divides the '
     'static joint torques by (N m/rad).', 1.0, 1.0e6),
    ('gravity_gain', 1.0, 'fraction of the servo sag fed forward (1 = all of it).', 0.0, 2.0),
    ('gravity_filter_s', 0.02, 'time constant of the low-pass on the sag feed-forward (s).',
     0.0, 1.0),
    ('contact_force_n', 30.0, 'a foot whose sensor reads more normal force supports (N).',
     1.0, 1000.0),
    ('unloaded_ankle_return_s', 0.05, "time constant pulling an unloaded foot's ankle "
     'correction back to zero, so it lands flat (s).', 0.001, 1.0e3),
    ('swing_world_weight', 1.0, 'share of the swing foot placed in the world relative to the '
     'stance sole rather than to the tilted waist (0: off, 1: all) (-).', 0.0, 1.0),
    ('swing_height_m', 0.005, "a sole commanded this far above the other one's plane swings "
     '(m).', 0.0005, 0.1),
    ('swing_blend_s', 0.03, 'how long the world placement takes to fade in after lift-off '
     '(s).', 0.0, 1.0),
    ('landing_release_s', 0.1, 'how long the world placement takes to fade out once the '
     'swing foot is loaded (s).', 0.0, 2.0),
)


class StabilizerParams(NamedTuple):
    """Gains of the stabiliser (units in the names; see :data:`_TABLE`)."""

    dcm_gain_per_s: float = 4.0
    zmp_margin_m: float = 0.01
    reference_filter_s: float = 0.01
    ankle_damping_nms_per_rad: float = 150.0
    ankle_return_s: float = 1.0
    ankle_limit_rad: float = 0.15
    force_difference_gain_m_per_ns: float = 2.0e-6
    force_difference_return_s: float = 0.5
    force_difference_limit_m: float = 0.02
    com_gain_per_s: float = 0.5
    com_admittance_per_s: float = 5.0
    waist_return_s: float = 20.0
    waist_limit_m: float = 0.04
    waist_rate_limit_mps: float = 0.3
    attitude_gain_per_s: float = 1.0
    attitude_return_s: float = 10.0
    attitude_limit_rad: float = 0.1
    servo_kp_nm_per_rad: float = 6000.0
    gravity_gain: float = 1.0
    gravity_filter_s: float = 0.02
    contact_force_n: float = 30.0
    unloaded_ankle_return_s: float = 0.05
    swing_world_weight: float = 1.0
    swing_height_m: float = 0.005
    swing_blend_s: float = 0.03
    landing_release_s: float = 0.1

    def checked(self) -> 'StabilizerParams':
        """
        Return these parameters after checking each against its range.

        Raises:
            ValueError: a value that is not finite or lies outside its range.

        """
        for name, _, _, low, high in _TABLE:
            value = float(getattr(self, name))
            if not (math.isfinite(value) and low <= value <= high):
                raise ValueError(f'stabilizer.{name} must be in [{low}, {high}], got {value!r}')
        return self


def param_specs(prefix: str = 'stabilizer.') -> tuple:
    """Return one ``ParamSpec`` per gain, named ``prefix + field``, for the bridge to declare."""
    return tuple(ParamSpec(prefix + name, default, text, min=low, max=high)
                 for name, default, text, low, high in _TABLE)
