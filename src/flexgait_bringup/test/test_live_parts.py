"""The live bridge's ROS-free parts: a client's command, the gate in front of the planner, the
scene, the JSON conversion and the page server."""
from __future__ import annotations

import json
import math
import urllib.error
import urllib.request

import numpy as np
import pytest
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from flexgait_bringup.live import commands, convert, scene
from flexgait_bringup.live.bridge_node import COMMAND_TOPIC, MAX_COMMANDS_PER_S, ClientGate
from flexgait_bringup.live.page import PageServer, page_config
from flexgait_msgs.msg import ActiveGait
from flexgait_supraspinal.gait_commands import MODE_PARAMETERS, MODE_TARGET, GaitRequest


# ---------------------------------------------------------------- commands
def test_a_target_becomes_the_gait_command_gait_set_would_send():
    cmd = commands.parse(b'{"cadence_steps_per_min": 112, "step_length_m": 0.7, "request_id": "p-1"}')
    m = commands.to_request(cmd, 3_000_000_007, "live:client1").to_msg()
    req = GaitRequest.from_msg(m)          # what the planner reads
    assert (req.mode, req.cadence_steps_per_min, req.step_length_m) == (MODE_TARGET, 112.0, 0.7)
    assert (req.command_id, req.apply_at_s, req.allow_extrapolation) == (3_000_000_007, 0.0, False)
    assert cmd.request_id == "p-1"


def test_an_explicit_set_becomes_mode_parameters():
    cmd = commands.parse(json.dumps({"parameters": {"swing_duration_s": 0.55}, "apply_at_s": 3}).encode())
    m = commands.to_request(cmd, 1, "t").to_msg()
    assert m.mode == MODE_PARAMETERS and m.parameters.swing_duration_s == 0.55 and m.apply_at_s == 3.0


@pytest.mark.parametrize("data, field", [
    (b"not json", "message"),
    (b'{"cadence_steps_per_min": NaN, "step_length_m": 0.7}', "message"),
    (b'{"cadence_steps_per_min": Infinity, "step_length_m": 0.7}', "message"),
    (b'{"cadence_steps_per_min": 1e999, "step_length_m": 0.7}', "cadence_steps_per_min"),
    (b'[112, 0.7]', "message"),
    (b'"112"', "message"),
    (b'\xff\xfe{}', "message"),
    (b'{"cadence_steps_per_min": "112", "step_length_m": 0.7}', "cadence_steps_per_min"),
    (b'{"cadence_steps_per_min": true, "step_length_m": 0.7}', "cadence_steps_per_min"),
    (b'{"cadence_steps_per_min": 112}', "step_length_m"),
    (b'{"cadence_steps_per_min": 112, "step_length_m": 0.7, "rm -rf": 1}', "rm -rf"),
    (b'{"cadence_steps_per_min": 112, "step_length_m": 0.7, "allow_extrapolation": 1}', "allow_extrapolation"),
    (b'{"cadence_steps_per_min": 112, "step_length_m": 0.7, "request_id": {"a": 1}}', "request_id"),
    (('{"cadence_steps_per_min": 112, "step_length_m": 0.7, "request_id": "%s"}' % ("x" * 65)).encode(), "request_id"),
    (b'{"parameters": {"no_such": 1}}', "no_such"),
    (b'{"parameters": [1, 2]}', "parameters"),
    (b'{"parameters": {}, "step_length_m": 0.7}', "parameters"),
    (b'[' * 100_000, "message"),
    (b'{"a": "' + b"x" * commands.MAX_BYTES + b'"}', "message"),
])
def test_a_malformed_message_is_refused_naming_the_field(data, field):
    with pytest.raises(commands.ClientCommandError) as exc:
        commands.parse(data)
    assert exc.value.field == field and exc.value.reason


# ---------------------------------------------------------------- the gate
def _gate():
    answers, t = [], [0.0]
    gate = ClientGate(answers.append, now=lambda: t[0])
    return gate, answers, t


def _pending(gate):
    out = []
    while not gate.pending.empty():
        out.append(gate.pending.get())
    return out


def test_the_gate_takes_commands_only_on_an_advertised_json_command_channel():
    gate, answers, _ = _gate()
    good = b'{"cadence_steps_per_min": 112, "step_length_m": 0.7}'
    gate.message(1, 5, good)                             # never advertised
    gate.advertise(1, 6, "/cmd_vel", "json")            # another topic
    gate.message(1, 6, good)
    gate.advertise(1, 7, COMMAND_TOPIC, "cdr")          # another encoding
    assert _pending(gate) == [] and [a["field"] for a in answers] == ["channel"] * 4
    gate.advertise(1, 8, COMMAND_TOPIC, "json")
    gate.message(2, 8, good)                             # another client's channel id
    gate.message(1, 8, good)
    got = _pending(gate)
    assert [c for c, _ in got] == [1] and got[0][1].cadence_steps_per_min == 112.0
    gate.unadvertise(1, 8)
    gate.message(1, 8, good)
    assert _pending(gate) == [] and all(not a["accepted"] and a["source"] == "bridge" for a in answers)


