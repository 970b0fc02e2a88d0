"""``supraspinal`` node: the planner (flexgait_supraspinal.planner.Supraspinal) as a ROS 2 node.

Subscribes /afferent (ascending pathway, delayed by its conduction delay) and /gait_command;
publishes /descending (DescendingCommand, batched), /descending/initial (latched: the command in
force before t = 0), /gait_command_status (the answer to every command), /gait/active
(latched: the control-parameter set in force and its source) and /gait/switches (every applied
switch: command id and source, acceptance and apply time, the set; switch_record.py).

A gait command switches the control parameters at the planner's next tick (or at its
apply_at_s), whatever the gait phase; the status and /gait/active carry the simulated time at
which it took effect. A NaN, negative or out-of-range request is rejected with the field and
the allowed range; the gait in force continues.

    ros2 run flexgait_supraspinal supraspinal
"""
from __future__ import annotations

import json

import numpy as np

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from flexgait_msgs.msg import ActiveGait, GaitCommand, GaitCommandStatus, GaitSwitch

from flexgait_common.delays import Pathways
from flexgait_common.ros.node_base import BatchingNode, run_node
from flexgait_common.ros.qos import COMMAND_QOS, DATA_QOS, LATCHED_QOS, STATUS_QOS
from flexgait_common.ros.ros_io import AfferentCodec, DescendingCodec, stamp_of_tick
from flexgait_common.topics import TOPICS
from flexgait_sim.params import load_model
from flexgait_spinal.parameters import SpinalParameters

from .control_parameters import ControlParameters, GaitRequestError
from .gait_commands import GaitRequest, GaitSchedule, ScheduledCommand
from .library import METHODS, GaitLibrary
from .planner import Supraspinal
from .planner_parameters import PlannerParameters
from .switch_record import SWITCH_DEPTH, SWITCH_TOPIC, fill_switch

# /gait/switches (switch_record.py): reliable, transient-local, SWITCH_DEPTH deep
SWITCH_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=SWITCH_DEPTH,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)


