# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Diagnostics of the planner's tick: its figures as plain data and as ``/diagnostics``.

A mixin of :class:`~footstep_planner.runtime.planner_runtime.PlannerRuntime`. The figures
cover the last statistics window (``node.stats_window_ticks``): the tick's work and its
start-to-start periods, the replans and their reasons, the inputs' ages and rejections, the
measured output delay (per source: probes, trajectory echoes) and the node's own I/O. The
message's level says the most urgent problem: inputs missing or stale (ERROR), then samples
refused as too old, an infeasible plan, command echoes refused, output probes unanswered,
tick overruns (WARN), each counted since the last report.
"""
from __future__ import annotations

import math

from footstep_planner.runtime.input_buffer import InputBuffer
from footstep_planner.timing.latency import DelayStats, OutputDelay
from footstep_planner.timing.tick_stats import TickStats
from footstep_planner.types import RecoveryPlan
import msg_adapters as ma

#: output probes sent without an echo before the diagnostics warn that the output delay is
#: still the assumed one (the first few are in flight)
UNANSWERED_PROBES = 10


class RuntimeDiagnostics:
    """Report the tick's figures, as a dict and as a DiagnosticArray message."""

    inputs: InputBuffer
    stats: TickStats
    io_stats: DelayStats
    input_age: DelayStats
    output_delay: OutputDelay
    plan: RecoveryPlan | None
    replans: int
    late_whole_body: int
    replan_latency_s: float
    stale_samples: int
    kept_running: int
    least_bad_sent: int
    echo_missing: int
    off_plan_unconfirmed: int
    replan_reasons: dict[str, int]
    _echoes_seen: bool
    _inputs_ok: bool
    _input_problem: str
    probes_sent: int
    _overruns_reported: int
    _stale_reported: int
    _refused_reported: int

    def diagnostics(self, now_s: float) -> dict:
        """
        Return the figures of the last statistics window, as plain data.

        Args:
            now_s: now (s, planner clock), for the inputs' ages.

        Returns:
            ``{name: value}``: times in the unit their key names (``_us``, ``_ms``, ``_s``),
            counters as int, ``input_age_s`` as ``{role: s}`` (-1 before the first sample).

        """
        ages = {role: (now_s - t if math.isfinite(t) else -1.0)
                for role, t in self.inputs.received_s.items()}
        summary = self.stats.summary_us()
        return {'tick_us': summary['work'], 'period_us': summary['period'],
                'overruns': self.stats.overruns, 'late_periods': self.stats.late_periods,
                'ticks': self.stats.ticks, 'replans': self.replans,
                'late_whole_body': self.late_whole_body,
                'replan_latency_us': self.replan_latency_s * 1e6,
                'rejected_inputs': dict(self.inputs.rejected),
                'last_rejection': self.inputs.last_rejection,
                'input_age_s': ages, 'inputs_ok': self._inputs_ok,
                'sample_age_ms': self.input_age.summary_ms(),
                'output_delay_ms': self.output_delay.stats.summary_ms(),
                'io_ms': self.io_stats.summary_ms(),
                'output_delay_estimate_s': self.output_delay.estimate_s,
                'output_delay': self.output_delay.summary_ms(), 'probes_sent': self.probes_sent,
                'stale_samples': self.stale_samples, 'kept_running': self.kept_running,
                'least_bad_sent': self.least_bad_sent,
                'echo_missing': self.echo_missing, 'echoes_seen': self._echoes_seen,
                'off_plan_unconfirmed': self.off_plan_unconfirmed,
                'replan_reasons': dict(self.replan_reasons),
                'input_problem': self._input_problem,
                'plan_feasible': None if self.plan is None else bool(self.plan.feasible)}

    def diagnostics_msg(self, now_s: float):
        """Return ``diagnostics(now_s)`` as a DiagnosticArray (``footstep_planner: tick``)."""
        d = self.diagnostics(now_s)
        values = self._diagnostic_values(d)
        level, message = self._diagnostic_level(d)
        self._overruns_reported = d['overruns']
        self._stale_reported = d['stale_samples']
        self._refused_reported = d['output_delay']['refused']
        return ma.diagnostics_to_msg(now_s, [('footstep_planner: tick', level, message,
                                              values)])

    @staticmethod
    def _diagnostic_values(d: dict) -> dict:
        """Return the key-value strings of the message, from the figures ``d``."""
        tick = d['tick_us']
        values = {'tick_p50_us': f"{tick['p50']:.1f}", 'tick_p99_us': f"{tick['p99']:.1f}",
                  'tick_max_us': f"{tick['max']:.1f}", 'overruns': str(d['overruns']),
                  'ticks': str(d['ticks']), 'replans': str(d['replans']),
                  'late_whole_body': str(d['late_whole_body']),
                  'replan_latency_us': f"{d['replan_latency_us']:.1f}",
                  'rejected_inputs': str(sum(d['rejected_inputs'].values())),
                  'last_rejection': d['last_rejection']}
        values.update({f'input_age_{r}_s': f'{a:.4f}' for r, a in d['input_age_s'].items()})
        for key in ('sample_age_ms', 'output_delay_ms', 'io_ms'):
            values.update({f'{key[:-3]}_{q}_ms': f'{d[key][q]:.2f}'
                           for q in ('p50', 'p99', 'max')})
        values.update({'stale_samples': str(d['stale_samples']),
                       'kept_running': str(d['kept_running']),
                       'least_bad_sent': str(d['least_bad_sent']),
                       'echo_missing': str(d['echo_missing']),
                       'off_plan_unconfirmed': str(d['off_plan_unconfirmed']),
                       'output_delay_estimate_ms': f"{d['output_delay_estimate_s'] * 1e3:.2f}"})
        od = d['output_delay']
        values.update({f'output_delay_{source}_{q}_ms': f'{od[source][q]:.2f}'
                       for source in ('probe', 'trajectory') for q in ('p50', 'p99')})
        values.update({'output_delay_source': od['source'], 'probes_sent': str(d['probes_sent']),
                       'echoes_refused': str(od['refused']),
                       'probes_before_connection': str(od['before_connection']),
                       'last_echo_refusal': od['last_refusal']})
        values.update({f'replans_{r.replace(" ", "_")}': str(n)
                       for r, n in d['replan_reasons'].items()})
        per = d['period_us']
        values.update({'period_p50_us': f"{per['p50']:.1f}",
                       'period_p99_us': f"{per['p99']:.1f}",
                       'period_max_us': f"{per['max']:.1f}",
                       'late_periods': str(d['late_periods'])})
        return values

    def _diagnostic_level(self, d: dict) -> tuple:
        """Return ``(level, message)``: the most urgent problem in ``d`` since the last report."""
        od = d['output_delay']
        if not d['inputs_ok']:
            return ma.ERROR, f"not replanning: {d['input_problem']}"
        if d['stale_samples'] > self._stale_reported:
            return ma.WARN, (f"{d['stale_samples'] - self._stale_reported} COM "
                             f'samples older than node.max_input_age_s refused')
        if self.plan is not None and d['plan_feasible'] is False:
            return ma.WARN, 'last plan infeasible: ' + self.plan.reason
        if od['refused'] > self._refused_reported:
            return ma.WARN, (f"{od['refused'] - self._refused_reported} command echoes "
                             f"refused: {od['last_refusal']}")
        if od['source'] == 'assumed' and d['probes_sent'] > UNANSWERED_PROBES:
            return ma.WARN, (f"{d['probes_sent']} output probes unanswered: planning with the "
                             'assumed output delay (node.output_delay_s); does the bridge echo '
                             'output_probe?')
        if d['overruns'] > self._overruns_reported:
            return ma.WARN, (f"{d['overruns'] - self._overruns_reported} tick "
                             f'overruns since the last report')
        return ma.OK, 'ok'
