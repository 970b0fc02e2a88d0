"""``live`` node: the running graph over the Foxglove WebSocket protocol, and the gait picker page.

Serves, on 127.0.0.1 unless ``host`` says otherwise (docs/LIVE.md):

* ``/scene`` (foxglove.SceneUpdate: segments, muscles coloured by activation, feet, ground
  reaction arrows from /body_state), ``/tf`` (foxglove.FrameTransforms: world -> trunk), JSON copies of
  ``/joint_states``, ``/foot_wrench/left|right``, ``/gait/events``, ``/gait/metrics``,
  ``/gait/active``, ``/gait_command_status``, ``/clock``, and ``/activations`` (one key per
  muscle); every message stamped in simulated time, and the server's time is /clock's;
* ``/gait_command``: a client channel (JSON, live/commands.py) turned into a GaitCommand for the
  planner; the answer (the planner's, or the bridge's for a malformed message) is on
  ``/live/answer``;
* the picker page over HTTP (live/page.py) on ``http_port``.

Never on the graph's critical path: it subscribes to a plant topic only while a client wants a
channel made from it, best-effort, keeping only the latest scene message, so DDS drops what it
has not taken instead of holding the plant back; a slow client loses its oldest messages in the
server's backlog; it converts at most ``rate_hz`` scenes a wall second and nothing without a
subscriber; it runs at a lower priority (``nice_increment``).

    python -m flexgait_bringup.live.bridge_node --ros-args -p port:=8765 -p http_port:=8766   # by hand
"""
from __future__ import annotations

import collections
import json
import os
import pathlib
import queue
import time

import foxglove
from foxglove import Capability, Channel, StatusLevel
from foxglove.channels import FrameTransformsChannel, SceneUpdateChannel
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from flexgait_msgs.msg import ActiveGait, BodyState, GaitCommand, GaitCommandStatus, GaitEvent, GaitMetrics
from flexgait_common.ros.node_base import ModelNode, run_node
from flexgait_common.ros.qos import COMMAND_QOS, LATCHED_QOS, STATUS_QOS
from flexgait_common.topics import TOPICS

from . import commands, convert, scene

COMMAND_TOPIC = TOPICS["gait_command"]
ANSWER_TOPIC = "/live/answer"
# command ids of this bridge's commands: far above the CLI's (ms mod 2e9) and a schedule's (1, 2, ...)
COMMAND_ID_BASE = 3_000_000_000
MAX_COMMANDS_PER_S = 10          # per client; more are refused (a flood changes nothing)
# best effort, latest only: the plant's writers never wait for this reader
LATEST = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST, depth=1,
                    durability=DurabilityPolicy.VOLATILE)
STREAM = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST, depth=64,
                    durability=DurabilityPolicy.VOLATILE)
# topic -> (type, qos, every message (True) or the latest only)
INPUTS = {
    TOPICS["markers"]: (MarkerArray, LATEST, False),
    TOPICS["body_state"]: (BodyState, LATEST, False),
    TOPICS["joint_states"]: (JointState, LATEST, False),
    TOPICS["wrench_left"]: (WrenchStamped, LATEST, False),
    TOPICS["wrench_right"]: (WrenchStamped, LATEST, False),
    TOPICS["clock"]: (Clock, LATEST, False),
    TOPICS["events"]: (GaitEvent, STREAM, True),
    TOPICS["metrics"]: (GaitMetrics, STREAM, True),
    TOPICS["gait_status"]: (GaitCommandStatus, STATUS_QOS, True),   # the planner's: keep-last writers,
    TOPICS["gait_active"]: (ActiveGait, LATCHED_QOS, True),         # a reliable reader never blocks them
}
JSON_TOPICS = [t for t in INPUTS if t not in (TOPICS["markers"], TOPICS["body_state"])]   # those two: /scene, /tf
# the plant's topics each served channel needs: a topic is subscribed only while a channel that
# needs it has a subscriber (with no viewer the bridge takes nothing from the plant); /clock
# whenever any of them is
NEEDS = {"/scene": (TOPICS["markers"], TOPICS["body_state"]), "/tf": (TOPICS["body_state"],),
         "/activations": (TOPICS["body_state"],),
         **{t: (t,) for t in (TOPICS["joint_states"], TOPICS["wrench_left"], TOPICS["wrench_right"], TOPICS["clock"],
                              TOPICS["events"], TOPICS["metrics"])}}
