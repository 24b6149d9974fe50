"""In-process closed loops.

The planner on the continuous LIPM, the real runtime and bridge across transport delays, and
the push benchmark.
"""
