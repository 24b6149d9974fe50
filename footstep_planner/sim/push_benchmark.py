# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner pushes``: largest recovered push per direction vs the capturability bound.

For 12 push directions (0 deg = forward, 90 deg = left) the largest half-sine impulse at
the COM that is recovered in closed loop (footstep_planner.sim.closed_loop: independent RK4
LIPM at 1 kHz, DCM stabiliser, replanning on the trigger) is found by bisection and
printed next to the N-step capturability bound of Koolen et al. (IJRR 2012),

    d_0 = 0,  d_n = (d_(n-1) + l_n) e^(-omega T_n),  impulse = m omega d_N,

with the planner's own step times (T = first_step_time_min_s for the first step,
step_duration_s for the others) and the same limits. ``l_n`` is the largest displacement
along the push of the n-th step from the foot it steps away from: forward/backward the step
length limit every step; sideways the outward foot may go out by step_width_max_m but the
trailing foot only up to min width inside it (no crossing), so l = (w_max, -w_min, w_max)
measured from the stance foot, which stands w_nom/2 to the other side. The plain Koolen
disc bound (l_max = step_length_max_m every step, from the centre) is printed too.

It also runs the paper's case: 53 kg, 597 N peak half-sine (``--duration``, default 0.1 s)
at the COM from standing, forward, with both discretizations.

``--driver mujoco`` runs instead the paper's push (``--force-n``) on the MuJoCo robot in
process, one case per ``--directions`` (default forward and backward), judged from the
simulator's truth (``footstep_planner.sim.mujoco_pushes``); ``--frames DIR`` adds a strip of
key frames per case, rendered offscreen.

