# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The verdict of a push from the simulator's truth only: whether the robot recovered.

Input: the true waist (``base_link``) pose and twist (``sim/ground_truth``, or
``MujocoDriver.ground_truth()`` through the same adapter) and the joint encoders at the same
stamps (in MuJoCo ``read_joints`` is the simulator's ``qpos`` itself). Pinocchio's forward
kinematics of that configuration give the true COM and COM velocity, the sole frames and
the lowest point of every link's URDF box. Never the robot's own estimate.

**Recovered** when all of these hold:

- ``upright``: the waist stays above 0.45 m and tilts less than 20 deg, over the whole run;
- ``only_soles``: nothing but the soles touches the floor. The MuJoCo model gives only the
  sole boxes collision geometry, so another part would pass through the floor instead of
  touching it: the judge places the URDF's visual box of every link but the two feet (the
  waist, hips, thighs, shanks, ankles) by forward kinematics and requires its lowest
  corner above the floor (z > 0) at every sample;
- ``at_rest``: from 5 s after the last push to the end, the COM is within 3 cm (horizontal)
  of the centre of the final support and slower than 0.05 m/s. The final support is the set
  of soles whose lowest corner is within 5 mm of the floor at the last sample; its centre
  the middle of their sole frames (under the ankles, as the planner's support centre).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
import xml.etree.ElementTree as ElementTree

import hrp3l_description as hrp
import msg_adapters as ma
from msg_adapters.ground_truth import quat_xyzw_to_matrix
import numpy as np

MIN_BASE_HEIGHT_M = 0.45
MAX_TILT_DEG = 20.0
SETTLE_AFTER_S = 5.0
REST_DISTANCE_M = 0.03
REST_SPEED_MPS = 0.05
SOLE_CONTACT_M = 0.005
#: links whose boxes are the feet (their bottom is the sole, which may touch)
FOOT_LINKS = ('l_foot_link', 'r_foot_link')


@dataclass
class TruthSeries:
    """
    Time series of the true state, one row a sample.

    Times (n,) s; waist position (n, 3) m, quaternion (n, 4) x, y, z, w, linear (n, 3)
    m/s and angular (n, 3) rad/s velocity in the world frame; joint positions (n, 12) rad
    and velocities (n, 12) rad/s in ``JOINT_NAMES`` order.
    """

    t: list = field(default_factory=list)
    position: list = field(default_factory=list)
    quat_xyzw: list = field(default_factory=list)
    linear: list = field(default_factory=list)
    angular: list = field(default_factory=list)
    joints: list = field(default_factory=list)
    joint_velocities: list = field(default_factory=list)

    def add(self, base, t_s: float, joints, joint_velocities) -> None:
        """Add a ``msg_adapters.BaseTruth`` at ``t_s`` (s) with the encoders then (rad, rad/s)."""
        self.t.append(float(t_s))
        self.position.append(np.asarray(base.position, dtype=float))
        self.quat_xyzw.append(np.asarray(base.orientation_xyzw, dtype=float))
        self.linear.append(np.asarray(base.linear_velocity, dtype=float))
        self.angular.append(np.asarray(base.angular_velocity, dtype=float))
        self.joints.append(np.asarray(joints, dtype=float))
        self.joint_velocities.append(np.asarray(joint_velocities, dtype=float))

    def add_driver_truth(self, driver, stamp_s: float) -> None:
        """
        Add ``driver.ground_truth()`` and its encoders, stamped ``stamp_s`` (s).

        Through the ``sim/ground_truth`` message and back (``msg_adapters``), so an
        in-process run is judged from exactly what the bridge node would publish.
        """
        msg = ma.ground_truth_to_odometry(driver.ground_truth(), stamp_s)
        joints = driver.read_joints()
        self.add(ma.odometry_to_base_truth(msg), stamp_s, joints.positions, joints.velocities)

    def __len__(self) -> int:
        return len(self.t)


def _rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def link_box_corners(urdf_text: str) -> dict:
    """
    Return ``{link: (8, 3) corners (m) in the link frame}`` of every URDF ``<visual><box>``.

    Raises:
        ValueError: a visual geometry that is not a box (the judge knows boxes only).

    """
    out: dict = {}
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    for link in ElementTree.fromstring(urdf_text).iter('link'):
        for visual in link.iter('visual'):
            box = visual.find('geometry/box')
            if box is None:
                raise ValueError(f"link {link.get('name')}: visual geometry is not a box")
            size = np.array([float(v) for v in box.get('size', '0 0 0').split()])
            origin = visual.find('origin')
            xyz = np.zeros(3) if origin is None else np.array(
                [float(v) for v in origin.get('xyz', '0 0 0').split()])
            rpy = (0.0, 0.0, 0.0) if origin is None else tuple(
                float(v) for v in origin.get('rpy', '0 0 0').split())
            corners = (signs * 0.5 * size) @ _rpy_matrix(*rpy).T + xyz
            out.setdefault(link.get('name'), []).append(corners)
    return {name: np.vstack(c) for name, c in out.items()}


class TruthKinematics:
    """
    Forward kinematics of the true configuration: COM, its velocity, soles, link boxes.

    Args:
        model: a Pinocchio model of ``hrp3l_description.load_model()`` (loaded if None).

    """

    def __init__(self, model=None):
        import pinocchio as pin
        self._pin = pin
        self.model = model if model is not None else hrp.load_model()
        self.data = self.model.createData()
        boxes = link_box_corners(hrp.urdf_path().read_text())
        fid = self.model.getFrameId
        self._bodies = [(name, fid(name), c) for name, c in boxes.items()
                        if name not in FOOT_LINKS]
        self._soles = [fid(name) for name in hrp.SOLE_FRAMES]
        half_l, half_w = 0.5 * hrp.FOOT_LENGTH_M, 0.5 * hrp.FOOT_WIDTH_M
        self._sole_corners = np.array([[hrp.FOOT_CENTER_X_M + sx * half_l, sy * half_w, 0.0]
                                       for sx in (-1, 1) for sy in (-1, 1)])
        self._q = np.zeros(self.model.nq)
        self._v = np.zeros(self.model.nv)

    def evaluate(self, series: TruthSeries, k: int) -> dict:
        """
        Return the true COM and what touches the floor at sample ``k``.

        ``com`` (3,) m, ``com_velocity`` (3,) m/s, ``soles_xy`` (2, 2) m of the sole frames,
        ``sole_low_z`` (2,) m the lowest corner of each sole, ``lowest_z`` (m) and
        ``lowest_link`` the lowest corner of any box but the feet.
        """
        pin, q, v = self._pin, self._q, self._v
        quat = series.quat_xyzw[k]
        rot_t = quat_xyzw_to_matrix(quat).T
        q[:3], q[3:7], q[7:] = series.position[k], quat, series.joints[k]
        v[:3], v[3:6] = rot_t @ series.linear[k], rot_t @ series.angular[k]
        v[6:] = series.joint_velocities[k]
        com = pin.centerOfMass(self.model, self.data, q, v, False).copy()
        pin.updateFramePlacements(self.model, self.data)
        oMf = self.data.oMf
        low_z, low_link = math.inf, ''
        for name, fid, corners in self._bodies:
            z = float(np.min(corners @ oMf[fid].rotation[2] + oMf[fid].translation[2]))
            if z < low_z:
                low_z, low_link = z, name
        soles = np.array([oMf[i].translation[:2] for i in self._soles])
        sole_low = np.array([float(np.min(self._sole_corners @ oMf[i].rotation[2]
                                          + oMf[i].translation[2])) for i in self._soles])
        return {'com': com, 'com_velocity': self.data.vcom[0].copy(), 'soles_xy': soles,
                'sole_low_z': sole_low, 'lowest_z': low_z, 'lowest_link': low_link}


def tilt_deg(quat_xyzw) -> float:
    """Return the angle (deg) between the waist's z axis and the vertical."""
    x, y, _, _ = (float(a) for a in quat_xyzw)
    return math.degrees(math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y)))))


