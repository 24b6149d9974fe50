"""The planner's 1 ms tick without ROS.

Inputs and their ages, the trigger, the replan, the deferred whole-body work and the streaming
of windows.
"""
