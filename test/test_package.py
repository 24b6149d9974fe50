# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The ROS-install path: colcon builds the package and everything lands where ros2 expects."""
import os
from pathlib import Path
import shutil
import subprocess
import sys

import pytest

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent
EXECUTABLES = ('footstep-planner', 'planner_node', 'hrp3l_bridge')


def _entry_points():
    text = (REPO / 'setup.py').read_text()
    return [name for name in EXECUTABLES if f"'{name} = " in text]


@pytest.fixture(scope='module')
def colcon_install(tmp_path_factory):
    if shutil.which('colcon', path=str(VENV_BIN)) is None:
        pytest.fail('colcon is not installed in the venv (requirements.txt pins colcon-core)')
    ws = tmp_path_factory.mktemp('ws')
    ignore = shutil.ignore_patterns('.venv', '.git', 'build', 'install', 'log', 'out',
                                    '__pycache__', '*.egg-info', '.hypothesis', '.pytest_cache')
    shutil.copytree(REPO, ws / 'src' / 'footstep_planner', ignore=ignore)
    env = dict(os.environ, PATH=f'{VENV_BIN}:{os.environ["PATH"]}',
               AMENT_PREFIX_PATH=str(VENV_BIN.parent))
    proc = subprocess.run(['colcon', 'build', '--base-paths', 'src'], cwd=ws, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return ws / 'install' / 'footstep_planner'


def test_every_executable_lands_in_lib_package(colcon_install):
    names = _entry_points()
    assert set(names) == set(EXECUTABLES)
    for name in names:
        exe = colcon_install / 'lib' / 'footstep_planner' / name
        assert exe.is_file() and os.access(exe, os.X_OK), exe


def test_ament_index_marker_package_xml_config_and_urdf_installed(colcon_install):
    share = colcon_install / 'share'
    assert (share / 'ament_index' / 'resource_index' / 'packages' / 'footstep_planner').is_file()
    assert (share / 'footstep_planner' / 'package.xml').is_file()
    for cfg in (REPO / 'config').glob('*.yaml'):
        assert (share / 'footstep_planner' / 'config' / cfg.name).is_file()
    urdfs = list((REPO / 'hrp3l_description' / 'urdf').glob('*.urdf'))
    for urdf in urdfs:
        assert (share / 'footstep_planner' / 'urdf' / urdf.name).is_file()
    for launch in (REPO / 'launch').glob('*.launch.py'):
        assert (share / 'footstep_planner' / 'launch' / launch.name).is_file()


def test_installed_package_finds_its_data_through_the_ament_index(colcon_install):
    site = next((colcon_install / 'lib').glob('python3*/site-packages'))
    env = dict(os.environ, PYTHONPATH=str(site),
               AMENT_PREFIX_PATH=f'{colcon_install}:{VENV_BIN.parent}')
    code = ('from footstep_planner.resources import share_path; '
            "print(share_path('config', 'planner.yaml'))")
    out = subprocess.run([sys.executable, '-c', code], env=env, capture_output=True,
                         text=True, timeout=60, cwd='/')
    assert out.returncode == 0, out.stderr
    assert str(colcon_install) in out.stdout
    exe = colcon_install / 'lib' / 'footstep_planner' / 'footstep-planner'
    out = subprocess.run([sys.executable, str(exe), '--help'], env=env, capture_output=True,
                         text=True, timeout=60, cwd='/')
    assert out.returncode == 0 and 'replay' in out.stdout, out.stderr


def test_package_xml_declares_the_message_packages_used():
    xml = (REPO / 'package.xml').read_text()
    assert '<build_type>ament_python</build_type>' in xml and 'format="3"' in xml
    used = set()
    for path in list((REPO / 'msg_adapters').rglob('*.py')) + list(
            (REPO / 'footstep_planner').rglob('*.py')):
        for line in path.read_text().splitlines():
            for pkg in ('std_msgs', 'std_srvs', 'geometry_msgs', 'nav_msgs', 'sensor_msgs',
                        'trajectory_msgs', 'visualization_msgs', 'diagnostic_msgs',
                        'builtin_interfaces', 'rcl_interfaces', 'rosgraph_msgs'):
                if line.lstrip().startswith(('import ' + pkg, 'from ' + pkg)):
                    used.add(pkg)
    missing = [p for p in used if f'<exec_depend>{p}</exec_depend>' not in xml]
    assert not missing, f'package.xml lacks exec_depend on {missing}'
