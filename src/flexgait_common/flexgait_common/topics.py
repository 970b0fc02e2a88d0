"""The topics of the flexgait graph: names, message types, and the numbers their QoS is built
from. Plain data, no ROS import: the launcher, the recorder and the tests read it without
rclpy; flexgait_common.ros.qos builds the rclpy profiles from it.
"""
from __future__ import annotations

TOPICS = {
    "clock": "/clock", "afferent": "/afferent", "efferent": "/efferent", "descending": "/descending",
    "body_state": "/body_state", "joint_states": "/joint_states", "wrench_left": "/foot_wrench/left",
    "wrench_right": "/foot_wrench/right", "markers": "/markers", "events": "/gait/events",
    "metrics": "/gait/metrics", "gait_command": "/gait_command", "gait_status": "/gait_command_status",
    "gait_active": "/gait/active", "heartbeat": "/flexgait/heartbeat",
}

# every topic of the graph and its type (the recorder records them all)
TOPIC_TYPES = {
    TOPICS["clock"]: "rosgraph_msgs/msg/Clock",
    TOPICS["afferent"]: "flexgait_msgs/msg/AfferentSignals",
    TOPICS["afferent"] + "/initial": "flexgait_msgs/msg/AfferentSignals",
    TOPICS["efferent"]: "flexgait_msgs/msg/MuscleStimulation",
    TOPICS["descending"]: "flexgait_msgs/msg/DescendingCommand",
    TOPICS["descending"] + "/initial": "flexgait_msgs/msg/DescendingCommand",
    TOPICS["body_state"]: "flexgait_msgs/msg/BodyState",
    TOPICS["joint_states"]: "sensor_msgs/msg/JointState",
    TOPICS["wrench_left"]: "geometry_msgs/msg/WrenchStamped",
    TOPICS["wrench_right"]: "geometry_msgs/msg/WrenchStamped",
    TOPICS["markers"]: "visualization_msgs/msg/MarkerArray",
    TOPICS["events"]: "flexgait_msgs/msg/GaitEvent",
    TOPICS["metrics"]: "flexgait_msgs/msg/GaitMetrics",
    TOPICS["gait_command"]: "flexgait_msgs/msg/GaitCommand",
    TOPICS["gait_status"]: "flexgait_msgs/msg/GaitCommandStatus",
    TOPICS["gait_active"]: "flexgait_msgs/msg/ActiveGait",
    TOPICS["heartbeat"]: "flexgait_msgs/msg/Heartbeat",
}
LATCHED_TOPICS = {TOPICS["afferent"] + "/initial", TOPICS["descending"] + "/initial", TOPICS["gait_active"]}
# topics whose header stamp is simulated time (log time = stamp); the others are logged at the
# latest /clock time (the command's stamp is the sender's, the heartbeat's wall time)
SIM_STAMPED = set(TOPIC_TYPES) - {TOPICS["markers"], TOPICS["gait_command"], TOPICS["heartbeat"]}

# how many of the latest messages a late joiner still gets (history KEEP_LAST, transient local):
# gait commands: a schedule sent at start-up must reach a planner or recorder that joins late
COMMAND_DEPTH = 200
# the answers to them: kept for late joiners too, or a recorder that subscribes after the planner
# answered a start-up schedule records none of the answers (a 120 s walk with four --switch-to
# commands recorded 0 statuses); a client that waits for its own answer filters by command_id
STATUS_DEPTH = 200
# heartbeats (best effort)
HEARTBEAT_DEPTH = 20