ALWAYS = (TOPICS["gait_status"], TOPICS["gait_active"])       # the planner's: answers, the gait in force


class ClientGate:
    """The client side, ROS-free: which client channels may publish commands, the commands they
    sent (parsed), and the answers owed. Called from the WebSocket server's thread."""

    def __init__(self, answer, now=time.monotonic):
        self.answer = answer                     # answer(dict): to the clients
        self.now = now
        self.allowed: set[tuple[int, int]] = set()
        self.pending: queue.SimpleQueue = queue.SimpleQueue()      # (client id, ClientCommand)
        self._sent: dict[int, collections.deque] = {}
        self.refused = 0

    def refuse(self, client_id: int, field: str, reason: str, request_id=None) -> None:
        self.refused += 1
        self.answer({"source": "bridge", "client_id": client_id, "request_id": request_id, "accepted": False,
                     "field": field, "reason": reason})

    def advertise(self, client_id: int, channel_id: int, topic: str, encoding: str) -> None:
        if topic != COMMAND_TOPIC or encoding != "json":
            self.refuse(client_id, "channel", f"clients may publish only on {COMMAND_TOPIC} with JSON encoding; "
                                              f"channel {topic!r} ({encoding}) is ignored")
            return
        self.allowed.add((client_id, channel_id))

    def unadvertise(self, client_id: int, channel_id: int) -> None:
        self.allowed.discard((client_id, channel_id))

    def message(self, client_id: int, channel_id: int, data: bytes) -> None:
        if (client_id, channel_id) not in self.allowed:
            self.refuse(client_id, "channel", f"channel {channel_id} is not an advertised {COMMAND_TOPIC} channel")
            return
        sent = self._sent.setdefault(client_id, collections.deque())
        t = self.now()
        while sent and t - sent[0] > 1.0:
            sent.popleft()
        try:
            cmd = commands.parse(data)
        except commands.ClientCommandError as exc:
            self.refuse(client_id, exc.field, exc.reason)
            return
        if len(sent) >= MAX_COMMANDS_PER_S:
            self.refuse(client_id, "message", f"more than {MAX_COMMANDS_PER_S} commands in a second: "
                                              f"this one is dropped", cmd.request_id)
            return
        sent.append(t)
        self.pending.put((client_id, cmd))


class _Listener(foxglove.websocket.ServerListener):
    def __init__(self, gate: ClientGate, on_subscribe):
        self.gate = gate
        self.on_subscribe_cb = on_subscribe

    def on_client_advertise(self, client, channel) -> None:
        self.gate.advertise(client.id, channel.id, channel.topic, channel.encoding)

    def on_client_unadvertise(self, client, client_channel_id) -> None:
        self.gate.unadvertise(client.id, client_channel_id)

    def on_message_data(self, client, client_channel_id, data) -> None:
        self.gate.message(client.id, client_channel_id, data)

    def on_subscribe(self, client, channel) -> None:
        self.on_subscribe_cb(channel.topic)


