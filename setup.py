# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""ament_python package: footstep_planner (with msg_adapters and hrp3l_description)."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'footstep_planner'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    package_data={'hrp3l_description': ['urdf/*.urdf']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/urdf', glob('hrp3l_description/urdf/*.urdf')),
    ],
    install_requires=['setuptools'],
    extras_require={'test': ['pytest', 'hypothesis']},
    zip_safe=False,
    maintainer='footstep_planner developers',
    maintainer_email='dev@footstep-planner.invalid',
    description='Online foot placement for push recovery of humanoids by singular LQ preview '
                'regulation (DIRECT search over footsteps and timing).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'footstep-planner = footstep_planner.cli:main',
            'planner_node = footstep_planner.nodes.planner_node:main',
            'hrp3l_bridge = footstep_planner.nodes.bridge_node:main',
        ],
    },
)
