# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Where the simulated robot is: leg forward kinematics with a stance sole anchored.

The mock has no floor contact solver. Instead, one sole in contact (the *anchor*) is fixed
in the world; the waist pose follows from the leg joints by forward kinematics
(Pinocchio, ``hrp3l_description``), and so do the commanded COM and the other sole.
Contacts change the way a real foot's do: the free sole *lands* when it comes within
``contact_height_m`` of the floor (its pose is then projected flat onto z = 0 and kept), and
a sole in contact *lifts off* when the commanded motion raises it above the other one by
more than ``contact_height_m``; if that sole was the anchor, the anchor passes to the other.
Lengths in m, angles in rad.
"""
from __future__ import annotations

import math

import hrp3l_description as hrp
import numpy as np

SIDES = ('left', 'right')
#: in double support the anchor passes to the other sole once it is this much lower (m):
#: far below any lift, far above the rounding of two soles on the floor
ANCHOR_SWAP_M = 1e-4


def _flat(pose):
    """Project ``pose`` (pinocchio.SE3) onto the floor: z = 0, yaw kept, roll/pitch dropped."""
    import pinocchio as pin
    yaw = math.atan2(pose.rotation[1, 0], pose.rotation[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return pin.SE3(rot, np.array([pose.translation[0], pose.translation[1], 0.0]))


def yaw_of(pose) -> float:
    """Heading (rad) of a pose's x axis in the floor plane."""
    return math.atan2(pose.rotation[1, 0], pose.rotation[0, 0])


class AnchoredKinematics:
    """
    Forward kinematics of the 12 leg joints with the anchor sole fixed on the floor.

    ``update(joints)`` recomputes everything for new joint angles (rad, JOINT_NAMES order):
    waist pose, COM (3,) m, both soles, force-sensor and IMU poses in the world, and updates
    the contacts. Starts standing: both soles in contact where the standing posture puts them.
    """

    def __init__(self, contact_height_m: float = 0.005, model=None):
        import pinocchio as pin
        self._pin = pin
        self.model = model if model is not None else hrp.load_model()
        self.data = self.model.createData()
        self.contact_height_m = float(contact_height_m)
        self._q = hrp.standing_configuration()
        fid = self.model.getFrameId
        self._sole_ids = {s: fid(f) for s, f in zip(SIDES, hrp.SOLE_FRAMES)}
        self._sensor_ids = {s: fid(f) for s, f in zip(SIDES, hrp.FORCE_SENSOR_FRAMES)}
        self._imu_id = fid(hrp.IMU_FRAME)
        self._forward(self._q[7:])
        # standing: the waist placement of standing_configuration() puts both soles on z = 0
        self.waist = pin.SE3(self.data.oMf[fid(hrp.BASE_LINK)])
        self.contact_pose = {s: _flat(self.waist * self._rel_sole[s]) for s in SIDES}
        self.in_contact = dict.fromkeys(SIDES, True)
        self.anchor = 'left'
        self.com = np.zeros(3)
        self.sole: dict = {}
        self.update(self._q[7:])

    def _forward(self, joints) -> None:
        """Run waist-frame FK: the COM and the frame placements relative to the waist."""
        pin = self._pin
        q = self._q
        q[:6] = 0.0
        q[6] = 1.0
        q[7:] = joints
        pin.framesForwardKinematics(self.model, self.data, q)
        self._com_rel = pin.centerOfMass(self.model, self.data, q, False).copy()
        self._rel_sole = {s: pin.SE3(self.data.oMf[i]) for s, i in self._sole_ids.items()}
        self._rel_sensor = {s: pin.SE3(self.data.oMf[i]) for s, i in self._sensor_ids.items()}
        self._rel_imu = pin.SE3(self.data.oMf[self._imu_id])

    def update(self, joints) -> bool:
        """Place the robot for joint angles (12,) rad; return True if the contacts changed."""
        self._forward(joints)
        changed = self._update_contacts()
        self._place()
        return changed

    def _place(self) -> None:
        a = self.anchor
        self.waist = self.contact_pose[a] * self._rel_sole[a].inverse()
        self.com = self.waist.act(self._com_rel)
        self.sole = {s: self.waist * self._rel_sole[s] for s in SIDES}
        self.imu = self.waist * self._rel_imu

    def _update_contacts(self) -> bool:
        a = self.anchor
        o = 'right' if a == 'left' else 'left'
        # the other sole seen from the anchor sole (same for any anchor placement)
        rel = self._rel_sole[a].inverse() * self._rel_sole[o]
        height_m = float(rel.translation[2])
        h = self.contact_height_m
        if self.in_contact[o]:
            if height_m > h:            # the other sole lifts off
                self.in_contact[o] = False
                return True
            if height_m < -h:           # the anchor rises above the other: it lifts off
                self.in_contact[a] = False
                self.anchor = o
                return True
            if height_m < -ANCHOR_SWAP_M:
                # both down, the anchor starting to rise: the lower sole is the one the robot
                # stands on. Kept as anchor, a sole that is lifting would carry the body down
                # and back with it for its first contact_height_m, which saturates the
                # stabiliser (the design note)
                self.anchor = o
                return True
            return False
        if height_m <= h:               # the free sole lands: keep where it touched down
            self.in_contact[o] = True
            self.contact_pose[o] = _flat(self.contact_pose[a] * rel)
            return True
        return False

    # --- read-outs ------------------------------------------------------------------------
    def soles_in_contact(self) -> list:
        """Return ``[(x, y, yaw), ...]`` (m, m, rad) of the sole-rectangle centres in contact."""
        out = []
        for s in SIDES:
            if self.in_contact[s]:
                pose = self.contact_pose[s]
                centre = pose.act(np.array([hrp.FOOT_CENTER_X_M, 0.0, 0.0]))
                out.append((float(centre[0]), float(centre[1]), yaw_of(pose)))
        return out

    def sensor_pose(self, side: str):
        """
        Return the world pose (pinocchio.SE3) of a force-sensor frame.

        From the contact pose when the sole is on the floor (so the wrench geometry is
        exact), else from FK.
        """
        if self.in_contact[side]:
            return self.contact_pose[side] * self._rel_sole[side].inverse() * \
                self._rel_sensor[side]
        return self.waist * self._rel_sensor[side]
