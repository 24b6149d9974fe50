# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The bridge node in-process: parameters with ranges, run-time changes, services."""
import pytest

pytestmark = pytest.mark.ros


@pytest.fixture
def bridge():
    from footstep_planner.nodes.bridge_node import Hrp3lBridgeNode
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    context = rclpy.Context()
    rclpy.init(context=context)
    node = None
    try:
        node = Hrp3lBridgeNode(context=context)
        client = rclpy.create_node('bridge_node_test', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        executor.add_node(client)
        yield node, client, executor
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def _call(executor, client, srv_type, name, request):
    cli = client.create_client(srv_type, name)
    assert cli.wait_for_service(timeout_sec=5.0)
    future = cli.call_async(request)
    executor.spin_until_future_complete(future, timeout_sec=5.0)
    return future.result()


def test_parameters_have_ranges_and_only_some_change_at_run_time(bridge):
    from rclpy.parameter import Parameter
    node, _, _ = bridge
    desc = node.describe_parameter('watchdog_timeout_s')
    assert desc.floating_point_range[0].from_value == 0.005
    assert 'one of' in node.describe_parameter('driver').additional_constraints
    ok = node.set_parameters([Parameter('watchdog_timeout_s', value=0.25)])[0]
    assert ok.successful and node.core.safety.watchdog_timeout_s == 0.25
    refused = node.set_parameters([Parameter('rate_hz', value=500.0)])[0]
    assert not refused.successful and 'read-only' in refused.reason
    out_of_range = node.set_parameters([Parameter('push.duration_s', value=-1.0)])[0]
    assert not out_of_range.successful


def test_enable_and_emergency_stop_services(bridge):
    from std_srvs.srv import SetBool, Trigger
    node, client, executor = bridge
    assert _call(executor, client, SetBool, '/hrp3l_bridge/enable',
                 SetBool.Request(data=True)).success
    assert node.core.driver.enabled and node.core.safety.state == 'armed'
    assert _call(executor, client, Trigger, '/hrp3l_bridge/emergency_stop',
                 Trigger.Request()).success
    rearm = _call(executor, client, SetBool, '/hrp3l_bridge/enable', SetBool.Request(data=True))
    assert not rearm.success and 'disarm first' in rearm.message
    assert _call(executor, client, SetBool, '/hrp3l_bridge/enable',
                 SetBool.Request(data=False)).success
    assert not node.core.driver.enabled
