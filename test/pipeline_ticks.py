# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Test helper: a push and the ticks of its pipeline, up to the tick that concludes it."""
from dataclasses import dataclass, field

from footstep_planner.runtime.input_judging import OFF_PLAN_CONFIRM_S
from planner_samples import standing_inputs

#: more ticks than any pipeline takes: the decision, the ladder's stages, the last resort
MAX_PIPELINE_TICKS = 40
#: ticks a pushed sample is given to trigger: more than OFF_PLAN_CONFIRM_S of 1 ms ticks
MAX_CONFIRM_TICKS = int(round(OFF_PLAN_CONFIRM_S / 1e-3)) + 5


@dataclass
class Pipeline:
    """What a trigger's ticks published: every tick's outputs and events, in order."""

    replanned: bool = False
    plan: object = None                         # the trigger tick's plan (the decision)
    outputs: list = field(default_factory=list)  # (tick index, topic, message)
    events: list = field(default_factory=list)
    stages: list = field(default_factory=list)   # each tick's TickResult.stage
    times: list = field(default_factory=list)    # each tick's time (s)

    def topic(self, name: str) -> list:
        """Return ``[(tick index, message)]`` published on ``name``."""
        return [(k, m) for k, t, m in self.outputs if t == name]


def push_pipeline(runtime, t_s: float, com=(0.035, 0.0), vel=(0.5, 0.0),
                  period_s: float = 1e-3) -> Pipeline:
    """
    Push at ``t_s`` (s; COM m, velocity m/s), then tick until the pipeline concludes.

    The ticks after the trigger get the same pushed sample stamped anew (not judged while
    the pipeline runs). Tick index 0 is the trigger tick: an ``off plan`` sample triggers
    only once the deviation lasted ``OFF_PLAN_CONFIRM_S``, so up to that many ticks of the
    pushed sample go before it (``times[0]`` says when it fired).
    """
    out = Pipeline()
    t = t_s
    for _ in range(MAX_CONFIRM_TICKS):
        standing_inputs(runtime, t, com, vel)
        res = runtime.tick(t)
        if res.replanned:
            break
        t += period_s
    for k in range(MAX_PIPELINE_TICKS):
        if k > 0:
            standing_inputs(runtime, t, com, vel)
            res = runtime.tick(t)
        if k == 0:
            out.replanned, out.plan = res.replanned, res.plan
        out.outputs += [(k, topic, msg) for topic, msg in res.outputs]
        out.events += res.events
        out.stages.append(res.stage)
        out.times.append(t)
        if runtime._pending_replan is None:
            return out
        t += period_s
    raise AssertionError(f'the pipeline did not conclude in {MAX_PIPELINE_TICKS} ticks')
