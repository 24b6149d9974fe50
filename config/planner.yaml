# Parameters of the footstep planner, in ROS 2 parameter-file form. The same file drives the
# library (FootPlacementPlanner.from_yaml), the node (--ros-args --params-file) and the CLI.
# Units are in the names. Sections are nested names (e.g. limits.step_length_max_m).
footstep_planner:
  ros__parameters:
    # --- model (singular-LQ core)
    dt_s: 0.005
    com_height_m: 0.62
    gravity_mps2: 9.80665
    discretization: exact      # 'euler' = paper's eq. 5; 'exact' = zero-order hold (NOTES.md)
    # --- foot placement optimizer (paper section IV-V; footstep_planner/optimizer/params.py)
    planner:
      horizon_samples: 300
      output_horizon_s: 5.0
      direct_max_evaluations: 175
      direct_max_iterations: 8
      direct_epsilon: 0.0001
      direct_polish_divisions: 0
      step_duration_s: 0.3
      first_step_time_min_s: 0.15
      first_step_time_max_s: 0.5
      first_step_time_min_swinging_s: 0.05
      swing_time_min_s: 0.2
      first_foot_deadband_m: 0.005
      zero_step_margin_m: 0.03
      search_margin_fraction: 0.25
      penalty_offset_mps2: 1000.0
      penalty_gain_mps2_per_m: 10000.0
    # --- kinematic limits and robot geometry (sole/hip sizes are assumptions)
    limits:
      step_length_max_m: 0.4
      step_width_max_m: 0.45
      min_inner_distance_m: 0.03
      nominal_width_m: 0.18
      sole_length_m: 0.22
      sole_width_m: 0.12
      sole_center_x_m: 0.0          # sole rectangle ahead of the sole frame (0: the paper's)
      thigh_length_m: 0.3
      shank_length_m: 0.3
      leg_reach_ratio: 0.95
      hip_below_com_m: 0.1
      hip_offset_y_m: 0.09
      ankle_height_m: 0.08
    # --- cycloid swing foot
    swing:
      step_height_m: 0.05
    # --- replanning trigger (paper section V)
    trigger:
      body_shift_m: 0.03
      plan_tolerance_m: 0.03
      settle_time_s: 0.5
    # --- whole-body joint trajectories (paper III-B; footstep_planner/whole_body/generator.py)
    whole_body:
      zmp_tolerance_m: 0.005       # ZMP correction stops within this of the planned ZMP
      max_iterations: 5            # cap on ZMP-correction iterations (then: not converged)
      window_max_iterations: 3     # the trigger tick's first window stops here when feasible; the next
                                   # tick sends it again corrected to max_iterations (tick_budget.md)
      stall_ratio: 0.9             # stop when an iteration removes < 10 % of the error
      max_zmp_error_m: 0.08        # still further off after the correction: infeasible
      ilc_gain: 0.8                # share of the multi-link ZMP error fed back per iteration
      body_height_m: 0.609         # waist height, designed in advance (standing posture)
      height_gain: 1.0             # waist height corrected so the multi-link COM stays level
      floor_height_m: 0.0
      window_s: 0.2                # first window, published in the trigger tick: it must last until
                                   # the full trajectory has arrived (on a loaded 2-core machine
                                   # that took 60-120 ms after the trigger; 0.1 s ran out)
      horizon_s: 2.5               # whole joint trajectory, streamed over the next ticks (the
                                   # last landing is within 1 s; then the bridge holds the end)
      chunk_frames: 100            # frames per incremental piece (WholeBodyJob.step)
      com_alignment_passes: 4      # Newton steps matching the first frame's COM to the state
      velocity_alignment_s: 0.1    # > 0: waist lead so the multi-link COM starts at the measured velocity
    # --- walking (issue 11; footstep_planner/walking/params.py, doc/design/walking.md); the
    # kinematic limits are limits.* above, shared with the recovery steps
    walking:
      step_duration_s: 0.8         # landing to landing, double support included
      double_support_s: 0.2        # landing to the next lift-off
      start_shift_s: 0.8           # double support before the first lift-off and after the closing landing
      max_step_forward_m: 0.25     # body advance per step from cmd_vel (also <= limits.step_length_max_m)
      max_step_lateral_m: 0.12     # lateral opening beyond the nominal width per step
      max_yaw_per_step_rad: 0.3    # heading change per step
      swing_height_m: 0.04         # cycloid peak
      swing_vertical_share: 0.15   # share of the swing at each end with vertical sole motion only
      preview_horizon_s: 3.0       # the regenerated pattern (eq. 28 with eq. 30 over it)
      max_goal_steps: 64           # most landings for a footstep_goal list
      recovery_steps: true         # a push while walking is answered with steps, never a ZMP shift only
    # --- the node (footstep_planner/runtime/params.py; the other node.* keep their defaults)
    node:
      cmd_vel_timeout_s: 0.5       # a walk started by cmd_vel stops after this long without a Twist
