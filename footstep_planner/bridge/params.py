# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Parameters of the hardware bridge (node ``hrp3l_bridge``), declared once as ParamSpecs.

The node declares ROS parameters (with descriptors and ranges) from these specs, and
``config/bridge.yaml`` sets them. Units are in the names. Only the ``push.*`` parameters and
the watchdog timeout may change while the node runs; the rest shape the driver and the
buffers at start-up. ``mock.*`` go to the mock driver; ``mujoco.*``, ``stabilizer.*`` (the
gains of ``bridge/drivers/stabilizer/params.py``) and ``entry_blend_s`` to the MuJoCo one
(doc/design/stabiliser.md, "What the bridge needs").
"""
from __future__ import annotations

from footstep_planner.bridge.drivers.base import PUSH_PROFILES
from footstep_planner.bridge.drivers.stabilizer.params import param_specs, StabilizerParams
from footstep_planner.config import load_param_file, ParamSpec, resolve
from footstep_planner.exceptions import ConfigurationError

NODE_NAME = 'hrp3l_bridge'
STRICT_PREFIXES = ('push.', 'mock.', 'mujoco.', 'stabilizer.')
#: the stabiliser's gains, declared as ``stabilizer.<field>``
STABILIZER_PARAMS = param_specs('stabilizer.')

MUJOCO_PARAMS = (
    ParamSpec('mujoco.timestep_s', 0.001, "MuJoCo's physics step; a longer control period is "
              'cut into such steps (s)', min=0.0001, max=0.005),
    ParamSpec('mujoco.friction', 0.8, 'sliding friction coefficient of the soles on the '
              'floor, at least the 0.8 the design assumes', min=0.8, max=3.0),
    ParamSpec('mujoco.servo_kp_nm_per_rad', 6000.0, 'position servo stiffness of every '
              'joint (N m/rad)', min=1.0, max=1.0e6),
    ParamSpec('mujoco.servo_kv_nms_per_rad', 60.0, 'position servo damping of every joint '
              '(N m s/rad)', min=0.0, max=1.0e5),
    ParamSpec('mujoco.armature_kgm2', 0.1, 'reflected rotor inertia added to every joint '
              '(kg m^2)', min=0.0, max=10.0),
    ParamSpec('mujoco.push_height_m', 0.803, 'height above the floor, standing, where '
              'pushes act on the waist (m)', min=0.05, max=2.0),
    ParamSpec('mujoco.contact_threshold_n', 30.0, "the estimator's contact threshold on a "
              "force sensor's normal force (N)", min=1.0, max=1000.0),
    ParamSpec('mujoco.slip_ratio', 0.7, "the estimator's friction ratio (tangential over "
              'normal force) beyond which a loaded sole may be sliding (-)', min=0.05,
              max=3.0),
    ParamSpec('mujoco.fall_height_m', 0.35, 'the robot has fallen when its waist is lower '
              'than this (m)', min=0.01, max=1.0),
    ParamSpec('stabilizer.enabled', True, "run the driver's stabiliser between the commands "
              'and the servos (MuJoCo driver)'),
    ParamSpec('entry_blend_s', 0.05, 'how long a jump into a new trajectory takes to fade '
              'out in the driver, 0 for off (s)', min=0.0, max=1.0),
    ParamSpec('ground_truth_rate_hz', 500.0, 'rate of sim/ground_truth when the driver has '
              "the simulator's truth, at most one a control tick (Hz)", min=100.0,
              max=2000.0),
)

BRIDGE_PARAMS = (
    ParamSpec('driver', 'mock', "motor driver: 'mock' (simulated robot), 'mujoco' (rigid-body "
              "simulation) or 'hrp3l' (the real robot; needs its SDK)",
              choices=('mock', 'mujoco', 'hrp3l')),
    ParamSpec('rate_hz', 1000.0, 'control rate: interpolation, driver cycle, state topics (Hz)',
              min=10.0, max=2000.0),
    ParamSpec('state_divider', 1, 'publish the state topics every n-th tick (1: at rate_hz, '
              'where the control loop always runs)', min=1, max=100),
    ParamSpec('watchdog_timeout_s', 0.5, 'hold the posture when no valid joint_trajectory '
              'arrived for this long, counted from the last message (s)', min=0.005, max=60.0),
    ParamSpec('max_trajectory_points', 10000, 'longest joint_trajectory accepted (points)',
              min=2, max=100000),
    ParamSpec('frame_id', 'odom', 'world frame of com_state, zmp and external_force'),
    ParamSpec('max_step_s', 0.1, 'longest time step handed to the driver in one tick, to '
              'which a longer stall of the executor is cut (s)', min=0.001, max=0.1),
    ParamSpec('diagnostics_period_s', 1.0, 'period of /diagnostics (s)', min=0.1, max=10.0),
    ParamSpec('stats_window_ticks', 2000, 'ticks kept for the tick p50/p99/max', min=100,
              max=100000),
    ParamSpec('push.duration_s', 0.1, 'duration of a push received on external_force (s)',
              min=0.001, max=10.0),
    ParamSpec('push.profile', 'half_sine', 'time profile of a push: the force is its peak '
              "('half_sine') or its value ('constant')", choices=PUSH_PROFILES),
    ParamSpec('push.max_force_n', 3000.0, 'pushes stronger than this are refused (N)',
              min=0.0, max=100000.0),
    ParamSpec('mock.servo_time_constant_s', 0.01, 'first-order servo lag of the mock joints (s)',
              min=0.0001, max=1.0),
    ParamSpec('mock.stabilizer_gain_per_s', 2.0, 'DCM stabiliser gain k of the mock (1/s)',
              min=0.0, max=50.0),
    ParamSpec('mock.stabilizer_max_offset_x_m', 0.08, 'largest stabiliser ZMP offset, x (m)',
              min=0.0, max=1.0),
    ParamSpec('mock.stabilizer_max_offset_y_m', 0.04, 'largest stabiliser ZMP offset, y (m)',
              min=0.0, max=1.0),
    ParamSpec('mock.contact_height_m', 0.005, 'a mock sole within this of the floor is in '
              'contact (m)', min=0.0001, max=0.05),
    ParamSpec('mock.fall_distance_m', 0.3, 'the mock has fallen when its COM is this far '
              'outside the support polygon (m)', min=0.01, max=2.0),
) + MUJOCO_PARAMS + STABILIZER_PARAMS

RUNTIME_MUTABLE = ('watchdog_timeout_s', 'push.duration_s', 'push.profile', 'push.max_force_n')


def load_bridge_params(path=None) -> dict:
    """Resolve bridge parameters from a parameter file (default: ``config/bridge.yaml``)."""
    from footstep_planner.resources import share_path
    path = path if path is not None else share_path('config', 'bridge.yaml')
    return resolve(BRIDGE_PARAMS, load_param_file(path, NODE_NAME), STRICT_PREFIXES)


def driver_kwargs(values: dict) -> dict:
    """
    Return constructor arguments of the selected driver from resolved parameters.

    Raises:
        ConfigurationError: ``stabilizer.servo_kp_nm_per_rad`` is not the MuJoCo servos'
            stiffness ``mujoco.servo_kp_nm_per_rad`` (the sag feed-forward would be wrong).

    """
    if values['driver'] == 'mujoco':
        return _mujoco_kwargs(values)
    if values['driver'] != 'mock':
        return {}
    return {'servo_time_constant_s': values['mock.servo_time_constant_s'],
            'stabilizer_gain_per_s': values['mock.stabilizer_gain_per_s'],
            'stabilizer_max_offset_m': (values['mock.stabilizer_max_offset_x_m'],
                                        values['mock.stabilizer_max_offset_y_m']),
            'contact_height_m': values['mock.contact_height_m'],
            'fall_distance_m': values['mock.fall_distance_m'],
            'max_substep_s': min(0.001, 1.0 / values['rate_hz'])}


def stabilizer_params(values: dict) -> StabilizerParams:
    """Return the ``StabilizerParams`` of the resolved ``stabilizer.*`` parameters."""
    n = len('stabilizer.')
    return StabilizerParams(**{s.name[n:]: values[s.name] for s in STABILIZER_PARAMS})


def _mujoco_kwargs(values: dict) -> dict:
    """Return the ``MujocoDriver`` arguments: physics, servos, stabiliser, entry blend."""
    kp = values['mujoco.servo_kp_nm_per_rad']
    stabilizer = stabilizer_params(values) if values['stabilizer.enabled'] else None
    if stabilizer is not None and stabilizer.servo_kp_nm_per_rad != kp:
        raise ConfigurationError(
            f'stabilizer.servo_kp_nm_per_rad ({stabilizer.servo_kp_nm_per_rad}) must equal '
            f'mujoco.servo_kp_nm_per_rad ({kp}): the sag feed-forward divides by it')
    return {'timestep_s': values['mujoco.timestep_s'], 'friction': values['mujoco.friction'],
            'servo_kp_nm_per_rad': kp,
            'servo_kv_nms_per_rad': values['mujoco.servo_kv_nms_per_rad'],
            'armature_kgm2': values['mujoco.armature_kgm2'],
            'push_height_m': values['mujoco.push_height_m'],
            'contact_threshold_n': values['mujoco.contact_threshold_n'],
            'fall_height_m': values['mujoco.fall_height_m'],
            'slip_ratio': values['mujoco.slip_ratio'],
            'stabilizer': stabilizer, 'entry_blend_s': values['entry_blend_s']}
