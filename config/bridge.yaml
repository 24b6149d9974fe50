# Parameters of the hardware bridge (node hrp3l_bridge), ROS 2 parameter-file form.
# Declared with ranges in footstep_planner/bridge/params.py; units are in the names.
#   ros2 run footstep_planner hrp3l_bridge --ros-args --params-file config/bridge.yaml
hrp3l_bridge:
  ros__parameters:
    driver: mock                # mock = simulated HRP3L-JSK; mujoco = rigid-body simulation; hrp3l = real robot (needs its SDK)
    rate_hz: 1000.0             # control rate: interpolation, driver cycle, state topics
    state_divider: 1            # state topics every n-th tick (1 = at rate_hz)
    watchdog_timeout_s: 0.5     # no valid joint_trajectory for this long -> hold (from the last message)
    max_trajectory_points: 10000
    frame_id: odom              # world frame of com_state, zmp and external_force
    max_step_s: 0.1             # longest step handed to the driver after an executor stall
    diagnostics_period_s: 1.0
    stats_window_ticks: 2000
    entry_blend_s: 0.05         # mujoco/real drivers: a jump into a new trajectory fades out over this
    ground_truth_rate_hz: 500.0 # sim/ground_truth (nav_msgs/Odometry of base_link) when the driver has one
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
    mujoco:                     # the rigid-body simulation (driver: mujoco)
      timestep_s: 0.001         # physics step; a longer control period is cut into these
      friction: 0.8             # soles on the floor; >= 0.8
      servo_kp_nm_per_rad: 6000.0
      servo_kv_nms_per_rad: 60.0
      armature_kgm2: 0.1
      push_height_m: 0.803      # pushes act on the waist this high above the floor (standing)
      contact_threshold_n: 30.0 # the estimator's contact threshold
      slip_ratio: 0.7           # tangential / normal force beyond which a loaded sole may slide
      fall_height_m: 0.35       # waist lower than this: fallen
    stabilizer:                 # the driver's stabiliser (driver: mujoco); doc/design/stabiliser.md
      enabled: true
      dcm_gain_per_s: 4.0
      zmp_margin_m: 0.01
      reference_filter_s: 0.01
      ankle_damping_nms_per_rad: 150.0
      ankle_return_s: 1.0
      ankle_limit_rad: 0.15
      force_difference_gain_m_per_ns: 2.0e-6
      force_difference_return_s: 0.5
      force_difference_limit_m: 0.02
      com_gain_per_s: 0.5
      com_admittance_per_s: 5.0
      waist_return_s: 20.0
      waist_limit_m: 0.04
      waist_rate_limit_mps: 0.3
      attitude_gain_per_s: 1.0
      attitude_return_s: 10.0
      attitude_limit_rad: 0.1
      servo_kp_nm_per_rad: 6000.0
      gravity_gain: 1.0
      gravity_filter_s: 0.02
      contact_force_n: 30.0
      unloaded_ankle_return_s: 0.05
      swing_world_weight: 1.0
      swing_height_m: 0.005
      swing_blend_s: 0.03
      landing_release_s: 0.1
