# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Where the soles are in the world when the planner starts, from joints and COM."""
from __future__ import annotations

import numpy as np


class SoleEstimator:
    """
    World sole positions from the joint angles and the estimated COM, once at start.

    Forward kinematics (Pinocchio) gives COM and soles relative to the waist; with the waist
    upright, ``sole_world = com_world + (sole - com)_waist``. Afterwards the running plan
    says where the soles are.
    """

    def __init__(self):
        import hrp3l_description as hrp
        import pinocchio as pin
        self._pin = pin
        self.model = hrp.load_model()
        self.data = self.model.createData()
        self.q = hrp.standing_configuration()
        self.q[:3] = 0.0
        self.frames = [self.model.getFrameId(f) for f in hrp.SOLE_FRAMES]

    def soles_xy(self, joints, com_world):
        pin = self._pin
        by_name = dict(zip(joints.names, joints.positions))
        self.q[7:] = [by_name[n] for n in self.model.names[2:]]
        pin.framesForwardKinematics(self.model, self.data, self.q)
        com = pin.centerOfMass(self.model, self.data, self.q)
        out = []
        for fid in self.frames:
            rel = self.data.oMf[fid].translation - com
            out.append(np.asarray(com_world[:2]) + rel[:2])
        return tuple(out)
