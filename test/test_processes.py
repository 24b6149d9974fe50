# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Child processes: SIGINT first, SIGKILL only for one that hangs; output in the log."""
import math

from footstep_planner.demo.processes import start_python, stop

GRACEFUL = ('import signal, sys, time\n'
            'signal.signal(signal.SIGINT, lambda *a: sys.exit(0))\n'
            "print('up', flush=True)\n"
            'time.sleep(30)\n')
STUBBORN = ('import signal, time\n'
            'signal.signal(signal.SIGINT, signal.SIG_IGN)\n'
            "print('up', flush=True)\n"
            'time.sleep(30)\n')


def _wait_for(log, text, proc):
    import time
    for _ in range(200):
        if log.exists() and text in log.read_text():
            return
        assert proc.poll() is None, log.read_text()
        time.sleep(0.02)
    raise AssertionError(f'{text!r} never appeared in {log}')


def test_sigint_stops_a_well_behaved_child_quickly(tmp_path):
    log = tmp_path / 'child.log'
    proc = start_python(['-c', GRACEFUL], log)
    _wait_for(log, 'up', proc)
    code, seconds = stop(proc, timeout_s=5.0)
    assert code == 0 and seconds < 2.0


def test_a_child_that_ignores_sigint_is_killed(tmp_path):
    log = tmp_path / 'child.log'
    proc = start_python(['-c', STUBBORN], log)
    _wait_for(log, 'up', proc)
    code, seconds = stop(proc, timeout_s=0.3)
    assert code == -9 and math.isinf(seconds)


def test_stopping_an_exited_child_reports_its_code(tmp_path):
    proc = start_python(['-c', 'import sys; sys.exit(3)'], tmp_path / 'c.log')
    proc.wait(10)
    assert stop(proc) == (3, 0.0)


def test_sigterm_on_request(tmp_path):
    import signal
    script = GRACEFUL.replace('signal.SIGINT', 'signal.SIGTERM')
    log = tmp_path / 'child.log'
    proc = start_python(['-c', script], log)
    _wait_for(log, 'up', proc)
    code, seconds = stop(proc, timeout_s=5.0, sig=signal.SIGTERM)
    assert code == 0 and seconds < 2.0


def test_rss_of_a_live_and_of_a_gone_process(tmp_path):
    import os

    from footstep_planner.demo.processes import rss_mb
    assert 1.0 < rss_mb(os.getpid()) < 100000.0
    proc = start_python(['-c', 'pass'], tmp_path / 'c.log')
    proc.wait(10)
    assert math.isnan(rss_mb(proc.pid))


def test_a_child_dies_with_the_process_that_started_it(tmp_path):
    """A killed starter leaves no child behind (PR_SET_PDEATHSIG)."""
    import os
    import signal as sig
    import subprocess
    import sys
    import time
    pid_file = tmp_path / 'child.pid'
    starter = subprocess.Popen([sys.executable, '-c', (
        'import sys, time\n'
        'from footstep_planner.demo.processes import start_python\n'
        f'p = start_python(["-c", "import time; time.sleep(60)"], {str(tmp_path / "c.log")!r})\n'
        f'open({str(pid_file)!r}, "w").write(str(p.pid))\n'
        'time.sleep(60)\n')])
    try:
        for _ in range(100):
            if pid_file.exists() and pid_file.read_text():
                break
            time.sleep(0.05)
        child = int(pid_file.read_text())
        os.kill(starter.pid, sig.SIGKILL)
        starter.wait(5)
        for _ in range(100):
            try:
                os.kill(child, 0)
            except ProcessLookupError:
                break
            time.sleep(0.05)
        else:
            os.kill(child, sig.SIGKILL)
            raise AssertionError('the child outlived its starter')
    finally:
        if starter.poll() is None:
            starter.kill()
