# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The demo's verdict from the simulator's truth in its bag (``--driver mujoco``), and its plot.

The bag's ``/sim/ground_truth`` (the waist's true pose and twist) is paired with the
``/joint_states`` of the same stamp (the bridge publishes both in the same control tick)
into a :class:`~footstep_planner.sim.truth_judge.TruthSeries`, which
:func:`~footstep_planner.sim.truth_judge.judge` turns into the verdict, exactly as the
in-process ``pushes --driver mujoco`` does. truth.png shows what was judged.
"""
from __future__ import annotations

from pathlib import Path

from footstep_planner.sim import truth_judge as tj
import numpy as np

#: a truth sample is paired with the encoder sample this close in stamp (s), else dropped
PAIR_TOLERANCE_S = 0.002


def truth_series(rec) -> tuple:
    """
    Pair each truth sample of a ``Recording`` with its encoders.

    Returns:
        ``(TruthSeries, unpaired)``: times in s of the recording, and how many truth samples
        had no encoder sample within ``PAIR_TOLERANCE_S``.

    """
    series, unpaired = tj.TruthSeries(), 0
    jt = np.asarray(rec.joints_t, dtype=float)
    order = np.argsort(jt)
    jt = jt[order]
    for base in rec.truth:
        t = base.stamp_s - rec.t_zero_s
        k = int(np.searchsorted(jt, t))
        near = [i for i in (k - 1, k) if 0 <= i < jt.size]
        if not near:
            unpaired += 1
            continue
        i = min(near, key=lambda i: abs(jt[i] - t))
        if abs(jt[i] - t) > PAIR_TOLERANCE_S:
            unpaired += 1
            continue
        j = order[i]
        series.add(base, t, rec.joints[j], rec.joint_velocities[j])
    return series, unpaired


def judge_recording(rec, last_push_s: float) -> tuple:
    """
    Judge a recording from its truth alone.

    Args:
        rec: a ``recovery_report.Recording`` of a MuJoCo run.
        last_push_s: the last push's time (s of the recording).

    Returns:
        ``(verdict of truth_judge.judge, the curves judged, the TruthSeries)``; the verdict's
        figures add ``unpaired_truth_samples``.

    """
    series, unpaired = truth_series(rec)
    curves = tj.truth_curves(series)
    verdict = tj.judge(curves, last_push_s)
    verdict['figures']['unpaired_truth_samples'] = unpaired
    return verdict, curves, series


def plot_truth(curves: dict, out_dir, push_times_s=()) -> str:
    """
    Write truth.png: waist height, tilt and the lowest non-sole point against their limits.

    Returns:
        The PNG's path.

    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.5), sharex=True)
    t = curves['t']
    rows = ((curves['base_z'], tj.MIN_BASE_HEIGHT_M, 'waist height [m]'),
            (curves['tilt_deg'], tj.MAX_TILT_DEG, 'waist tilt [deg]'),
            (curves['lowest_z'], 0.0, 'lowest non-sole\npoint [m]'))
    for ax, (values, limit, label) in zip(axes, rows):
        if t.size:
            ax.plot(t, values, 'k-')
        ax.axhline(limit, color='r', ls='--', lw=1, label='limit of the judge')
        for k, p in enumerate(push_times_s):
            ax.axvline(p, color='tab:orange', lw=1, label='push' if k == 0 else None)
        ax.set_ylabel(label)
        ax.grid(True)
    axes[0].legend(loc='best', fontsize=8)
    axes[0].set_title("The simulator's truth, as judged (sim/ground_truth and encoders)")
    axes[-1].set_xlabel('time [s]')
    path = Path(out_dir) / 'truth.png'
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)
