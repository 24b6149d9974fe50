# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Start the footstep planner and the HRP3L-JSK bridge on a full ROS 2 Jazzy install.

    ros2 launch footstep_planner footstep_planner.launch.py driver:=mock

(Without ros2launch, e.g. in the PyPI-only venv, ``footstep-planner demo`` starts the same
pair.) Both read their parameter files from share/footstep_planner/config.
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'footstep_planner'
PLANNER_EXECUTABLE = 'planner_node'
BRIDGE_EXECUTABLE = 'hrp3l_bridge'
PLANNER_PARAMS = 'planner.yaml'
BRIDGE_PARAMS = 'bridge.yaml'


def generate_launch_description():
    config = os.path.join(get_package_share_directory(PACKAGE), 'config')
    driver = LaunchConfiguration('driver')
    return LaunchDescription([
        DeclareLaunchArgument('driver', default_value='mock',
                              description='motor driver of the bridge: mock or hrp3l'),
        Node(package=PACKAGE, executable=BRIDGE_EXECUTABLE, name='hrp3l_bridge',
             output='screen',
             parameters=[os.path.join(config, BRIDGE_PARAMS), {'driver': driver}]),
        Node(package=PACKAGE, executable=PLANNER_EXECUTABLE, name='footstep_planner',
             output='screen', parameters=[os.path.join(config, PLANNER_PARAMS)]),
    ])