``--walking`` runs instead IHMC's push-recovery walking protocol on the mock in process
(``footstep_planner.sim.walking_pushes``): the largest recovered dv (m/s) per direction and
phase, beside the targets and IHMC's Atlas values; ``--plot PATH`` writes it as a PNG.
"""
from __future__ import annotations

import json
import math
import sys

# closed_loop and planner (numba, scipy) are imported where used: `footstep-planner --help`
# builds this command's parser and must not pay for them
from footstep_planner.types import DISCRETIZATIONS

DIRECTIONS_DEG = tuple(range(0, 360, 30))
MASS_KG = 53.0
PAPER_PEAK_N = 597.0
TARGET_RATIO = 0.9
TARGET_DIRECTIONS = (0, 90, 180, 270)   # forward, outward-lateral (both sides), backward


def add_arguments(parser) -> None:
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--duration', type=float, default=0.1, help='push duration (s)')
    parser.add_argument('--params', default=None, help='planner parameter file (YAML)')
    parser.add_argument('--directions', type=float, nargs='*', default=None,
                        help='push directions in degrees (default: 12 every 30 deg)')
    parser.add_argument('--bisections', type=int, default=7, help='bisection steps')
    parser.add_argument('--discretization', choices=DISCRETIZATIONS, default=None,
                        help='override the config for the search (the paper case runs both)')
    parser.add_argument('--driver', choices=('lipm', 'mujoco'), default='lipm',
                        help="'lipm': the bisection on the closed-loop LIPM (default); "
                             "'mujoco': the paper's push per direction on the MuJoCo robot")
    parser.add_argument('--force-n', type=float, default=PAPER_PEAK_N,
                        help='--driver mujoco: peak push force (N)')
    parser.add_argument('--push-at-s', type=float, default=0.5,
                        help='--driver mujoco: standing time before the push (s)')
    parser.add_argument('--settle-s', type=float, default=5.5,
                        help='--driver mujoco: time simulated after the push (s; the judge '
                             'wants the COM at rest 5 s after it)')
    parser.add_argument('--bridge-params', default=None,
                        help='--driver mujoco: bridge parameter file (default: the packaged '
                             'config/bridge.yaml; driver is set to mujoco)')
    parser.add_argument('--frames', default=None, metavar='DIR',
                        help='--driver mujoco: write a PNG strip of key frames per case '
                             '(offscreen rendering: MUJOCO_GL=egl or osmesa)')
    parser.add_argument('--walking', action='store_true',
                        help="IHMC's walking protocol on the mock: largest recovered dv per "
                             'direction and phase (sim.walking_pushes)')
    parser.add_argument('--ladder', type=float, nargs='*', default=None,
                        help='--walking: the dv rungs tried, rising (m/s; default 0.1 .. 1.0)')
    parser.add_argument('--step-duration-s', type=float, default=None,
                        help='--walking: walking.step_duration_s (s)')
    parser.add_argument('--plot', default=None, metavar='PNG',
                        help='--walking: write the table as a bar plot (PNG)')


def _times(params) -> list:
    t1 = params['planner.first_step_time_min_s']
    ts = params['planner.step_duration_s']
    return [t1, ts, ts]


def capture_bound(params, direction_deg: float) -> dict:
    """Return the largest capturable impulse (N s) and DCM offset (m) along a push direction."""
    omega = math.sqrt(params['gravity_mps2'] / params['com_height_m'])
    times = _times(params)
    c, s = math.cos(math.radians(direction_deg)), math.sin(math.radians(direction_deg))
    length = params['limits.step_length_max_m']
    w_max = params['limits.step_width_max_m']
    w_min = params['limits.sole_width_m'] + params['limits.min_inner_distance_m']
    half = 0.5 * params['limits.nominal_width_m']
    # displacement of each step along u: x part free to the length limit; y part by the
    # alternating-feet rule (out, in by at least w_min, out again) from the stance foot
    lat = (w_max, -w_min, w_max)

    def along(n):
        return abs(c) * length + abs(s) * lat[n]

    d = 0.0
    for n in reversed(range(3)):
        d = (d + along(n)) * math.exp(-omega * times[n])
    # the stance foot stands half a width on the other side of the push
    d -= abs(s) * half
    d_disc = 0.0
    for n in reversed(range(3)):
        d_disc = (d_disc + length) * math.exp(-omega * times[n])
    return {'dcm_offset_m': d, 'impulse_ns': MASS_KG * omega * max(d, 0.0),
            'koolen_disc_impulse_ns': MASS_KG * omega * d_disc}


def _recovered(planner, deg, impulse_ns, duration_s) -> bool:
    from footstep_planner.sim.closed_loop import simulate_push
    peak = impulse_ns * math.pi / (2.0 * duration_s)
    u = (math.cos(math.radians(deg)), math.sin(math.radians(deg)))
    return simulate_push(planner, u, peak, duration_s, MASS_KG).recovered


def largest_recovered(planner, deg: float, duration_s: float, guess_ns: float,
                      bisections: int) -> float:
    """Find the largest impulse (N s) recovered along ``deg`` (bisection; assumes monotone)."""
    lo, hi = 0.0, guess_ns
    while _recovered(planner, deg, hi, duration_s):
        lo, hi = hi, hi * 1.5
        if hi > 500.0:
            return lo
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        if _recovered(planner, deg, mid, duration_s):
            lo = mid
        else:
            hi = mid
    return lo


def paper_case(params, duration_s: float) -> dict:
    from footstep_planner.optimizer.planner import FootPlacementPlanner
    from footstep_planner.sim.closed_loop import simulate_push
    out: dict = {}
    for disc in ('exact', 'euler'):
        planner = FootPlacementPlanner(dict(params, discretization=disc))
        planner.warm_up()
        r = simulate_push(planner, (1.0, 0.0), PAPER_PEAK_N, duration_s, MASS_KG)
        out[disc] = {'recovered': r.recovered, 'steps': r.steps, 'replans': r.replans,
                     'final_error_m': r.final_error_m, 'final_speed_mps': r.final_speed_mps,
                     'recovered_in_3_steps': r.recovered and r.steps == 3}
    out['impulse_ns'] = PAPER_PEAK_N * duration_s * 2.0 / math.pi
    return out


def run_benchmark(params=None, duration_s: float = 0.1, directions=None,
                  bisections: int = 7) -> dict:
    from footstep_planner.optimizer.planner import FootPlacementPlanner
    planner = FootPlacementPlanner(params)
    planner.warm_up()
    p = planner.params
    rows = []
    for deg in (DIRECTIONS_DEG if directions is None else directions):
        bound = capture_bound(p, deg)
        best = largest_recovered(planner, deg, duration_s, 0.5 * bound['impulse_ns'] + 5.0,
                                 bisections)
        ratio = best / bound['impulse_ns'] if bound['impulse_ns'] > 0 else float('nan')
        rows.append({'direction_deg': deg, 'recovered_impulse_ns': best,
                     'bound_impulse_ns': bound['impulse_ns'],
                     'koolen_disc_impulse_ns': bound['koolen_disc_impulse_ns'],
                     'ratio': ratio})
    targets = [r for r in rows if int(r['direction_deg']) in TARGET_DIRECTIONS]
    paper = paper_case(p, duration_s)
    return {'discretization': p['discretization'], 'push_duration_s': duration_s,
            'mass_kg': MASS_KG, 'directions': rows, 'paper_case': paper,
            'targets_met': {
                'paper_case_3_steps': paper[p['discretization']]['recovered_in_3_steps'],
                'ratio_ge_0.9_forward_backward_lateral':
                    bool(targets) and all(r['ratio'] >= TARGET_RATIO for r in targets)}}


def _run_mujoco(args) -> int:
    """``--driver mujoco``: 0 when every case recovered, 1 when not, 2 for bad input."""
    from footstep_planner.exceptions import ConfigurationError
    from footstep_planner.sim.mujoco_pushes import run_mujoco_pushes
    bad = [n for n in ('force_n', 'push_at_s', 'settle_s', 'duration')
           if not (math.isfinite(getattr(args, n)) and getattr(args, n) > 0.0)]
    if bad:
        print('footstep-planner pushes: error: ' + ', '.join(f'--{n.replace("_", "-")}'
              for n in bad) + ' must be finite and > 0', file=sys.stderr)
        return 2
    try:
        result = run_mujoco_pushes(args)
    except ConfigurationError as exc:
        print(f'footstep-planner pushes: error: {exc}', file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for case in result['cases']:
            j = case['judge']
            print(f"{case['direction_deg']:5.0f} deg, {case['force_n']:.0f} N: "
                  f"{'recovered' if case['recovered'] else 'NOT recovered'} "
                  f"({case['replans']} replans, {case['wall_s']:.1f} s wall)")
            for reason in j['reasons']:
                print(f'    {reason}')
            if 'frames' in case:
                print(f"    frames: {case['frames'].get('path') or case['frames']['message']}")
    return 0 if all(c['recovered'] for c in result['cases']) else 1


def _run_walking(args, params) -> int:
    """Run ``--walking``: print the protocol's table (or JSON); 0 when every target is met."""
    from footstep_planner.sim.walking_pushes import plot_protocol, run_protocol
    if args.step_duration_s is not None:
        params = dict(params or {}, **{'walking.step_duration_s': args.step_duration_s})
    kwargs = {} if not args.ladder else {'ladder': tuple(sorted(args.ladder))}
    result = run_protocol(params, progress=lambda d, p, dv: print(
        f'{d} at {p}: {dv:.2f} m/s', file=sys.stderr, flush=True), **kwargs)
    if args.plot:
        result['plot'] = plot_protocol(result, args.plot)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        table = result['table']
        phases = list(next(iter(table.values())))
        print(f"{'direction':>10} " + ' '.join(f'{p:>11}' for p in phases)
              + f" {'target':>7} {'Atlas':>6}")
        for d, row in table.items():
            print(f'{d:>10} ' + ' '.join(f'{row[p]:11.2f}' for p in phases)
                  + f" {result['targets'][d]:7.2f} {result['atlas'][d]:6.2f}")
        print('targets met:', result['targets_met'])
    return 0 if all(result['targets_met'].values()) else 1


