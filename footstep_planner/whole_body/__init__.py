"""From a recovery plan to joint trajectories.

Leg IK, multi-link kinematics and ZMP, and the iterative ZMP correction on the multi-link model
(paper III-B).
"""
