# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
What a recorded push recovery shows: time series from a bag, a verdict, and plots.

Reads a bag written by ``footstep-planner record`` (or ``ros2 bag record``) through the
bag reader and ``msg_adapters``, so the figures come from what was really on the wire.
Plots follow the paper's Fig. 3 (push force) and Fig. 4 (planned and measured COM and
ZMP), plus a top view of soles and steps.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
from pathlib import Path

from footstep_planner.bags.reader import BagReader
import msg_adapters as ma
import numpy as np

TOPICS = ('/com_state', '/zmp', '/external_force', '/planned_com', '/planned_zmp',
          '/planned_footsteps', '/joint_trajectory', '/diagnostics', '/joint_states',
          '/sim/ground_truth')


@dataclass
class Recording:
    """Time series (s, m, N) of one recording; times relative to ``t_zero_s`` (epoch s)."""

    t_zero_s: float
    com_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    com: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    com_vel: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    zmp_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    zmp: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    force_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    force: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    planned_com: list = field(default_factory=list)     # [(times (n,), xyz (n, 3))]
    planned_zmp: list = field(default_factory=list)
    footsteps: tuple = ()                                # Footsteps of the last plan
    first_footsteps: tuple = ()                          # the steps decided at the trigger
    trajectory_stamps_s: list = field(default_factory=list)
    planner_diagnostics: dict = field(default_factory=dict)  # the last values, by key
    driver_diagnostics: dict = field(default_factory=dict)   # the bridge's driver status
    driver_reports: list = field(default_factory=list)       # [(t s, values)], each of them
    initial_soles_xy: tuple = ()   # (left, right) before anything moved, from FK
    decode_errors: int = 0
    # the simulator's truth (sim/ground_truth, MuJoCo only) and every encoder sample, both
    # by their header stamps (s since t_zero_s), to pair them for the truth judge
    truth: list = field(default_factory=list)           # msg_adapters.BaseTruth
    joints_t: list = field(default_factory=list)
    joints: list = field(default_factory=list)          # (12,) rad each
    joint_velocities: list = field(default_factory=list)  # (12,) rad/s each


def read_recording(bag_path, t_zero_s: float | None = None) -> Recording:
    """
    Load the topics of a push-recovery recording.

    Args:
        bag_path: the bag (directory, ``.mcap`` or ``.db3``).
        t_zero_s: the recording's time zero (s, epoch); default the first message's log
            time.

    Returns:
        The :class:`Recording`, times in s since ``t_zero_s``.

    """
    reader = BagReader(bag_path)
    start_ns, _ = reader.time_range_ns()
    rec = Recording(t_zero_s=start_ns * 1e-9 if t_zero_s is None else t_zero_s)
    com_t, com, vel, zmp_t, zmp, f_t, force = [], [], [], [], [], [], []
    first_joints = None
    for raw in reader.messages(TOPICS):
        try:
            msg = reader.decode(raw)
        except Exception:
            rec.decode_errors += 1
            continue
        t = raw.log_time_ns * 1e-9 - rec.t_zero_s
        topic = raw.topic
        try:
            if topic == '/com_state':
                s = ma.odometry_to_com_state(msg)
                com_t.append(t)
                com.append(s.position)
                vel.append(s.velocity)
            elif topic == '/joint_states':
                joints = ma.joint_state_to_sample(msg)
                first_joints = joints if first_joints is None else first_joints
                rec.joints_t.append(joints.stamp_s - rec.t_zero_s)
                rec.joints.append(joints.positions)
                rec.joint_velocities.append(joints.velocities)
            elif topic == '/sim/ground_truth':
                rec.truth.append(ma.odometry_to_base_truth(msg))
            elif topic == '/zmp':
                zmp_t.append(t)
                zmp.append(ma.point_to_zmp(msg).position)
            elif topic == '/external_force':
                f_t.append(t)
                force.append(ma.wrench_to_sample(msg).force)
            else:
                _add_plan_or_report(rec, topic, msg, t)
        except ma.AdapterError:
            rec.decode_errors += 1
    rec.com_t, rec.com, rec.com_vel = np.array(com_t), np.array(com), np.array(vel)
    rec.zmp_t, rec.zmp = np.array(zmp_t), np.array(zmp)
    rec.force_t, rec.force = np.array(f_t), np.array(force)
    if first_joints is not None and com:
        from footstep_planner.runtime.sole_estimator import SoleEstimator
        left, right = SoleEstimator().soles_xy(first_joints, com[0])
        rec.initial_soles_xy = (tuple(left), tuple(right))
    return rec


