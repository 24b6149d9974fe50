# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The DDS tests' own node: an rclpy node in its own context, spun by the test as it waits."""
import time


class ListenerNode:
    """
    A test's node ``name`` in ROS domain ``domain_id`` (the pair's), with its executor.

    Subclasses create their subscriptions and publishers on ``self.node`` after this
    ``__init__``; ``spin`` serves them while the test waits, ``close`` shuts the context.
    """

    def __init__(self, name: str, domain_id: int):
        import rclpy
        import rclpy.executors
        self.rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin(self, seconds: float, until=None) -> bool:
        """Spin for up to ``seconds`` (s), or until ``until()`` holds; return ``until()``."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.02)
            if until is not None and until():
                return True
        return until() if until is not None else True

    def close(self) -> None:
        """Shut the executor, the node and the context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        self.rclpy.shutdown(context=self.context)
