"""The footstep decision.

The recovery problem, steps, swing, cost, the DIRECT search, the trigger and the plan built
from the decision (paper sections II, IV, V).
"""