def _add_plan_or_report(rec: Recording, topic: str, msg, t: float) -> None:
    """Add one message of the plans or the diagnostics, logged at ``t`` (s), to ``rec``."""
    if topic in ('/planned_com', '/planned_zmp'):
        times, xyz = ma.path_to_arrays(msg)
        target = rec.planned_com if topic == '/planned_com' else rec.planned_zmp
        target.append((times - rec.t_zero_s, xyz))
    elif topic == '/planned_footsteps':
        rec.footsteps = ma.path_to_footsteps(msg)
        if rec.footsteps and not rec.first_footsteps:
            rec.first_footsteps = rec.footsteps
    elif topic == '/joint_trajectory':
        rec.trajectory_stamps_s.append(ma.time_to_s(msg.header.stamp) - rec.t_zero_s)
    elif topic == '/diagnostics':
        _, statuses = ma.diagnostics_from_msg(msg)
        for name, _level, _message, values in statuses:
            if name == 'footstep_planner: tick':   # not its walking status
                rec.planner_diagnostics = values
            elif name.endswith(': driver'):
                rec.driver_diagnostics = values
                rec.driver_reports.append((t, values))


def reported_soles_xy(driver_values: dict):
    """
    Return the (left, right) sole positions (m, world) of one driver report.

    The report is the values of the bridge's ``hrp3l_bridge: driver`` diagnostics; None if
    it does not give them.
    """
    d = driver_values
    try:
        return ((float(d['left_sole_x']), float(d['left_sole_y'])),
                (float(d['right_sole_x']), float(d['right_sole_y'])))
    except (KeyError, ValueError, TypeError):
        return None


def reports_fallen(driver_values: dict) -> bool:
    """Return whether the driver report says the robot has fallen (the mock latches it)."""
    return str(driver_values.get('fallen', 'false')).lower() == 'true'


def final_soles_xy(rec: Recording):
    """
    Return the (left, right) sole positions (m) at the end of the recording.

    The robot's own report (the bridge's driver diagnostics) when it gives them, else the
    last planned step of each side.
    """
    reported = reported_soles_xy(rec.driver_diagnostics)
    if reported is not None:
        return reported
    final = dict(zip(('left', 'right'), rec.initial_soles_xy))
    for step in rec.footsteps:
        final[step.side] = (step.x, step.y)
    return final.get('left'), final.get('right')


def support_centre(final_soles_xy):
    """Midpoint (x, y) of the two soles, or None if either side is unknown."""
    if final_soles_xy is None or any(xy is None for xy in final_soles_xy):
        return None
    return np.mean(np.asarray(final_soles_xy, dtype=float), axis=0)


def recovered(rec: Recording, final_soles_xy, tolerance_m: float = 0.02,
              rest_speed_mps: float = 0.05, settle_s: float = 0.5,
              until_s: float | None = None) -> bool:
    """
    Return whether the COM came to rest over the support centre of ``final_soles_xy``.

    Within ``tolerance_m`` (m) of it and slower than ``rest_speed_mps`` (m/s) over the last
    ``settle_s`` (s) of the recording, or of its part before ``until_s`` (s, the
    recording's time; e.g. the next push). False if a sole's place is unknown.
    """
    centre = support_centre(final_soles_xy)
    upto = rec.com_t < (math.inf if until_s is None else until_s)
    if not np.any(upto) or centre is None:
        return False
    end_s = rec.com_t[upto][-1]
    tail = upto & (rec.com_t >= end_s - settle_s)
    dist = np.linalg.norm(rec.com[tail, :2] - centre, axis=1)
    speed = np.linalg.norm(rec.com_vel[tail, :2], axis=1)
    return bool(np.all(dist <= tolerance_m) and np.all(speed <= rest_speed_mps))


def push_verdicts(rec: Recording, push_times_s) -> list:
    """
    Judge each push where the previous one left the robot.

    A push recovered if :func:`recovered` holds before the next push (at the end for the
    last one) on the soles the driver reported last before then, and no fall was reported
    by then.

    Args:
        rec: the recording.
        push_times_s: the pushes' times (s, the recording's time), ascending.

    Returns:
        One dict a push: ``recovered``, ``fallen`` and ``com_error_m`` (the COM's distance
        from that support centre then, m).

    """
    out = []
    ends = list(push_times_s[1:]) + [math.inf]
    for end_s in ends:
        reports = [v for t, v in rec.driver_reports if t < end_s]
        fallen = any(reports_fallen(v) for v in reports)
        soles = (final_soles_xy(rec) if math.isinf(end_s)
                 else reported_soles_xy(reports[-1]) if reports else None)
        centre = support_centre(soles)
        upto = rec.com_t < end_s
        err = (float(np.linalg.norm(rec.com[upto][-1, :2] - centre))
               if centre is not None and np.any(upto) else math.nan)
        out.append({'recovered': (not fallen) and recovered(rec, soles, until_s=end_s),
                    'fallen': fallen, 'com_error_m': err})
    return out