def test_a_flood_is_cut_at_the_rate_limit_and_recovers():
    gate, answers, t = _gate()
    gate.advertise(1, 1, COMMAND_TOPIC, "json")
    for i in range(3 * MAX_COMMANDS_PER_S):
        gate.message(1, 1, json.dumps({"cadence_steps_per_min": 100 + i, "step_length_m": 0.7, "request_id": i}).encode())
    assert len(_pending(gate)) == MAX_COMMANDS_PER_S
    assert len(answers) == 2 * MAX_COMMANDS_PER_S and answers[0]["request_id"] == MAX_COMMANDS_PER_S
    t[0] = 1.5
    gate.message(1, 1, b'{"cadence_steps_per_min": 110, "step_length_m": 0.7}')
    assert len(_pending(gate)) == 1


# ---------------------------------------------------------------- scene
def _rotate(q, v):
    x, y, z, w = q
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    return r @ np.asarray(v, float)


@pytest.mark.parametrize("v", [(0, 0, 1), (1, 0, 0), (-1, 0, 0), (0.1, -0.2, 0.9), (0, 1, 0)])
def test_an_arrow_points_along_its_force(v):
    got = _rotate(scene.rotation_x_to(v), (1, 0, 0))
    assert np.allclose(got, np.asarray(v, float) / np.linalg.norm(v), atol=1e-9)


def _markers(stamp_ns=2_500_000_000):
    arr = MarkerArray()
    for ns, typ, pts in (("segments", Marker.LINE_LIST, [(0, 0, 1), (0, 0, 0.5)]),
                         ("muscles", Marker.LINE_LIST, [(0, 0, 0.9), (0, 0, 0.4)]),
                         ("feet", Marker.SPHERE_LIST, [(0, 0.1, 0), (0.2, 0.1, 0), (0.5, -0.1, 0), (0.7, -0.1, 0)])):
        m = Marker(ns=ns, type=typ)
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
        m.scale.x = 0.02
        m.points = [Point(x=float(a), y=float(b), z=float(c)) for a, b, c in pts]
        if ns == "muscles":
            m.colors = [ColorRGBA(r=0.8, g=0.2, b=0.2, a=0.9)] * 2
        arr.markers.append(m)
    return arr


def test_one_arrow_per_loaded_foot_at_that_foot_as_long_as_its_force():
    got = scene.arrows(_markers(), [(0.0, 0.0, 700.0), (0.0, 0.0, 1.0)])
    assert len(got) == 1                     # the right foot carries 1 N: unloaded
    at, q, length = got[0]
    assert at == pytest.approx((0.1, 0.1, 0.0)) and length == pytest.approx(0.7)
    assert np.allclose(_rotate(q, (1, 0, 0)), (0, 0, 1))
    assert scene.arrows(_markers(), [(float("nan"), 0.0, 0.0), (0.0, 0.0, 0.0)]) == []


def test_the_scene_update_encodes():
    up = scene.scene_update(_markers(), [(0.0, 0.0, 700.0), (0.0, 0.0, 1.0)], 2_500_000_000)
    assert len(up.encode()) > 150 and len(scene.scene_update(MarkerArray()).encode()) < len(up.encode())


def test_the_trunk_frame_is_the_free_joint():
    pos, q = scene.trunk_pose([1.0, 2.0, 1.3, 0.9, 0.1, 0.2, 0.3])
    assert pos == (1.0, 2.0, 1.3) and q == (0.1, 0.2, 0.3, 0.9)
    assert len(scene.trunk_transform([1.0, 2.0, 1.3, 1.0, 0.0, 0.0, 0.0], 10).encode()) > 20


def test_json_has_no_nan():
    m = ActiveGait(target_cadence_steps_per_min=float("nan"), neighbour_rows=[1, 2])
    d = convert.to_dict(m)
    text = json.dumps(d, allow_nan=False)
    assert d["target_cadence_steps_per_min"] is None and d["neighbour_rows"] == [1, 2]
    assert "parameters" in json.loads(text) and convert.json_schema(ActiveGait)["type"] == "object"


# ---------------------------------------------------------------- page
def test_the_page_server_serves_three_paths_on_loopback_only():
    cfg = page_config(None, 8765)
    assert len(cfg["basis"]) == 98 and len(cfg["covered"]) >= 3 and len(cfg["human_region"]) == 6
    srv = PageServer("127.0.0.1", 0, cfg)
    try:
        assert srv.httpd.server_address[0] == "127.0.0.1"
        page = urllib.request.urlopen(srv.url, timeout=5).read().decode()
        assert "<canvas" in page and "/gait_command" in page
        got = json.loads(urllib.request.urlopen(srv.url + "config.json", timeout=5).read())
        assert got["ws_port"] == 8765 and got["basis"] == [list(map(float, p)) for p in cfg["basis"]]
        assert "configById" in json.loads(urllib.request.urlopen(srv.url + "layout.json", timeout=5).read())
        for path, code in (("../../etc/passwd", 404), ("picker.html", 404), ("live", 404)):
            with pytest.raises(urllib.error.HTTPError) as exc:
                urllib.request.urlopen(srv.url + path, timeout=5)
            assert exc.value.code == code
        with pytest.raises(urllib.error.HTTPError) as exc:
            urllib.request.urlopen(urllib.request.Request(srv.url, data=b"x", method="POST"), timeout=5)
        assert exc.value.code == 405
    finally:
        srv.stop()
    assert math.isfinite(cfg["covered"][0][0])