def run(args) -> int:
    if getattr(args, 'walking', False):
        params = None
        if args.params:
            from footstep_planner.config import load_param_file
            params = load_param_file(args.params)
        return _run_walking(args, params)
    if args.driver == 'mujoco':
        return _run_mujoco(args)
    params = None
    if args.params:
        from footstep_planner.config import load_param_file
        params = load_param_file(args.params)
    if args.discretization:
        params = dict(params or {}, discretization=args.discretization)
    result = run_benchmark(params, args.duration, args.directions, args.bisections)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"discretization {result['discretization']}, push {args.duration} s half-sine")
    print(f"{'dir deg':>8} {'recovered N s':>14} {'bound N s':>10} {'ratio':>6} "
          f"{'Koolen disc':>12}")
    for r in result['directions']:
        print(f"{r['direction_deg']:8.0f} {r['recovered_impulse_ns']:14.1f} "
              f"{r['bound_impulse_ns']:10.1f} {r['ratio']:6.2f} "
              f"{r['koolen_disc_impulse_ns']:12.1f}")
    pc = result['paper_case']
    for disc in ('exact', 'euler'):
        c = pc[disc]
        print(f"paper case ({disc}): {PAPER_PEAK_N:.0f} N peak, {pc['impulse_ns']:.1f} N s -> "
              f"recovered={c['recovered']} steps={c['steps']} replans={c['replans']} "
              f"final error {c['final_error_m'] * 1000:.1f} mm")
    print('targets met:', result['targets_met'])
    sys.stdout.flush()
    return 0
