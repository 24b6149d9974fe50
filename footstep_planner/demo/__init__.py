"""The live demo.

Starts the planner and bridge processes, pushes the robot over DDS, records a bag and reports
the recovery.
"""