def plot_recovery(rec: Recording, out_dir, initial_soles_xy=None, final_soles=None,
                  true_com=None) -> list:
    """
    Write push_force.png, com_zmp.png and top_view.png into ``out_dir``; return their paths.

    ``final_soles`` is :func:`final_soles_xy` of ``rec`` if the caller has it already;
    ``true_com`` the simulator's COM ``(times (n,) s, xyz (n, 3) m)`` to draw beside the
    estimate and the plan, if there is one.
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    final = final_soles_xy(rec) if final_soles is None else final_soles
    paths = [out_dir / 'push_force.png', out_dir / 'com_zmp.png', out_dir / 'top_view.png']
    _save(plt, _plot_force(plt, rec), paths[0])
    _save(plt, _plot_com_zmp(plt, rec, true_com), paths[1])
    _save(plt, _plot_top_view(plt, rec, initial_soles_xy or rec.initial_soles_xy or (), final,
                              true_com), paths[2])
    return [str(p) for p in paths]


def _save(plt, fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_force(plt, rec: Recording):
    """Plot the push force's magnitude over time (the paper's Fig. 3)."""
    fig, ax = plt.subplots(figsize=(7, 3))
    if rec.force_t.size:
        ax.plot(rec.force_t, np.linalg.norm(rec.force, axis=1), 'k-')
    ax.set(xlabel='time [s]', ylabel='push force [N]', title='External force (cf. Fig. 3)')
    ax.grid(True)
    return fig


def _plot_com_zmp(plt, rec: Recording, true_com=None):
    """Plot planned and measured COM and ZMP in x and y over time (the paper's Fig. 4)."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for i, (ax, axis) in enumerate(zip(axes, 'xy')):
        if rec.com_t.size:
            ax.plot(rec.com_t, rec.com[:, i], 'b-', label='COM measured')
        if true_com is not None and len(true_com[0]):
            ax.plot(true_com[0], true_com[1][:, i], 'k-', lw=1.2, label='COM true (simulator)')
        if rec.zmp_t.size:
            ax.plot(rec.zmp_t, rec.zmp[:, i], 'r-', lw=0.8, label='ZMP measured')
        for j, (t, xyz) in enumerate(rec.planned_com):
            ax.plot(t, xyz[:, i], 'b--', lw=1, label='COM planned' if j == 0 else None)
        for j, (t, xyz) in enumerate(rec.planned_zmp):
            ax.plot(t, xyz[:, i], 'r--', lw=1, label='ZMP planned' if j == 0 else None)
        for j, t in enumerate(sorted(set(rec.trajectory_stamps_s))):
            ax.axvline(t, color='g', lw=0.8, label='replan' if j == 0 else None)
        ax.set_ylabel(f'{axis} [m]')
        ax.grid(True)
    axes[0].legend(loc='best', fontsize=8)
    axes[0].set_title('COM and ZMP, planned vs measured (cf. Fig. 4)')
    axes[1].set_xlabel('time [s]')
    return fig


def _plot_top_view(plt, rec: Recording, initial_soles_xy, final_soles, true_com=None):
    """Plot the soles before and after, the steps decided at the trigger, COM and ZMP (m)."""
    from footstep_planner.lipm.simulator import sole_corners
    fig, ax = plt.subplots(figsize=(6, 6))
    for k, xy in enumerate(initial_soles_xy):
        c = sole_corners(xy)
        ax.fill(c[:, 0], c[:, 1], color='0.8', ec='k', label='soles before' if k == 0 else None)
    for k, step in enumerate(rec.first_footsteps):
        c = sole_corners((step.x, step.y))
        ax.plot(*np.vstack([c, c[:1]]).T, '--', color='g' if step.side == 'left' else 'm',
                label='steps decided at the trigger' if k == 0 else None)
        ax.text(step.x, step.y, f'{k + 1}', ha='center', va='center')
    for k, xy in enumerate(xy for xy in final_soles if xy is not None):
        c = sole_corners(xy)
        ax.fill(c[:, 0], c[:, 1], color='tab:green', alpha=0.25, ec='k',
                label='soles at the end' if k == 0 else None)
    if rec.com_t.size:
        ax.plot(rec.com[:, 0], rec.com[:, 1], 'b-', label='COM')
    if rec.zmp_t.size:
        ax.plot(rec.zmp[:, 0], rec.zmp[:, 1], 'r-', lw=0.4, alpha=0.6, label='ZMP')
    if true_com is not None and len(true_com[0]):
        ax.plot(true_com[1][:, 0], true_com[1][:, 1], 'k-', lw=1.0, label='COM true (simulator)')
    ax.set(xlabel='x [m]', ylabel='y [m]', title='Top view: soles, steps, COM and ZMP')
    ax.set_aspect('equal')
    ax.grid(True)
    ax.legend(loc='best', fontsize=8)
    return fig