def truth_curves(series: TruthSeries, kinematics: TruthKinematics | None = None) -> dict:
    """
    Return the judged quantities over time (arrays of ``len(series)`` rows).

    ``t`` (s), ``base_z`` (m), ``tilt_deg``, ``com`` (n, 3) m, ``com_velocity`` (n, 3) m/s,
    ``lowest_z`` (m: the lowest corner of a non-foot box) and ``lowest_link``, ``soles_xy``
    (n, 2, 2) m and ``sole_low_z`` (n, 2) m.
    """
    kin = kinematics if kinematics is not None else TruthKinematics()
    rows = [kin.evaluate(series, k) for k in range(len(series))]
    out: dict = {'t': np.asarray(series.t, dtype=float),
                 'base_z': np.array([p[2] for p in series.position]),
                 'tilt_deg': np.array([tilt_deg(q) for q in series.quat_xyzw])}
    for key in ('com', 'com_velocity', 'lowest_z', 'soles_xy', 'sole_low_z'):
        out[key] = np.array([r[key] for r in rows])
    out['lowest_link'] = [r['lowest_link'] for r in rows]
    return out


def judge(curves: dict, last_push_s: float) -> dict:
    """
    Return the verdict of :func:`truth_curves` for a run whose last push started then (s).

    Returns:
        ``{'judge': 'ground_truth', 'recovered', 'reasons' (why not, empty when recovered),
        'criteria' {name: bool}, 'figures' {name: value, SI units in the names}}``.

    """
    t = curves['t']
    if t.size == 0:
        return {'judge': 'ground_truth', 'recovered': False, 'criteria': {},
                'reasons': ['no ground truth: nothing on sim/ground_truth'], 'figures': {}}
    base_z, tilt, low = curves['base_z'], curves['tilt_deg'], curves['lowest_z']
    up = (base_z > MIN_BASE_HEIGHT_M) & (tilt < MAX_TILT_DEG)
    k_low = int(np.argmin(low))
    fig = {'samples': int(t.size), 'duration_s': float(t[-1] - t[0]),
           'rate_hz': float((t.size - 1) / (t[-1] - t[0])) if t[-1] > t[0] else math.nan,
           'min_base_height_m': float(base_z.min()), 'max_tilt_deg': float(tilt.max()),
           'fell_at_s': None if up.all() else float(t[int(np.argmin(up))]),
           'fell_after_push_s': None if up.all() else float(t[int(np.argmin(up))] - last_push_s),
           'lowest_non_sole_z_m': float(low[k_low]),
           'lowest_non_sole_link': curves['lowest_link'][k_low],
           'lowest_non_sole_at_s': float(t[k_low])}
    criteria = {'upright': bool(up.all()), 'only_soles': bool(np.all(low > 0.0))}
    reasons = []
    if not criteria['upright']:
        reasons.append(f"fell at {fig['fell_at_s']:.3f} s ({fig['fell_after_push_s']:.3f} s "
                       f'after the push): waist down to '
                       f"{fig['min_base_height_m']:.3f} m (> {MIN_BASE_HEIGHT_M} m needed), "
                       f"tilt up to {fig['max_tilt_deg']:.1f} deg (< {MAX_TILT_DEG} needed)")
    if not criteria['only_soles']:
        reasons.append(f"{fig['lowest_non_sole_link']} reached {fig['lowest_non_sole_z_m']:.3f} m "
                       f"at {fig['lowest_non_sole_at_s']:.3f} s: not only the soles on the floor")
    criteria['at_rest'], why = _at_rest(curves, last_push_s, fig)
    if why:
        reasons.append(why)
    return {'judge': 'ground_truth', 'recovered': all(criteria.values()),
            'criteria': criteria, 'reasons': reasons, 'figures': fig}


