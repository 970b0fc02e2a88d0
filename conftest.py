"""Session-wide test environment: DDS on loopback and a ROS domain of this run's own."""
import os
import random

# Set before any test imports rclpy or starts a node process (children inherit it).
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
if "FLEXGAIT_TEST_DOMAIN_ID" in os.environ:
    os.environ["ROS_DOMAIN_ID"] = os.environ["FLEXGAIT_TEST_DOMAIN_ID"]
else:
    # 1..101 are valid Fast DDS domains on Linux; a random one keeps parallel runs apart
    os.environ["ROS_DOMAIN_ID"] = str(random.SystemRandom().randint(1, 101))
