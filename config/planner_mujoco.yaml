# Planner parameters for the MuJoCo robot's in-process runs (test/stabilizer_runs.py),
# laid over the packaged config/planner.yaml. Why each differs: doc/design/mujoco_recovery.md.
footstep_planner:
  ros__parameters:
    node:
      # count the deferred whole-body work in pieces per tick, not seconds: the same run
      # gives the same trajectories on a loaded machine (the physics is chaotic after the
      # push, so a budget in seconds made every run different)
      deterministic_work: true
