"""`flexgait graph up --live`: a Foxglove WebSocket client sees the advertised channels, scene and
metric messages stamped in simulated time, and a gait command it sends is accepted by the
planner; malformed or hostile messages are answered with an error and change nothing."""
from __future__ import annotations

import pytest

from flexgait_bringup.live.bridge_node import COMMAND_ID_BASE

from live_helpers import FoxgloveClient, LiveGraph, listening_addresses

pytestmark = pytest.mark.ros

DURATION_S = 30.0          # stopped by Ctrl-C (SIGINT) once the checks are done
TARGET = (112.0, 0.70)          # inside the shipped self-selected library's covered region
CHANNELS = {"/scene": "foxglove.SceneUpdate", "/tf": "foxglove.FrameTransforms"}
JSON_CHANNELS = {"/joint_states", "/foot_wrench/left", "/foot_wrench/right", "/gait/events", "/gait/metrics",
                 "/gait/active", "/gait_command_status", "/clock", "/activations", "/live/answer"}


def test_a_websocket_client_watches_the_walk_in_sim_time_and_steers_it(tmp_path):
    g = LiveGraph(tmp_path, DURATION_S, pace="realtime")     # graph up's default; bounds a fast machine
    c = stalled = None
    try:
        g.wait_serving()
        # a viewer that subscribes to everything and then never reads: it must cost the others nothing
        stalled = FoxgloveClient(g.ws_url)
        stalled.pump(10, until=lambda: set(CHANNELS) | JSON_CHANNELS <= set(stalled.by_topic))
        stalled.subscribe(*CHANNELS, *JSON_CHANNELS)
        assert listening_addresses(g.port) == {"127.0.0.1"}
        assert listening_addresses(g.http_port) == {"127.0.0.1"}
        c = FoxgloveClient(g.ws_url)
        c.pump(10, until=lambda: set(CHANNELS) | JSON_CHANNELS <= set(c.by_topic))
        for topic, schema in CHANNELS.items():
            assert c.by_topic[topic]["schemaName"] == schema and c.by_topic[topic]["encoding"] == "protobuf"
        for topic in JSON_CHANNELS:
            assert c.by_topic[topic]["encoding"] == "json", topic
        assert {"clientPublish", "time"} <= set(c.server_info["capabilities"])
        c.subscribe(*CHANNELS, *JSON_CHANNELS)
        c.pump(30, until=lambda: len(c.received.get("/gait/metrics", [])) >= 3 and len(c.received.get("/scene", [])) >= 10
               and c.received.get("/gait/active"))

        # stamped in simulated time: within the run, not the wall clock's epoch
        scene_t = [t for t, _ in c.received["/scene"]]
        assert len(scene_t) >= 10 and 0 < max(scene_t) < DURATION_S * 1e9 and scene_t == sorted(scene_t)
        assert c.time_ns is not None and c.time_ns < DURATION_S * 1e9
        metrics = c.json_messages("/gait/metrics")
        assert len(metrics) >= 3
        for t, m in metrics:
            assert t == m["header"]["stamp"]["sec"] * 10**9 + m["header"]["stamp"]["nanosec"] < DURATION_S * 1e9
        assert all(len(c.received[t]) for t in ("/tf", "/joint_states", "/activations", "/clock"))
        act = c.json_messages("/activations")[-1][1]["activation"]
        assert len(act) == 22 and all(0.0 <= a <= 1.0 for a in act.values()) and "SOL_l" in act
        active0 = c.json_messages("/gait/active")
        assert active0[-1][1]["command_id"] < COMMAND_ID_BASE

        # malformed and hostile: each answered by the bridge, none reaches the planner
        c.advertise(1)
        c.advertise(2, "/cmd_vel")
        hostile = [(1, b"not json"), (1, b'{"cadence_steps_per_min": NaN, "step_length_m": 0.7}'),
                   (1, b'{"cadence_steps_per_min": 112, "step_length_m": 0.7, "exec": "rm -rf /"}'),
                   (1, b"\x00" * 10_000), (2, b'{"cadence_steps_per_min": 112, "step_length_m": 0.7}'),
                   (77, b'{"cadence_steps_per_min": 112, "step_length_m": 0.7}')]
        for ch, data in hostile:
            c.publish(ch, data)
        answers = lambda: [m for _, m in c.json_messages("/live/answer")]  # noqa: E731
        # the bridge's status messages travel apart from its answers: wait for both
        c.pump(5, until=lambda: len(answers()) >= 6 and any("refused" in s["message"] for s in c.statuses))
        refused = answers()
        assert [a["field"] for a in refused] == ["channel", "message", "message", "exec", "message", "channel"], refused
        assert all(a["source"] == "bridge" and not a["accepted"] and a["reason"] for a in refused)
        assert any("refused" in s["message"] for s in c.statuses)

        # well-formed: the planner judges it, as a command from `flexgait gait set`
        c.publish(1, {"cadence_steps_per_min": 40.0, "step_length_m": 0.7, "request_id": "too-slow"})
        c.publish(1, {"cadence_steps_per_min": TARGET[0], "step_length_m": TARGET[1], "request_id": "ok"})
        by_id = lambda: {a["request_id"]: a for a in answers() if a["source"] == "planner"}  # noqa: E731
        c.pump(10, until=lambda: {"too-slow", "ok"} <= set(by_id()))
        slow, ok = by_id()["too-slow"], by_id()["ok"]
        assert not slow["accepted"] and "cadence_steps_per_min" in slow["field"] and slow["reason"]
        assert ok["accepted"] and ok["applied_at_s"] > 0 and ok["command_id"] >= COMMAND_ID_BASE
        c.pump(5, until=lambda: c.json_messages("/gait/active")[-1][1]["command_id"] == ok["command_id"])
        active = [m for _, m in c.json_messages("/gait/active")]
        assert active[-1]["target_cadence_steps_per_min"] == TARGET[0]
        assert active[-1]["target_step_length_m"] == TARGET[1]
        # nothing the hostile messages or the rejected target did changed the gait in force
        assert [m["command_id"] for m in active if m["command_id"] >= COMMAND_ID_BASE] == [ok["command_id"]]
        statuses = [m for _, m in c.json_messages("/gait_command_status") if m["command_id"] >= COMMAND_ID_BASE]
        assert len(statuses) == 2
        n_scene = len(c.received["/scene"])
        c.pump(2)
        assert len(c.received["/scene"]) >= n_scene + 10      # still 20 a second, beside the stalled viewer
        c.close()
        c = None
        # the graph walked on through all of it: Ctrl-C stops it cleanly, every node exiting 0
        assert g.proc.poll() is None, g.text()[-2000:]
        assert g.stop() == 0 and "exit codes {'supraspinal': 0, 'spinal_cord': 0, 'plant': 0, 'live': 0}" in g.text(), \
            g.text()[-2000:]
    finally:
        for client in (c, stalled):
            if client is not None:
                client.close()
        g.stop()
