# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The walking demo's plots, in the style of the standing demo's (``recovery_report``).

``walk_top_view.png``: the planned steps (outlines), the soles where they landed (filled),
the COM and ZMP paths and the push (an arrow at the COM when it came); ``walk_com_zmp.png``:
COM and ZMP in x and y over time, measured and planned, the landings, the push and the
replans marked, and the DCM's distance from the plan's per planner report.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

PUSH_COLOUR = 'tab:orange'


def plot_walk(rec, walk, figures: dict, pushes: list, out_dir) -> list:
    """
    Write walk_top_view.png and walk_com_zmp.png into ``out_dir``; return their paths.

    Args:
        rec: the run's ``recovery_report.Recording``.
        walk: its ``walk_report.WalkRecording``.
        figures: ``walk_report.walk_figures`` of the run.
        pushes: ``[(time s of the recording, duration s)]`` of the pushes.
        out_dir: where the standing demo writes its plots.

    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / 'walk_top_view.png', out_dir / 'walk_com_zmp.png']
    for fig, path in ((_top_view(plt, rec, walk, figures, [t for t, _ in pushes]), paths[0]),
                      (_time_series(plt, rec, walk, figures, pushes), paths[1])):
        fig.tight_layout()
        fig.savefig(path, dpi=90)
        plt.close(fig)
    return [str(p) for p in paths]


def _top_view(plt, rec, walk, figures: dict, push_times_s: list):
    """Plot the planned steps, the landed soles, COM, ZMP and the push arrows (m)."""
    from footstep_planner.lipm.simulator import sole_corners
    fig, ax = plt.subplots(figsize=(10, 4.2))
    for k, step in enumerate(sorted(walk.planned.values(), key=lambda s: s.t_land_s)):
        c = sole_corners((step.x, step.y))
        ax.plot(*np.vstack([c, c[:1]]).T, '--', lw=0.8,
                color='g' if step.side == 'left' else 'm',
                label='planned steps (last revision)' if k == 0 else None)
    for k, land in enumerate(figures['landings']):
        c = sole_corners((land['x_m'], land['y_m']))
        ax.fill(c[:, 0], c[:, 1], color='0.75', alpha=0.5, ec='k', lw=0.5,
                label='soles as landed' if k == 0 else None)
    if rec.zmp_t.size:
        ax.plot(rec.zmp[:, 0], rec.zmp[:, 1], 'r-', lw=0.4, alpha=0.6, label='ZMP')
    if rec.com_t.size:
        ax.plot(rec.com[:, 0], rec.com[:, 1], 'b-', label='COM')
        _push_arrows(ax, rec, push_times_s)
    ax.set(xlabel='x [m]', ylabel='y [m]',
           title='Walking demo, top view: steps planned and landed, COM, ZMP, push')
    ax.set_aspect('equal')
    ax.grid(True)
    ax.legend(loc='best', fontsize=7)
    return fig


def _push_arrows(ax, rec, push_times_s: list) -> None:
    """Draw each push as an arrow at the COM when it came, along the force."""
    for k, t in enumerate(push_times_s):
        i = min(int(np.searchsorted(rec.com_t, t)), rec.com_t.size - 1)
        near = np.abs(rec.force_t - t) < 0.2 if rec.force_t.size else np.zeros(0, bool)
        f = rec.force[near][np.argmax(np.linalg.norm(rec.force[near], axis=1))] \
            if np.any(near) else np.zeros(3)
        direction = f[:2] / max(float(np.linalg.norm(f[:2])), 1e-9) * 0.15
        x, y = rec.com[i, 0], rec.com[i, 1]
        ax.annotate('', xy=(x + direction[0], y + direction[1]), xytext=(x, y),
                    arrowprops={'arrowstyle': '->', 'color': PUSH_COLOUR, 'lw': 2})
        ax.plot([x], [y], 'o', color=PUSH_COLOUR, label='push' if k == 0 else None)


def _time_series(plt, rec, walk, figures: dict, pushes: list):
    """Plot COM and ZMP in x and y over time, and the DCM's distance from the plan's."""
    fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True,
                             gridspec_kw={'height_ratios': [2, 2, 1.2]})
    for i, (ax, axis) in enumerate(zip(axes[:2], 'xy')):
        if rec.com_t.size:
            ax.plot(rec.com_t, rec.com[:, i], 'b-', label='COM measured')
        if rec.zmp_t.size:
            ax.plot(rec.zmp_t, rec.zmp[:, i], 'r-', lw=0.6, label='ZMP measured')
        for j, (t, xyz) in enumerate(rec.planned_com):
            ax.plot(t, xyz[:, i], 'b--', lw=0.6, label='COM planned' if j == 0 else None)
        ax.set_ylabel(f'{axis} [m]')
        _mark_events(ax, walk, figures, pushes)
    axes[0].legend(loc='best', fontsize=7)
    axes[0].set_title('Walking demo: COM and ZMP, landings (grey), push (orange), '
                      'replans (green)')
    t = [t for t, v in walk.walking if 'dcm_to_command_max_mm' in v]
    mm = [float(v['dcm_to_command_max_mm']) for _, v in walk.walking
          if 'dcm_to_command_max_mm' in v]
    axes[2].step(t, mm, 'k-', where='post', label='DCM to the plan, max per report')
    axes[2].set(ylabel='[mm]', xlabel='time [s]')
    _mark_events(axes[2], walk, figures, pushes)
    axes[2].legend(loc='best', fontsize=7)
    return fig


def _mark_events(ax, walk, figures: dict, pushes: list) -> None:
    for land in figures['landings']:
        ax.axvline(land['t_s'], color='0.6', lw=0.5)
    for t, duration_s in pushes:
        ax.axvspan(t, t + duration_s, color=PUSH_COLOUR, alpha=0.4)
    for t, _what in walk.decisions:
        ax.axvline(t, color='g', lw=0.8)
    ax.grid(True)
