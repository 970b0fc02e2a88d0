"""Test bags for the render and plot tests: a short in-process run, and synthetic bags.

The recorded topics follow the node graph's contract (docs/VISUALIZATION.md): /body_state at
100 Hz in batches, /gait/events, /gait/metrics, /gait/active, and a manifest with the model's
parameter text.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from flexgait_bringup.recording import BagWriter

BODY_EVERY = 10          # ticks per body-state sample (1 ms ticks: 100 Hz)
BODY_BATCH = 5           # samples per /body_state message
TYPES = {"/body_state": "flexgait_msgs/msg/BodyState", "/gait/events": "flexgait_msgs/msg/GaitEvent",
         "/gait/metrics": "flexgait_msgs/msg/GaitMetrics", "/gait/active": "flexgait_msgs/msg/ActiveGait"}


def _ns(t: float) -> int:
    return int(round(t * 1e9))


def _stamp(msg, t: float) -> None:
    ns = _ns(t)
    msg.header.stamp.sec, msg.header.stamp.nanosec = ns // 1_000_000_000, ns % 1_000_000_000


def model_manifest(params) -> dict:
    """The manifest's model entry, as the walk command writes it."""
    return {"model": {"name": params.name, "path": str(params.path), "digest": params.digest(),
                      "sagittal": params.sagittal, "yaml": Path(params.path).read_text()}}


def body_state_msg(t0: float, period: float, qpos, qvel, act, grf, contact, params, nq: int, nv: int):
    """One batched BodyState from per-sample rows."""
    from flexgait_msgs.msg import BodyState

    from flexgait_common.layout import Layout

    m = BodyState()
    _stamp(m, t0)
    m.header.frame_id = "world"
    m.model_digest = params.digest()
    m.layout_id = Layout.from_params(params).layout_id
    m.sample_period_s = period
    m.n_samples = len(qpos)
    m.nq, m.nv = nq, nv
    m.qpos = np.ravel(qpos).tolist()
    m.qvel = np.ravel(qvel).tolist()
    m.activation = np.ravel(act).tolist()
    m.ground_reaction_n = np.ravel(grf).tolist()
    m.foot_contact = [int(c) for c in np.ravel(contact)]
    return m


def active_msg(t: float, cadence: float, step_length: float, source: str, command_id: int):
    from flexgait_msgs.msg import ActiveGait

    a = ActiveGait()
    _stamp(a, t)
    a.source = source
    a.target_cadence_steps_per_min = cadence
    a.target_step_length_m = step_length
    a.command_id = command_id
    return a


def record_walk(directory, duration_s: float = 2.0, run_id: str = "walk", *, with_model: bool = True,
                switch_at_s: float = 1.0, target=(110.0, 0.75)) -> Path:
    """An in-process run of ``duration_s`` recorded to ``directory/run_id``; returns the bag path.

    Body-state sample t_k (k a multiple of BODY_EVERY, k >= BODY_EVERY) pairs the positions
    saved after tick k-1 (the state at t_k) with the ground reaction and contacts of tick k's
    afferent sample (also of t_k). A fall ends the run and the recording, as in a walk.
    /gait/active: the start-up set ('default', explicit: NaN targets) and, at
    ``switch_at_s``, a made-up library target ``target`` (cadence, step length).
    """
    from flexgait_msgs.msg import GaitEvent, GaitMetrics

    from flexgait_bringup.inprocess import InProcessRunner

    runner = InProcessRunner()
    params = runner.model
    manifest = model_manifest(params) if with_model else {}
    w = BagWriter(directory, run_id=run_id, manifest=manifest)
    for topic, tname in TYPES.items():
        w.add_topic(topic, tname, latched=topic == "/gait/active")
    dt = runner.tick_s
    w.write("/gait/active", 0, active_msg(0.0, math.nan, math.nan, "default", 0))
    state = {"k": -1, "prev": None, "rows": [], "contact": None, "steps": 0, "switched": False}
    nq, nv = runner.plant.model.nq, runner.plant.model.nv

    def on_tick(r, sample):
        state["k"] += 1
        k = state["k"]
        p = r.plant
        al = p.afferent_layout
        c = sample[al.contact] > 0.5
        t = k * dt
        if not state["switched"] and t >= switch_at_s:
            state["switched"] = True
            w.write("/gait/active", _ns(t), active_msg(t, target[0], target[1], "library:test target", 1))
        if state["contact"] is not None:
            for leg in range(2):
                if c[leg] != state["contact"][leg]:
                    e = GaitEvent()
                    _stamp(e, t)
                    e.event = GaitEvent.HEEL_STRIKE if c[leg] else GaitEvent.TOE_OFF
                    e.leg = leg
                    e.step_index = len(r.measures.steps)
                    w.write("/gait/events", _ns(t), e)
        state["contact"] = c.copy()
        if k % BODY_EVERY == 0 and state["prev"] is not None:
            qpos, qvel, act = state["prev"]
            state["rows"].append((t, qpos, qvel, act, p.grf.ravel().copy(), c.astype(np.uint8)))
            if len(state["rows"]) == BODY_BATCH:
                _flush(state, w, params, nq, nv, dt)
        state["prev"] = (p.data.qpos.copy(), p.data.qvel.copy(), p.A.copy()) \
            if (k + 1) % BODY_EVERY == 0 else None
        while state["steps"] < len(r.measures.steps):
            s = r.measures.steps[state["steps"]]
            state["steps"] += 1
            g = GaitMetrics()
            _stamp(g, s.t_s)
            g.step_index, g.leg = s.index, s.leg
            g.step_length_m, g.step_time_s, g.speed_m_s = s.step_length_m, s.step_time_s, s.speed_m_s
            g.cadence_steps_per_min = 60.0 / s.step_time_s if s.step_time_s > 0 else math.nan
            w.write("/gait/metrics", _ns(s.t_s), g)

    runner.run(duration_s, on_tick=on_tick)
    _flush(state, w, params, nq, nv, dt)
    return w.close()


