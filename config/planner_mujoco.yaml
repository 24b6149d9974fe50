# Planner parameters for the MuJoCo robot's in-process runs (test/stabilizer_runs.py),
# laid over the packaged config/planner.yaml. Why each differs: doc/design/mujoco_recovery.md.
footstep_planner:
  ros__parameters:
    node:
      # count the deferred whole-body work in pieces per tick, not seconds: the same run
      # gives the same trajectories on a loaded machine (the physics is chaotic after the
      # push, so a budget in seconds made every run different)
      deterministic_work: true
    trigger:
      # the DCM-off-the-plan trigger at 0.5 m (the packaged 0.03 m) leaves a running plan to
      # run: in MuJoCo the true DCM leaves any plan by 3 cm within tens of milliseconds, and
      # each "off plan" replan restarted the steps from a worse state (45-230 replans, every
      # case fell); with one plan run to its end 300-350 N are recovered
      # (doc/design/mujoco_recovery.md, "The stabiliser during steps")
      plan_tolerance_m: 0.5
    limits:
      # the HRP3L's sole rectangle is centred 0.02 m ahead of the sole frame
      # (hrp3l_description.FOOT_CENTER_X_M); 0.02 here puts the planner's support polygon
      # and its steps' ZMP about that centre (footstep_planner/optimizer/sole_geometry.py).
      # Kept at 0 until test/test_mujoco_steps.py's contrasts move to a push that needs a
      # step: with 0.02, 300 and 350 N forward are caught without one
      # (doc/design/mujoco_recovery.md, "The real sole rectangle")
      sole_center_x_m: 0.0