class SupraspinalNode(BatchingNode):
    def __init__(self):
        super().__init__("supraspinal")
        dp = self.declare_parameter
        dp("planner", "planner_reference")
        dp("gains", [0.0])
        dp("planner_constants_json", "")
        dp("spinal_parameters", "reference")
        dp("form", "original")
        dp("control_json", "")
        dp("library", "")
        dp("library_method", "original")
        dp("max_batch_ticks", 50)
        # commands a launcher publishes before the run (its schedule): the planner says it runs
        # only once it has answered them all, so the plant cannot pass an apply time before the
        # command naming it has arrived (discovery can take seconds of a fast run's simulated time)
        dp("startup_commands", 0)
        pw = Pathways.load()
        dp("ascending_delay_s", pw.delays()["ascending"])
        g = lambda n: self.get_parameter(n).value  # noqa: E731
        pw = pw.with_delays({"ascending": float(g("ascending_delay_s"))})
        self.params = load_model(**self.declare_model())
        planner = PlannerParameters.load(g("planner"))
        gains = list(g("gains"))
        if len(gains) == len(planner.names):
            planner = planner.from_vector(np.array(gains, float))
        if g("planner_constants_json"):
            planner = planner.with_constants(**json.loads(g("planner_constants_json")))
        control = (ControlParameters.from_json(g("control_json")) if g("control_json")
                   else ControlParameters.reference_default())
        self.library = GaitLibrary.load(g("library") or None)
        self.library_method = str(g("library_method"))
        if self.library_method not in METHODS:
            raise ValueError(f"parameter library_method = {self.library_method!r}: allowed {', '.join(METHODS)}")
        self.planner = Supraspinal(self.params, planner, control, pw, spinal=SpinalParameters.load(g("spinal_parameters")),
                                   spinal_form=str(g("form")))
        self.tick_s = pw.tick_s
        self._warm_up()
        self.max_batch = max(1, int(g("max_batch_ticks")))
        self.startup_commands = max(0, int(g("startup_commands")))
        self.end_tick = int(round(self.duration_s / self.tick_s)) if self.duration_s > 0 else None
        self.aff = AfferentCodec(self.planner.al, self.tick_s)
        self.desc = DescendingCodec(self.planner.dl, self.tick_s)
        self.out_codec, self.out_width = self.desc, self.planner.dl.size
        self.pub = self.create_publisher(self.desc.msg_type, TOPICS["descending"], DATA_QOS)
        self.require_subscribers(self.pub, 1)       # the spinal cord
        self.pub0 = self.create_publisher(self.desc.msg_type, TOPICS["descending"] + "/initial", LATCHED_QOS)
        self.pub_status = self.create_publisher(GaitCommandStatus, TOPICS["gait_status"], STATUS_QOS)
        self.pub_active = self.create_publisher(ActiveGait, TOPICS["gait_active"], LATCHED_QOS)
        self.pub_switch = self.create_publisher(GaitSwitch, SWITCH_TOPIC, SWITCH_QOS)
        # raw: the signal batches arrive as CDR bytes and are read with numpy (flexgait_common.cdr)
        self.create_subscription(self.aff.msg_type, TOPICS["afferent"] + "/initial", self._on_aff0, LATCHED_QOS, raw=True)
        self.create_subscription(self.aff.msg_type, TOPICS["afferent"], self._on_aff, DATA_QOS, raw=True)
        self.create_subscription(GaitCommand, TOPICS["gait_command"], self._on_command, COMMAND_QOS)
        self.started = False
        self.next_tick = 0
        self._pending_aff = []
        self.schedule = GaitSchedule()      # accepted switches waiting for their tick
        self.n_accepted = self.n_refused = self.n_applied = self.n_received = 0
        self._active_source = ("default", float("nan"), float("nan"), [], 0)

    def _warm_up(self) -> None:
        """Run the planner once on the body's initial sample before the node goes live: the
        compiled kernels load (or compile) now, not inside a callback where the node would miss
        its heartbeats."""
        from flexgait_sim.plant import Plant

        s0 = Plant(self.params).reset(initial_speed=self.planner.control.initial_speed_m_s).copy()
        self.planner.reset(s0)
        self.planner.push_afferent(0, s0)
        self.planner.step(0)

    # ------------------------------------------------------------------ inputs
    def _on_aff0(self, msg) -> None:
        if self.started:
            return
        s0 = self.aff.decode(msg)[1][0]
        cmd0 = self.planner.reset(s0)
        self.publish(self.pub0, self.desc.encode(0, cmd0))
        self.started = True
        for k0, x in self._pending_aff:
            self.planner.push_afferent_batch(k0, x)
        self._pending_aff = []
        self._publish_active(0)

    def _on_aff(self, msg) -> None:
        self.take_batch(self.aff.decode(msg), self.planner.push_afferent_batch, self._pending_aff)

    def _on_command(self, msg) -> None:
        self.n_received += 1
        req = GaitRequest.from_msg(msg)
        status = GaitCommandStatus()
        status.command_id = req.command_id
        status.header.stamp = stamp_of_tick(self.next_tick, self.aff.tns)
        try:
            command = ScheduledCommand.build(req, self.library, method=self.library_method,
                                             keep_initial_speed=self.planner.control.initial_speed_m_s)
        except GaitRequestError as exc:
            status.accepted = False
            status.field = exc.field
            status.reason = exc.reason
            status.applied_at_s = float("nan")
            self.get_logger().warn(f"gait command {req.command_id} from {req.source!r} rejected: {exc.reason}")
            self.n_refused += 1
            self.pub_status.publish(status)
            return
        self.n_accepted += 1
        item = self.schedule.add(command, self.next_tick, self.tick_s)
        status.accepted = True
        status.applied_at_s = item.tick * self.tick_s
        self.get_logger().info(f"gait command {req.command_id} from {req.source!r} accepted: "
                               f"{command.resolved.source}, applies at t = {item.tick * self.tick_s:.3f} s")
        self.pub_status.publish(status)

    def _publish_active(self, tick: int) -> None:
        src, tc, ts, rows, cid = self._active_source
        m = ActiveGait()
        m.header.stamp = stamp_of_tick(tick, self.aff.tns)
        self.planner.control_target.fill_msg(m.parameters)
        m.source = src
        m.target_cadence_steps_per_min = tc
        m.target_step_length_m = ts
        m.neighbour_rows = [int(r) for r in rows]
        m.command_id = cid
        self.pub_active.publish(m)

    # ------------------------------------------------------------------ the pump
    def inputs_complete(self) -> bool:
        return self.n_received >= self.startup_commands

    def ready_until(self) -> int:
        return self.planner.ready_until()

    def compute(self, first: int, out) -> None:
        for i in range(out.shape[0]):
            k = first + i
            applied = False
            due = self.schedule.due(k)
            for item in due:
                resolved = item.command.resolved
                self.planner.set_control(resolved.control)
                self._active_source = (resolved.source, resolved.target_cadence, resolved.target_step_length,
                                       resolved.neighbour_rows, item.command.request.command_id)
                applied = True
            out[i] = self.planner.step(k)
            for item in due:       # every switch in the record, also those a later one in the tick overrides
                self.n_applied += 1
                self.pub_switch.publish(fill_switch(GaitSwitch(), item, self.n_applied,
                                                    stamp_of_tick(k, self.aff.tns), self.tick_s))
            if applied:
                self._publish_active(k)
                self.get_logger().info(f"t = {k * self.tick_s:.3f} s: gait switched ({self._active_source[0]})")

    def finish(self) -> None:
        self.get_logger().info(f"gait commands: {self.n_accepted} accepted, {self.n_refused} refused; "
                               f"{self.n_applied} switches applied, {len(self.schedule)} still pending at the end")


def main(args=None) -> int:
    return run_node(SupraspinalNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
