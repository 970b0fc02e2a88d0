"""flexgait_common.ros: what the node shells share, apart from the ROS-free rest of the package.

node_base (the model nodes' base class and run loop) and qos (the topics' QoS profiles) import
rclpy; heartbeat (the nodes' liveness monitor) runs on a node; ros_io (stamps in ticks, the
signal messages' codecs) needs the generated message classes; shm_hygiene cleans Fast DDS's
shared memory. No model core imports this subpackage's rclpy modules (tests/test_interfaces.py).
"""
