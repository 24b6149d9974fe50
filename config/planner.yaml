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
