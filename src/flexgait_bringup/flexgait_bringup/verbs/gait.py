"""``flexgait gait set``: send a gait command to a running graph and report the planner's answer.

    flexgait gait set --cadence 115 --step-length 0.75
    flexgait gait set --params my_control.json      # an explicit control-parameter set (JSON/YAML)
"""
from __future__ import annotations

import json
import math
import pathlib
import sys
import time


def add_arguments(p) -> None:
    sub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    s = sub.add_parser("set", help="publish one gait command and wait for the planner's status")
    s.add_argument("--cadence", type=float, help="target cadence [steps/min]")
    s.add_argument("--step-length", type=float, help="target step length [m]")
    s.add_argument("--params", default=None, help="explicit control parameters: a JSON or YAML file of the "
                   "ControlParameters fields, or a walking parameter-set YAML (its control section)")
    s.add_argument("--allow-extrapolation", action="store_true")
    s.add_argument("--at", type=float, default=0.0, help="simulated time to apply it (0 = at once)")
    s.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the planner's answer")
    s.add_argument("--json", action="store_true")


def _load_params(path: str) -> dict:
    import yaml

    text = pathlib.Path(path).read_text()
    d = json.loads(text) if path.endswith(".json") else yaml.safe_load(text)
    if isinstance(d, dict) and "control" in d:
        d = d["control"]
    if not isinstance(d, dict):
        raise ValueError(f"{path}: expected a mapping of control-parameter names to values")
    return d


def main(args) -> int:
    if args.params is None and (args.cadence is None or args.step_length is None):
        print("flexgait gait set: give --cadence and --step-length, or --params FILE", file=sys.stderr)
        return 2
    from flexgait_supraspinal.control_parameters import GaitRequestError
    from flexgait_supraspinal.gait_commands import MODE_PARAMETERS, GaitRequest

    ident = {"command_id": int(time.time() * 1000) % 2_000_000_000, "source": "cli"}
    if args.params:
        try:
            d = _load_params(args.params)
        except (OSError, ValueError) as exc:
            print(f"flexgait gait set: {exc}", file=sys.stderr)
            return 2
        request = GaitRequest(MODE_PARAMETERS, parameters=d, apply_at_s=float(args.at), **ident)
    else:
        request = GaitRequest.target(args.cadence, args.step_length, apply_at_s=args.at,
                                     allow_extrapolation=bool(args.allow_extrapolation), **ident)
    try:
        msg = request.to_msg()
    except GaitRequestError as exc:
        print(f"flexgait gait set: {exc.reason}", file=sys.stderr)
        return 2
    import rclpy

    from flexgait_msgs.msg import GaitCommand, GaitCommandStatus
    from flexgait_common.ros.qos import COMMAND_QOS, STATUS_QOS
    from flexgait_common.topics import TOPICS

    rclpy.init()
    node = rclpy.create_node("flexgait_gait_cli")
    answers = []
    node.create_subscription(GaitCommandStatus, TOPICS["gait_status"],
                             lambda m: answers.append(m) if m.command_id == msg.command_id else None, STATUS_QOS)
    pub = node.create_publisher(GaitCommand, TOPICS["gait_command"], COMMAND_QOS)
    t0 = time.monotonic()
    while pub.get_subscription_count() == 0 and time.monotonic() - t0 < args.timeout:
        rclpy.spin_once(node, timeout_sec=0.05)
    if pub.get_subscription_count() == 0:
        print("flexgait gait set: no planner is listening on /gait_command (is the graph up?)", file=sys.stderr)
        node.destroy_node()
        rclpy.shutdown()
        return 1
    pub.publish(msg)
    while not answers and time.monotonic() - t0 < args.timeout:
        rclpy.spin_once(node, timeout_sec=0.05)
    node.destroy_node()
    rclpy.shutdown()
    if not answers:
        print(f"flexgait gait set: no answer from the planner within {args.timeout} s", file=sys.stderr)
        return 1
    a = answers[0]
    out = {"command_id": a.command_id, "accepted": a.accepted, "field": a.field, "reason": a.reason,
           "applied_at_s": a.applied_at_s if math.isfinite(a.applied_at_s) else None}
    if args.json:
        print(json.dumps(out))
    elif a.accepted:
        print(f"accepted: applies at simulated t = {a.applied_at_s:.3f} s")
    else:
        print(f"rejected ({a.field}): {a.reason}")
    return 0 if a.accepted else 3
