# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmarks of the whole-body generation (paper III-B; issue 4 targets).

Plans come from the real planner (``FootPlacementPlanner``) after pushes simulated on the
independent LIPM (``lipm_sim``, DCM stabiliser, trigger at 0.03 m body shift as in the
paper): the paper's push (597 N peak half-sine 0.1 s, forward) and a set of milder pushes
in several directions for the timings. Same-run baselines: Pinocchio forward kinematics of
one frame (for the IK), and one Pinocchio evaluation of the multi-link ZMP of the same
frames (for the whole-body figures).
"""
from __future__ import annotations

import math
import time

from footstep_planner.bench.stats import summarize_us, time_calls
from footstep_planner.lipm.simulator import DcmStabilizer, LipmSimulator
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.whole_body.generator import WholeBodyGenerator
from footstep_planner.whole_body.leg_ik import LegIK
from footstep_planner.whole_body.multilink_zmp import MultiLinkZmp
import numpy as np

TARGETS = {'whole_body_first_200ms_us_median': 500.0, 'whole_body_5s_ms_median': 20.0,
           'ilc_zmp_error_mm': 5.0, 'ilc_iterations': 5}
PAPER_PUSH = {'direction': (1.0, 0.0), 'peak_n': 597.0}


def push_state(direction, peak_n, width_m, duration_s=0.1, trigger_m=0.03) -> PlannerState:
    """Return the state when a robot pushed by a half-sine force has moved ``trigger_m`` (m)."""
    sim = LipmSimulator(dt_s=0.001)
    stab = DcmStabilizer(sim.omega)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    zero = (0.0, 0.0)
    while sim.time_s < 2.0:
        t = sim.time_s
        force = peak_n * math.sin(math.pi * t / duration_s) if t < duration_s else 0.0
        zmp = stab.zmp(sim.com, sim.com_vel, zero, zero, zero)
        sim.step(zmp, force * d)
        if np.hypot(*sim.com) >= trigger_m:
            break
    return PlannerState(zmp=tuple(zmp), com=tuple(sim.com), com_vel=tuple(sim.com_vel),
                        left_sole=(0.0, width_m / 2), right_sole=(0.0, -width_m / 2),
                        time_s=sim.time_s)


def _plans(planner, quick):
    width = planner.params['limits.nominal_width_m']
    pushes = [PAPER_PUSH] + [{'direction': (math.cos(a), math.sin(a)), 'peak_n': f}
                             for f in (300.0, 400.0)
                             for a in np.linspace(0, 2 * math.pi, 4 if quick else 8,
                                                  endpoint=False)]
    return [(p, planner.replan(push_state(p['direction'], p['peak_n'], width))) for p in pushes]


def _ik_figures(gen, quick):
    """IK of both legs per frame (batches of 1000 frames) and Pinocchio FK of one frame."""
    import pinocchio as pin
    ik = LegIK('left')
    n = 1000
    rng = np.random.default_rng(0)
    waist = (np.r_[0.0, 0.0, gen.params['whole_body.body_height_m']]
             + rng.uniform(-0.05, 0.05, (n, 3)))
    soles = np.c_[rng.uniform(-0.1, 0.1, n), 0.09 + rng.uniform(-0.05, 0.05, n), np.zeros(n)]
    eye = np.tile(np.eye(3), (n, 1, 1))
    batch = time_calls(lambda: ik.solve(waist, eye, soles, eye), 20 if quick else 200)
    model, data = gen.model, gen.model.createData()
    q = np.r_[waist[0], 0, 0, 0, 1, np.zeros(12)]
    fk = time_calls(lambda: pin.framesForwardKinematics(model, data, q), 100 if quick else 2000)
    return 2.0 * batch / n, fk


def _timings(gen, plans, runs: int) -> tuple:
    """Return the durations (s) of the first window, the full horizon and the job's steps."""
    first, full, steps = [], [], []
    for _, plan in plans:
        first.append(time_calls(lambda: gen.first_window(plan), runs // 3 + 1))
        full.append(time_calls(lambda: gen.full(plan), max(3, runs // 30)))
        job = gen.job(plan)
        while True:
            t0 = time.perf_counter()
            done = job.step(2.5e-4)
            steps.append(time.perf_counter() - t0)
            if done:
                break
    return np.concatenate(first), np.concatenate(full), np.array(steps)


def _pinocchio_baselines(gen, plan, runs: int) -> tuple:
    """
    Return the durations (s) of one Pinocchio multi-link ZMP evaluation.

    Of the first window's frames and of the whole horizon's, on the corrected posture.
    """
    zml = MultiLinkZmp(gen.model)
    correction = gen.correction(plan, plan.n_samples)
    gen.solve(plan, correction)
    bp, q = correction.work.base_p, correction.work.q
    rot = np.tile(np.eye(3), (bp.shape[0], 1, 1))
    first = time_calls(lambda: zml.pinocchio_reference(bp[:42], rot[:42], q[:42], 0.005),
                       max(3, runs // 10), warmup=1)
    full = time_calls(lambda: zml.pinocchio_reference(bp, rot, q, 0.005), 3, warmup=1)
    return first, full


def _plan_figures(gen, push: dict, plan) -> dict:
    """
    Return the correction's figures on one plan.

    Uncorrected and corrected error (mm), the lower bound, iterations, feasibility.
    """
    gen.params['whole_body.max_iterations'] = 0
    raw = gen.full(plan)
    gen.params['whole_body.max_iterations'] = 5
    jp = gen.full(plan)
    return {'direction': [round(c, 3) for c in push['direction']], 'peak_n': push['peak_n'],
            'planner_feasible': bool(plan.feasible),
            'steps': [(s.side, round(s.x, 3), round(s.y, 3), round(float(s.t_land_s), 3))
                      for s in plan.footsteps],
            'uncorrected_mm': raw.zmp_error_m * 1e3, 'corrected_mm': jp.zmp_error_m * 1e3,
            'lower_bound_mm': float(np.hypot(*jp.zmp_offset_m) * 1e3),
            'beyond_offset_mm': jp.zmp_error_beyond_offset_m * 1e3,
            'iterations': jp.ilc_iterations, 'converged': jp.converged, 'feasible': jp.feasible,
            'reason': jp.reason}


def _error_figures(per_plan: list, paper_plan) -> tuple:
    """
    Return the iteration and ZMP-error summaries.

    The paper's push beside the same push with the other choices: the waist (the paper's
    body link) rather than the multi-link COM starting at the measured velocity, and the
    waist at one height.
    """
    paper = per_plan[0]
    body_link = WholeBodyGenerator({'whole_body.velocity_alignment_s': 0.0}).full(paper_plan)
    flat_waist = WholeBodyGenerator({'whole_body.height_gain': 0.0}).full(paper_plan)
    errors = np.array([p['corrected_mm'] for p in per_plan if p['feasible']] or [np.nan])
    iters = np.array([p['iterations'] for p in per_plan if p['feasible']] or [np.nan])
    iterations = {'paper_push': paper['iterations'], 'median': float(np.nanmedian(iters)),
                  'max': float(np.nanmax(iters))}
    error = {'paper_push': paper['corrected_mm'],
             'paper_push_uncorrected': paper['uncorrected_mm'],
             'paper_push_converged': paper['converged'],
             'paper_push_feasible': paper['feasible'],
             'paper_push_lower_bound': paper['lower_bound_mm'],
             'paper_push_beyond_offset': paper['beyond_offset_mm'],
             'paper_push_over_lower_bound': paper['corrected_mm'] / paper['lower_bound_mm'],
             'paper_push_body_link_velocity': body_link.zmp_error_m * 1e3,
             'paper_push_body_link_velocity_lower_bound': float(
                 np.hypot(*body_link.zmp_offset_m) * 1e3),
             'paper_push_waist_at_one_height': flat_waist.zmp_error_m * 1e3,
             'median': float(np.nanmedian(errors)), 'p99': float(np.nanpercentile(errors, 99))}
    return iterations, error


def _targets(first_us: dict, full_ms: dict, paper: dict) -> dict:
    """Return which of the issue's targets are met."""
    return {
        'first_200ms_median_le_500us': bool(first_us['median'] <= 500.0),
        'full_5s_median_le_20ms': bool(full_ms['median'] <= 20.0),
        'paper_push_le_5mm_in_le_5_iterations': bool(paper['converged']
                                                     and paper['corrected_mm'] <= 5.0
                                                     and paper['iterations'] <= 5),
        # what the correction can reach: within 5 mm of its fixed point, whose error (the
        # offset, >= the lower bound) no correction removes
        'paper_push_le_5mm_beyond_offset_in_le_5_iterations': bool(
            paper['beyond_offset_mm'] <= 5.0 and paper['iterations'] <= 5)}


def run(quick: bool = False) -> dict:
    """Run the whole-body benchmarks; return their figures (us, ms, mm)."""
    runs = 30 if quick else 300
    planner = FootPlacementPlanner.from_yaml()
    planner.warm_up()
    gen = WholeBodyGenerator()
    gen.warm_up()
    plans = _plans(planner, quick)
    ik_us, fk_s = _ik_figures(gen, quick)
    first, full, steps = _timings(gen, plans, runs)
    pin_first, pin_full = _pinocchio_baselines(gen, plans[0][1], runs)
    f_s, w_s = summarize_us(full), summarize_us(first)
    full_ms = {k: (v / 1e3 if k != 'runs' else v) for k, v in f_s.items()}
    per_plan = [_plan_figures(gen, push, plan) for push, plan in plans]
    iterations, error = _error_figures(per_plan, plans[0][1])
    return {
        'ik_frame_us': dict(summarize_us(ik_us), baseline_pinocchio_fk_us=summarize_us(fk_s),
                            ratio_vs_pinocchio_fk=float(np.median(ik_us) / np.median(fk_s))),
        'whole_body_first_200ms_us': dict(
            w_s, baseline_one_pinocchio_zmp_evaluation_us=summarize_us(pin_first),
            ratio_vs_one_pinocchio_evaluation=float(np.median(first) / np.median(pin_first))),
        'whole_body_5s_ms': dict(
            full_ms, baseline_one_pinocchio_zmp_evaluation_ms=float(np.median(pin_full) * 1e3),
            ratio_vs_one_pinocchio_evaluation=float(np.median(full) / np.median(pin_full))),
        'whole_body_job_step_us': dict(summarize_us(steps), budget_us=250.0),
        'ilc_iterations': iterations,
        'ilc_zmp_error_mm': error,
        'whole_body_plans': per_plan,
        'whole_body_targets_met': _targets(w_s, full_ms, per_plan[0]),
    }
