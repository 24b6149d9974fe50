<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>footstep_planner</name>
  <version>0.1.0</version>
  <description>
    Online foot placement for humanoid push recovery by singular LQ preview regulation:
    nondivergence condition, O(N) COM generation, DIRECT search over footsteps and timing,
    whole-body joint trajectories for HRP3L-JSK, a hardware bridge with a mock robot, and
    rosbag2 (MCAP) record and replay.
  </description>
  <maintainer email="dev@footstep-planner.invalid">footstep_planner developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <!-- not in rosdep's Debian keys: installed with pip (see requirements.txt) -->
  <exec_depend>python3-numba-pip</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>

  <test_depend>ament_copyright</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-mypy</test_depend>
  <!-- not in rosdep's Debian keys: installed with pip (see requirements.txt) -->
  <test_depend>python3-import-linter-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
