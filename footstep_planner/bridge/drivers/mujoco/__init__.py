# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
HRP3L-JSK in MuJoCo behind the motor-driver interface (``driver: mujoco``).

:mod:`.model` generates the model from the URDF, :mod:`.sensors` reads the force/torque
sensors and the IMU, :mod:`.driver` runs the simulation as a ``MotorDriver``.
"""