def _flush(state, w, params, nq, nv, dt) -> None:
    rows = state["rows"]
    if not rows:
        return
    cols = list(zip(*rows))
    m = body_state_msg(rows[0][0], BODY_EVERY * dt, *cols[1:], params, nq, nv)
    w.write("/body_state", _ns(rows[0][0]), m)
    state["rows"] = []


def standing_qpos(params, x: float = 0.0) -> np.ndarray:
    """Upright standing with straight legs: every hinge at q = 0 (segments vertical), the trunk
    reference point at hip offset + thigh + shank + ankle height above the floor, so that the
    soles touch it."""
    from flexgait_sim import mjcf

    m = mjcf.build_model(params)
    seg = params.section("segments")
    z = -seg["trunk"]["hip_offset_m"][2] + seg["thigh"]["length_m"] + seg["shank"]["length_m"] \
        + seg["foot"]["ankle_height_m"]
    q = np.zeros(m.nq)
    q[:3] = (x, 0.0, z)
    q[3] = 1.0
    return q


def record_synthetic(directory, run_id: str = "synthetic", *, duration_s: float = 4.0, stride_s: float = 1.0,
                     with_body: bool = True, with_events: bool = True, with_model: bool = True,
                     params=None) -> Path:
    """A bag with a known, simple gait pattern (no simulation), for exact checks.

    The body stands (standing_qpos) while x advances at 1 m/s. The left foot strikes at
    t = 0.1 + i * stride_s, the right half a stride later; each foot is in contact for the first
    60 % of its stride. The left knee's MuJoCo hinge follows q = 0.3 (1 - cos(2 pi phase)) over
    the left stride (phase 0 at each left heel strike; q > 0 flexes the knee: internal angle
    pi - q); activation of muscle i is (i + 1) / 23.
    /gait/metrics at each heel strike: step length 0.5 m, cadence 60 / (stride_s / 2).
    ``params``: the model (default: the installed human_3d); its file goes into the manifest.
    """
    from flexgait_msgs.msg import GaitEvent, GaitMetrics

    from flexgait_sim import mjcf
    from flexgait_sim.params import load_model

    params = params or load_model("human_3d")
    model = mjcf.build_model(params)
    nq, nv = model.nq, model.nv
    knee = model.jnt_qposadr[[model.joint(i).name for i in range(model.njnt)].index("knee_l")]
    w = BagWriter(directory, run_id=run_id, manifest=model_manifest(params) if with_model else {})
    for topic, tname in TYPES.items():
        w.add_topic(topic, tname, latched=topic == "/gait/active")
    w.write("/gait/active", 0, active_msg(0.0, 120.0, 0.5, "library:synthetic", 0))
    period = 0.01
    n = int(round(duration_s / period))
    t = np.arange(n) * period
    first = {0: 0.1, 1: 0.1 + stride_s / 2}

    def phase(leg, tt):
        return ((tt - first[leg]) / stride_s) % 1.0

    def on(leg, tt):
        return tt >= first[leg] and phase(leg, tt) < 0.6

    strikes = sorted((first[leg] + i * stride_s, leg) for leg in (0, 1)
                     for i in range(int(duration_s / stride_s) + 1) if first[leg] + i * stride_s < duration_s)
    if with_events:
        for i, (ts, leg) in enumerate(strikes):
            for kind, te in ((GaitEvent.HEEL_STRIKE, ts), (GaitEvent.TOE_OFF, ts + 0.6 * stride_s)):
                if te < duration_s:
                    e = GaitEvent()
                    _stamp(e, te)
                    e.event, e.leg, e.step_index = kind, leg, i + 1
                    w.write("/gait/events", _ns(te), e)
            g = GaitMetrics()
            _stamp(g, ts)
            g.step_index, g.leg, g.step_length_m = i + 1, leg, 0.5
            g.step_time_s = stride_s / 2
            g.cadence_steps_per_min = 60.0 / (stride_s / 2)
            w.write("/gait/metrics", _ns(ts), g)
    if with_body:
        for i0 in range(0, n, BODY_BATCH):
            rows = []
            for k in range(i0, min(n, i0 + BODY_BATCH)):
                tk = t[k]
                q = standing_qpos(params, x=tk)
                q[knee] = 0.3 * (1 - math.cos(2 * math.pi * phase(0, tk))) if tk >= first[0] else 0.0
                c = np.array([on(0, tk), on(1, tk)], dtype=np.uint8)
                grf = np.array([0.0, 0.0, 400.0 * c[0], 0.0, 0.0, 400.0 * c[1]])
                rows.append((q, np.zeros(nv), (np.arange(22) + 1) / 23.0, grf, c))
            cols = list(zip(*rows))
            w.write("/body_state", _ns(t[i0]), body_state_msg(t[i0], period, *cols, params, nq, nv))
    return w.close()
