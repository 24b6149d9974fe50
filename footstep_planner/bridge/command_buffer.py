# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The bridge's joint command: the current trajectory, interpolated at the control rate.

Semantics follow ros2_control's JointTrajectoryController (JTC), which is what the
planner's messages are written for:

- a trajectory with ``start_s == 0`` starts on receipt; otherwise at ``start_s`` (s, the
  bridge's clock). Point ``i`` is due at ``start + times_s[i]``;
- a new trajectory replaces the current one at once; if its first point is due later, the
  command moves there from the current command (position and velocity), so nothing jumps;
  if it started in the past, sampling simply begins at the present;
- between points: cubic Hermite on positions and velocities (C1), or linear when the message
  had positions only; after the last point: hold it with zero velocity.

All buffers are preallocated (``max_points``); :meth:`sample` writes into them in place
(a few 12-element numpy operations, no Python loop over joints or points).
Units: s, rad, rad/s.
"""
from __future__ import annotations

from footstep_planner.exceptions import InputError
import numpy as np


class CommandBuffer:
    """Holds a posture or follows one trajectory; ``sample(t)`` writes the command."""

    def __init__(self, initial_positions, max_points: int = 10000):
        q0 = np.asarray(initial_positions, dtype=np.float64)
        if q0.ndim != 1 or not np.isfinite(q0).all():
            raise InputError('CommandBuffer: initial positions must be a finite 1-D array')
        self.n_joints = q0.size
        self.max_points = int(max_points)
        cap = self.max_points + 1  # + the "from the current command" point
        self._t = np.zeros(cap)
        self._q = np.zeros((cap, self.n_joints))
        self._v = np.zeros((cap, self.n_joints))
        self._n = 0                 # points of the active trajectory (0: holding)
        self._seg = 0
        self._linear = False
        self.position = q0.copy()   # the last command written by sample()
        self.velocity = np.zeros(self.n_joints)
        self._w = np.zeros(4)       # Hermite basis weights, reused

    # --- state ----------------------------------------------------------------------------
    @property
    def active(self) -> bool:
        """Return True while a trajectory is loaded (until its last point is reached)."""
        return self._n > 0

    def hold(self, positions=None) -> None:
        """Drop the trajectory and hold ``positions`` (default: the last command)."""
        if positions is not None:
            q = np.asarray(positions, dtype=np.float64)
            if q.shape != (self.n_joints,) or not np.isfinite(q).all():
                raise InputError('CommandBuffer.hold: positions must be finite, '
                                 f'shape ({self.n_joints},)')
            self.position[:] = q
        self.velocity[:] = 0.0
        self._n = 0

    def load(self, traj, now_s: float) -> None:
        """
        Replace the trajectory by ``traj``, received at ``now_s`` (s, bridge clock).

        ``traj`` is a validated ``msg_adapters.TrajectoryArrays``, columns in this buffer's
        joint order; InputError if it does not fit the buffer.
        """
        n = traj.times_s.shape[0]
        if n == 0 or traj.positions.shape != (n, self.n_joints):
            raise InputError(f'CommandBuffer.load: {traj.positions.shape} points do not fit '
                             f'{self.n_joints} joints')
        if n > self.max_points:
            raise InputError(f'trajectory of {n} points exceeds max_points {self.max_points}')
        start = now_s if traj.start_s == 0.0 else traj.start_s
        first_due = start + traj.times_s[0]
        k = 0
        if first_due > now_s:  # move from where the command is now to the first point
            self._t[0] = now_s
            self._q[0] = self.position
            self._v[0] = self.velocity
            k = 1
        self._t[k:k + n] = start + traj.times_s
        self._q[k:k + n] = traj.positions
        self._linear = traj.velocities is None
        if self._linear:
            self._v[k:k + n] = 0.0
            if k:
                self._v[0] = 0.0
        else:
            self._v[k:k + n] = traj.velocities
        self._n = k + n
        self._seg = 0

    # --- the control-rate call ------------------------------------------------------------
    def sample(self, t_s: float) -> np.ndarray:
        """
        Write the command at ``t_s`` (s) into ``self.position`` / ``self.velocity``.

        Returns ``self.position`` (rad), overwritten by the next call.
        """
        n = self._n
        if n == 0:
            return self.position  # holding: position already is the held posture
        t = self._t
        if t_s >= t[n - 1]:
            self.position[:] = self._q[n - 1]
            self.velocity[:] = 0.0
            self._n = 0     # finished: hold the last point
            return self.position
        if t_s <= t[0]:
            self.position[:] = self._q[0]
            self.velocity[:] = self._v[0]
            return self.position
        seg = self._seg
        if t_s < t[seg]:    # time went back (clock adjusted): search from the start
            seg = 0
        while t_s >= t[seg + 1]:
            seg += 1
        self._seg = seg
        self._interpolate(seg, t_s)
        return self.position

    def _interpolate(self, seg: int, t_s: float) -> None:
        h = self._t[seg + 1] - self._t[seg]
        s = (t_s - self._t[seg]) / h
        q0, q1 = self._q[seg], self._q[seg + 1]
        pos, vel = self.position, self.velocity
        if self._linear:
            np.subtract(q1, q0, out=vel)
            np.multiply(vel, 1.0 / h, out=vel)
            np.multiply(vel, s * h, out=pos)
            np.add(pos, q0, out=pos)
            return
        v0, v1 = self._v[seg], self._v[seg + 1]
        s2, s3 = s * s, s * s * s
        # cubic Hermite basis h00, h10 (x h), h01, h11 (x h) and their derivatives / h
        w = self._w
        w[:] = (2 * s3 - 3 * s2 + 1, (s3 - 2 * s2 + s) * h, -2 * s3 + 3 * s2, (s3 - s2) * h)
        np.multiply(q0, w[0], out=pos)
        pos += w[1] * v0
        pos += w[2] * q1
        pos += w[3] * v1
        w[:] = ((6 * s2 - 6 * s) / h, 3 * s2 - 4 * s + 1, (-6 * s2 + 6 * s) / h, 3 * s2 - 2 * s)
        np.multiply(q0, w[0], out=vel)
        vel += w[1] * v0
        vel += w[2] * q1
        vel += w[3] * v1
