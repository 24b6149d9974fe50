"""ROS 2 nodes: thin shells (parameters, QoS, timers, diagnostics) over the pure modules."""
