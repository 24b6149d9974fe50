"""Time measured, not guessed.

Tick statistics (duration, period, overruns), delay statistics and the output delay
measured from command echoes: shared by the planner's tick and the bridge.
"""
