# Parameters of the hardware bridge (node hrp3l_bridge), ROS 2 parameter-file form.
# Declared with ranges in footstep_planner/bridge/params.py; units are in the names.
#   ros2 run footstep_planner hrp3l_bridge --ros-args --params-file config/bridge.yaml
hrp3l_bridge:
  ros__parameters:
    driver: mock                # mock = simulated HRP3L-JSK; hrp3l = real robot (needs its SDK)
    rate_hz: 1000.0             # control rate: interpolation, driver cycle, state topics
    state_divider: 1            # state topics every n-th tick (1 = at rate_hz)
    watchdog_timeout_s: 0.5     # no valid joint_trajectory for this long -> hold (from the last message)
    max_trajectory_points: 10000
    frame_id: odom              # world frame of com_state, zmp and external_force
    max_step_s: 0.02            # longest step handed to the driver after an executor stall
    diagnostics_period_s: 1.0
    stats_window_ticks: 2000
    push:                       # external_force (geometry_msgs/WrenchStamped): force = peak (N)
      duration_s: 0.1           # the message has no duration field: it is this parameter
      profile: half_sine        # half_sine | constant
      max_force_n: 3000.0       # stronger pushes are refused
    mock:                       # the simulated robot (driver: mock)
      servo_time_constant_s: 0.01
      stabilizer_gain_per_s: 2.0
      stabilizer_max_offset_x_m: 0.08
      stabilizer_max_offset_y_m: 0.04
      contact_height_m: 0.005
      fall_distance_m: 0.3
