"""The demo's verdict from its recording: recovered or not, the final COM error, and a
recording that does not say where one of the soles ended up."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from footstep_planner import demo_summary
from footstep_planner.recovery_report import Recording, recovered, support_centre
from footstep_planner.types import Footstep

TIMING = {'t_zero_s': 0.0, 't_push_s': 1.0}


def _recording(initial_soles, footsteps=(), com_xy=(0.0, 0.0)) -> Recording:
    """A COM at rest at ``com_xy`` for 2 s; no driver diagnostics, so the final soles are
    the initial ones moved by the last plan's steps."""
    t = np.linspace(0.0, 2.0, 201)
    com = np.tile([com_xy[0], com_xy[1], 0.8], (t.size, 1))
    return Recording(t_zero_s=0.0, com_t=t, com=com, com_vel=np.zeros_like(com),
                     footsteps=tuple(footsteps), initial_soles_xy=tuple(initial_soles))


def _summarize(rec, tmp_path, monkeypatch):
    monkeypatch.setattr(demo_summary, 'read_recording', lambda bag, t_zero_s: rec)
    return demo_summary.summarize('bag', TIMING, tmp_path / 'plots', SimpleNamespace())


def test_both_soles_known_gives_the_verdict_and_the_final_error(tmp_path, monkeypatch):
    rec = _recording(((0.0, 0.1), (0.0, -0.1)), [Footstep('right', 0.02, -0.1, 1.5)],
                     com_xy=(0.01, 0.0))
    out = _summarize(rec, tmp_path, monkeypatch)
    assert out['final_soles_xy'] == [[0.0, 0.1], [0.02, -0.1]]
    assert out['recovered'] is True
    assert out['final_com_error_m'] == pytest.approx(0.0, abs=1e-12)
    assert len(out['plots']) == 3


def test_an_unknown_sole_is_not_recovered_and_does_not_crash(tmp_path, monkeypatch):
    """No initial soles (no joint states) and a plan that only moved the right foot: the
    left sole's final place is unknown, so there is no support centre to measure from."""
    rec = _recording((), [Footstep('right', 0.3, -0.1, 1.5)])
    out = _summarize(rec, tmp_path, monkeypatch)
    assert out['final_soles_xy'] == [None, [0.3, -0.1]]
    assert out['recovered'] is False and math.isnan(out['final_com_error_m'])
    assert len(out['plots']) == 3


def test_support_centre_and_recovered_need_both_soles():
    assert support_centre(((0.0, 0.1), (0.2, -0.1))) == pytest.approx([0.1, 0.0])
    assert support_centre((None, (0.2, -0.1))) is None
    assert recovered(_recording(()), (None, (0.0, 0.0))) is False
