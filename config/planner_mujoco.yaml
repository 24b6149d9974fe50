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
