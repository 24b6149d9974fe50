"""The robot side.

The bridge core that checks and interpolates trajectories, its safety rules and parameters, and
the motor drivers behind one interface.
"""
