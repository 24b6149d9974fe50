"""The simulated robot behind the driver interface.

A LIPM body with an idealised DCM stabiliser, its kinematics, motion and sensors.
"""