class LiveNode(ModelNode):
    def __init__(self):
        super().__init__("live")
        dp = self.declare_parameter
        dp("host", "127.0.0.1")
        dp("port", 8765)
        dp("http_port", 8766)            # -1: no page
        dp("library", "")                # the planner's gait library (for the page)
        dp("rate_hz", 20.0)              # scenes and joint states per wall second, at most
        dp("nice_increment", 5)
        dp("drain_period_s", 0.02)
        dp("info_path", "")              # write {"ws_url", "page_url"} here once serving
        dp("model", "human_3d")          # for the muscle names of /activations
        g = lambda n: self.get_parameter(n).value  # noqa: E731
        if int(g("nice_increment")) > 0:
            os.nice(int(g("nice_increment")))
        self.period_s = 1.0 / max(float(g("rate_hz")), 0.1)
        self.drain_period_s = float(g("drain_period_s"))
        self.model = str(g("model"))
        self.latest: dict[str, bytes] = {}
        self.streams: collections.deque = collections.deque(maxlen=512)      # (topic, bytes)
        self.count = 0
        self.gate = ClientGate(self._answer)
        self.server = foxglove.start_server(
            name="flexgait", host=str(g("host")), port=int(g("port")),
            capabilities=[Capability.ClientPublish, Capability.Time], supported_encodings=["json"],
            server_listener=_Listener(self.gate, self._on_subscribe), message_backlog_size=256)
        self.scene_ch = SceneUpdateChannel("/scene")
        self.tf_ch = FrameTransformsChannel("/tf")
        self.json_ch = {t: Channel(t, schema=convert.json_schema(INPUTS[t][0])) for t in JSON_TOPICS}
        self.act_ch = Channel("/activations", message_encoding="json")
        self.answer_ch = Channel(ANSWER_TOPIC, message_encoding="json")
        self.cmd_pub = self.create_publisher(GaitCommand, COMMAND_TOPIC, COMMAND_QOS)
        self.subs: dict = {}                 # topic -> its subscription, while needed
        self._subscribe(set(ALWAYS))
        self.owed: dict[int, tuple[int, object]] = {}       # command id -> (client id, request id)
        self.next_id = COMMAND_ID_BASE
        self.sim_ns = 0
        self._last_flush = 0.0
        self._replay_active = False
        self.active = None                   # the latest /gait/active
        self.body = None                     # the latest /body_state (its ground reaction: /scene's arrows)
        self.muscle_labels: list[str] = []
        self.page = None
        ws_url = f"ws://{g('host')}:{self.server.port}"
        info = {"ws_url": ws_url, "ws_port": self.server.port, "page_url": None}
        if int(g("http_port")) >= 0:
            from .page import PageServer, page_config

            self.page = PageServer(str(g("host")), int(g("http_port")),
                                   page_config(str(g("library")) or None, self.server.port))
            info["page_url"] = self.page.url
        if g("info_path"):
            tmp = pathlib.Path(g("info_path") + ".tmp")
            tmp.write_text(json.dumps(info))
            os.replace(tmp, g("info_path"))          # a reader never sees half of it
        self.heartbeat.state = self.heartbeat.msg_type.STATE_RUNNING
        self.get_logger().info(f"live: Foxglove WebSocket on {ws_url}; gait picker on {info['page_url']}")

    # ------------------------------------------------------------------ inputs
    def _callback(self, topic: str, every: bool):
        def cb(data: bytes) -> None:
            self.count += 1
            if every:
                self.streams.append((topic, data))
            else:
                self.latest[topic] = data
        return cb

    def _subscribe(self, wanted: set) -> None:
        """Subscribe to the topics in ``wanted`` (and to no other)."""
        for topic in set(self.subs) - wanted:
            self.destroy_subscription(self.subs.pop(topic))
            self.latest.pop(topic, None)
        for topic in wanted - set(self.subs):
            cls, qos, every = INPUTS[topic]
            self.subs[topic] = self.create_subscription(cls, topic, self._callback(topic, every), qos, raw=True)

    def _channel(self, name: str):
        return {"/scene": self.scene_ch, "/tf": self.tf_ch, "/activations": self.act_ch}.get(name) or self.json_ch[name]

    def wanted(self) -> set:
        """The topics the channels with a subscriber need now."""
        out = {t for ch, topics in NEEDS.items() if self._channel(ch).has_sinks() for t in topics}
        return out | {TOPICS["clock"]} | set(ALWAYS) if out else set(ALWAYS)

    def _on_subscribe(self, topic: str) -> None:
        if topic == TOPICS["gait_active"]:       # a new viewer gets the gait in force at once
            self._replay_active = True

    # ------------------------------------------------------------------ outputs
    def _answer(self, d: dict) -> None:
        self.answer_ch.log(d, log_time=self.sim_ns)
        if not d.get("accepted") and d.get("source") == "bridge":
            self.server.publish_status(f"gait command refused ({d['field']}): {d['reason']}", StatusLevel.Error)

    def _stamp(self, msg) -> int:
        stamp = getattr(getattr(msg, "header", None), "stamp", None)
        return convert.stamp_ns(stamp) if stamp is not None else self.sim_ns

    def _log_json(self, topic: str, msg) -> None:
        ch = self.json_ch[topic]
        if ch.has_sinks():
            ch.log(convert.to_dict(msg), log_time=self._stamp(msg))

    def _take(self, topic: str):
        data = self.latest.pop(topic, None)
        return None if data is None else deserialize_message(data, INPUTS[topic][0])

    def flush(self) -> None:
        """Send what has arrived: every stream message, the latest of the others."""
        self._subscribe(self.wanted())
        clock = self._take(TOPICS["clock"])
        if clock is not None:
            self.sim_ns = convert.stamp_ns(clock.clock)
            self.server.broadcast_time(self.sim_ns)
            self._log_json(TOPICS["clock"], clock)
        while self.streams:
            topic, data = self.streams.popleft()
            msg = deserialize_message(data, INPUTS[topic][0])
            self._log_json(topic, msg)
            if topic == TOPICS["gait_status"]:
                self._status(msg)
            elif topic == TOPICS["gait_active"]:
                self.active = msg
        if self._replay_active and self.active is not None:
            self._replay_active = False
            self._log_json(TOPICS["gait_active"], self.active)
        for topic in (TOPICS["joint_states"], TOPICS["wrench_left"], TOPICS["wrench_right"]):
            msg = self._take(topic)
            if msg is not None:
                self._log_json(topic, msg)
        body = self._take(TOPICS["body_state"])
        if body is not None and body.n_samples > 0:
            self.body = body
            ns = convert.stamp_ns(body.header.stamp) + int(round((body.n_samples - 1) * body.sample_period_s * 1e9))
            k = body.n_samples - 1          # the latest sample
            if self.tf_ch.has_sinks() and body.nq >= 7:
                self.tf_ch.log(scene.trunk_transform(body.qpos[k * body.nq:k * body.nq + 7], ns), log_time=ns)
            if self.act_ch.has_sinks():
                self.act_ch.log(self._activations(body), log_time=ns)
        markers = self._take(TOPICS["markers"])
        if markers is not None and self.scene_ch.has_sinks():
            grf = list(self.body.ground_reaction_n[-6:]) if self.body is not None else []
            forces = [tuple(grf[3 * leg:3 * leg + 3]) for leg in (0, 1)] if len(grf) == 6 else []
            ns = convert.stamp_ns(markers.markers[0].header.stamp) if markers.markers else self.sim_ns
            self.scene_ch.log(scene.scene_update(markers, forces, ns), log_time=ns)

    def _activations(self, body) -> dict:
        n = len(body.activation) // body.n_samples
        last = body.activation[-n:]
        if len(self.muscle_labels) != n:
            self.muscle_labels = _muscle_labels(self.model, n)
        names = self.muscle_labels
        return {"activation": {k: float(a) for k, a in zip(names, last)}}

    def _status(self, msg) -> None:
        who = self.owed.pop(msg.command_id, None)
        if who is None:
            return
        self._answer({"source": "planner", "client_id": who[0], "request_id": who[1],
                      "command_id": msg.command_id, "accepted": bool(msg.accepted), "field": msg.field,
                      "reason": msg.reason, "applied_at_s": convert.json_value(float(msg.applied_at_s))})

    def send_commands(self) -> None:
        while True:
            try:
                client_id, cmd = self.gate.pending.get_nowait()
            except queue.Empty:
                return
            cid = self.next_id
            self.next_id = COMMAND_ID_BASE + (self.next_id - COMMAND_ID_BASE + 1) % 1_000_000_000
            m = commands.to_request(cmd, cid, source=f"live:client{client_id}").to_msg()
            self.owed[cid] = (client_id, cmd.request_id)
            self.publish(self.cmd_pub, m)

    # ------------------------------------------------------------------ loop
    def advance(self) -> bool:
        self.send_commands()
        now = time.monotonic()
        if now - self._last_flush >= self.period_s or self.streams:
            self._last_flush = now
            self.flush()
        return False

    def idle_wait(self, ex) -> None:
        """Sleep ``drain_period_s``, then take what has arrived (as the recorder does)."""
        time.sleep(self.drain_period_s)
        quiet = 0
        while quiet < 3:
            before = self.count
            ex.spin_once(timeout_sec=0.0)
            quiet = quiet + 1 if self.count == before else 0

    def finish(self) -> None:
        if self.page is not None:
            self.page.stop()
        self.server.stop()


def _muscle_labels(model: str, n: int) -> list[str]:
    """'<muscle>_l', '<muscle>_r' in the plant's activation order (left leg first)."""
    from flexgait_sim.params import load_model

    names = [m.name for m in load_model(model).muscles]
    if 2 * len(names) != n:
        return [f"m{i}" for i in range(n)]
    return [f"{m}_{leg}" for leg in "lr" for m in names]


def main(args=None) -> int:
    return run_node(LiveNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