def _at_rest(curves: dict, last_push_s: float, fig: dict) -> tuple:
    """Judge ``at_rest`` (adding its figures to ``fig``): ``(ok, why not or '')``."""
    t = curves['t']
    support = curves['sole_low_z'][-1] < SOLE_CONTACT_M
    fig['final_support'] = [side for side, s in zip(('left', 'right'), support) if s]
    if not support.any():
        return False, 'no sole on the floor at the end: no final support'
    centre = curves['soles_xy'][-1][support].mean(axis=0)
    fig['final_support_centre_xy_m'] = centre.tolist()
    tail = t >= last_push_s + SETTLE_AFTER_S
    fig['final_com_distance_m'] = float(np.linalg.norm(curves['com'][-1, :2] - centre))
    fig['final_com_speed_mps'] = float(np.linalg.norm(curves['com_velocity'][-1, :2]))
    if not tail.any():
        return False, (f'the run ends {t[-1] - last_push_s:.2f} s after the last push: '
                       f'the COM is judged from {SETTLE_AFTER_S} s after it')
    dist = np.linalg.norm(curves['com'][tail, :2] - centre, axis=1)
    speed = np.linalg.norm(curves['com_velocity'][tail, :2], axis=1)
    fig['settled_max_com_distance_m'] = float(dist.max())
    fig['settled_max_com_speed_mps'] = float(speed.max())
    if dist.max() > REST_DISTANCE_M or speed.max() > REST_SPEED_MPS:
        return False, (f'from {SETTLE_AFTER_S} s after the push the COM is up to '
                       f'{dist.max() * 100:.1f} cm from the support centre (<= '
                       f'{REST_DISTANCE_M * 100:.0f} cm) at up to {speed.max():.3f} m/s '
                       f'(<= {REST_SPEED_MPS} m/s)')
    return True, ''
