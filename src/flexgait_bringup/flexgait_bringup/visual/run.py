"""A recorded run as arrays: the body-state timeline, gait events and metrics, the gait commands
in force, and the model the run was simulated with (from the bag's own manifest).

Only the topics these figures and videos need are read (/body_state, /gait/events,
/gait/metrics, /gait/active); /afferent (1 kHz) is never decoded.
"""
from __future__ import annotations

import math
import tempfile
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..recording import BagError, BagReader
from .errors import VisualError, VisualWarning

BODY_STATE = "/body_state"
EVENTS = "/gait/events"
METRICS = "/gait/metrics"
ACTIVE = "/gait/active"
TOPICS = (BODY_STATE, EVENTS, METRICS, ACTIVE)
HEEL_STRIKE, TOE_OFF = 0, 1   # GaitEvent constants
LEG_NAMES = ("left", "right")


@dataclass
class BodyTimeline:
    """The plant's mechanical state per sample, sorted by time (arrays of n samples)."""

    t: np.ndarray            # (n,) simulated time [s]
    qpos: np.ndarray         # (n, nq)
    qvel: np.ndarray         # (n, nv)
    activation: np.ndarray   # (n, n_muscles)
    grf: np.ndarray          # (n, 6) left xyz, right xyz [N]
    contact: np.ndarray      # (n, 2) bool, left, right
    sample_period_s: float
    layout_id: str
    model_digest: str

    @property
    def n(self) -> int:
        return len(self.t)

    @property
    def t_end(self) -> float:
        """End of the recorded interval: the last sample's time plus one sample period [s]."""
        return float(self.t[-1] + self.sample_period_s)


@dataclass
class Run:
    """What one bag holds for rendering and plotting."""

    path: Path
    run_id: str
    manifest: dict
    params: object                 # flexgait_sim.params.ModelParams the run was simulated with
    body: BodyTimeline
    events: list = field(default_factory=list)    # dicts: t, event, leg, step_index
    metrics: list = field(default_factory=list)   # dicts: t, leg, step_length_m, cadence_steps_per_min, ...
    active: list = field(default_factory=list)    # dicts: t, source, target_cadence, target_step_length, command_id
    warnings: list = field(default_factory=list)

    def command_at(self, t: float) -> dict | None:
        """The /gait/active entry in force at time t (the last one stamped at or before t)."""
        return _last_stamped(self.active, t)

    def last_metrics_at(self, t: float) -> dict | None:
        """The last /gait/metrics entry stamped at or before t."""
        return _last_stamped(self.metrics, t)


def _last_stamped(entries: list, t: float) -> dict | None:
    """The last of time-ordered entries (dicts with "t") stamped at or before t, or None."""
    cur = None
    for e in entries:
        if e["t"] > t + 1e-9:
            break
        cur = e
    return cur


def _stamp_s(header) -> float:
    return int(header.stamp.sec) + int(header.stamp.nanosec) * 1e-9


def _warn(run_warnings: list, text: str) -> None:
    run_warnings.append(text)
    warnings.warn(text, VisualWarning, stacklevel=3)


def default_run_id(path: Path, manifest: dict) -> str:
    """The run id of the manifest, else the bag directory's (or .mcap file's) name."""
    rid = manifest.get("run_id")
    if rid:
        return str(rid)
    return path.stem.removesuffix("_0") if path.is_file() else path.name


def model_from_manifest(manifest: dict, nq: int | None, digest: str, run_warnings: list, where: str):
    """The ModelParams the run was simulated with, generated from the manifest's parameter text.

    Sagittal or 3D is decided by the digest recorded with the body state (ModelParams.digest
    covers the sagittal flag), else by the generalized-coordinate count of the recorded qpos.
    """
    from flexgait_sim import mjcf
    from flexgait_sim.params import ModelFileError, load_model

    entry = manifest.get("model") if isinstance(manifest.get("model"), dict) else {}
    text = entry.get("yaml")
    if not isinstance(text, str) or not text.strip():
        _warn(run_warnings, f"{where}: manifest.json has no model parameter text (model.yaml); rendering with "
              "the installed default model 'human_3d', which may differ from the one the run used")
        sources = [("human_3d", None)]
    else:
        sources = [(None, text)]
    overrides = entry.get("overrides") or None
    candidates = []
    for name, body in sources:
        for sagittal in (bool(entry.get("sagittal", False)), not bool(entry.get("sagittal", False))):
            try:
                if body is None:
                    p = load_model(name, sagittal=sagittal, overrides=overrides)
                else:
                    with tempfile.TemporaryDirectory(prefix="flexgait_model_") as tmp:
                        f = Path(tmp) / (str(entry.get("name") or "model") + ".yaml")
                        f.write_text(body, encoding="utf-8")
                        p = load_model(f, sagittal=sagittal, overrides=overrides)
            except ModelFileError as exc:
                raise VisualError(f"{where}: the model parameter file recorded in manifest.json does not "
                                  f"load: {exc}") from None
            candidates.append(p)
    wanted = {d for d in (digest, entry.get("digest")) if d}
    for p in candidates:
        if p.digest() in wanted:
            return p
    for p in candidates:
        if nq is None or mjcf.build_model(p).nq == nq:
            if wanted:
                _warn(run_warnings, f"{where}: the model digest {p.digest()} of the recorded parameter text "
                      f"differs from the recorded digest ({', '.join(sorted(wanted))}); rendering with the "
                      "recorded text anyway")
            return p
    raise VisualError(f"{where}: the recorded body state has nq = {nq} generalized positions, but the model "
                      f"recorded in manifest.json has {mjcf.build_model(candidates[0]).nq} (3D) or "
                      f"{mjcf.build_model(candidates[1]).nq} (sagittal); the bag and its model do not match")


def _body_timeline(msgs: list, where: str) -> BodyTimeline:
    ts, qp, qv, act, grf, con = [], [], [], [], [], []
    nq = nv = None
    layout_id = digest = ""
    period = None
    for log_ns, m in msgs:
        n = int(m.n_samples)
        if n == 0:
            continue
        if nq is None:
            nq, nv, layout_id, digest = int(m.nq), int(m.nv), m.layout_id, m.model_digest
            period = float(m.sample_period_s)
        if (int(m.nq), int(m.nv)) != (nq, nv):
            raise VisualError(f"{where}: /body_state changes its size from nq={nq}, nv={nv} to nq={m.nq}, "
                              f"nv={m.nv} at {log_ns / 1e9:.3f} s; one bag must hold one model")
        dt = float(m.sample_period_s) if m.sample_period_s > 0 else (period or 0.01)
        t0 = _stamp_s(m.header)
        q = np.asarray(m.qpos, dtype=float)
        v = np.asarray(m.qvel, dtype=float)
        a = np.asarray(m.activation, dtype=float)
        g = np.asarray(m.ground_reaction_n, dtype=float)
        c = np.frombuffer(bytes(m.foot_contact), dtype=np.uint8) if len(m.foot_contact) else np.zeros(0, np.uint8)
        if q.size != n * nq:
            raise VisualError(f"{where}: a /body_state message at {t0:.3f} s holds {q.size} qpos values for "
                              f"{n} samples of nq = {nq} (expected {n * nq})")
        ts.append(t0 + dt * np.arange(n))
        qp.append(q.reshape(n, nq))
        qv.append(v.reshape(n, nv) if v.size == n * nv else np.full((n, nv), np.nan))
        act.append(a.reshape(n, -1) if a.size and a.size % n == 0 else np.zeros((n, 0)))
        grf.append(g.reshape(n, 6) if g.size == n * 6 else np.zeros((n, 6)))
        con.append(c.reshape(n, 2).astype(bool) if c.size == n * 2 else np.zeros((n, 2), bool))
    if not ts:
        raise VisualError(f"{where}: /body_state holds no samples (n_samples = 0 in every message)")
    widths = {a.shape[1] for a in act}
    if len(widths) > 1:
        raise VisualError(f"{where}: /body_state activation widths vary ({sorted(widths)}) between messages")
    t = np.concatenate(ts)
    order = np.argsort(t, kind="stable")
    t = t[order]
    keep = np.concatenate([[True], np.diff(t) > 1e-9])   # a sample recorded twice counts once
    idx = order[keep]
    t = t[keep]
    if period is None or period <= 0:
        period = float(np.median(np.diff(t))) if len(t) > 1 else 0.01
    cat = lambda arrs: np.concatenate(arrs)[idx]  # noqa: E731
    return BodyTimeline(t=t, qpos=cat(qp), qvel=cat(qv), activation=cat(act), grf=cat(grf), contact=cat(con),
                        sample_period_s=period, layout_id=layout_id, model_digest=digest)


def _nan(x) -> float:
    x = float(x)
    return x if math.isfinite(x) else float("nan")


def load_run(bag) -> Run:
    """Read a bag (directory or .mcap) into a :class:`Run`; a bag without /body_state is refused."""
    path = Path(bag)
    where = str(path)
    try:
        reader = BagReader(path)
    except BagError as exc:
        raise VisualError(str(exc)) from None
    with reader:
        topics = reader.topics()
        if BODY_STATE not in topics or topics[BODY_STATE].count == 0:
            have = ", ".join(sorted(topics)) or "no topics"
            raise VisualError(f"{where}: the bag has no {BODY_STATE} messages (flexgait_msgs/msg/BodyState), "
                              f"which rendering and plotting replay; it holds {have}. Record the run with "
                              f"{BODY_STATE} (every flexgait walk records it)")
        manifest = reader.manifest
        body_msgs, events, metrics, active = [], [], [], []
        try:
            for topic, log_ns, m in reader.messages(topics=[t for t in TOPICS if t in topics]):
                if topic == BODY_STATE:
                    body_msgs.append((log_ns, m))
                elif topic == EVENTS:
                    events.append({"t": _stamp_s(m.header), "event": int(m.event), "leg": int(m.leg),
                                   "step_index": int(m.step_index)})
                elif topic == METRICS:
                    metrics.append({"t": _stamp_s(m.header), "leg": int(m.leg), "step_index": int(m.step_index),
                                    "step_length_m": _nan(m.step_length_m), "step_time_s": _nan(m.step_time_s),
                                    "cadence_steps_per_min": _nan(m.cadence_steps_per_min),
                                    "speed_m_s": _nan(m.speed_m_s), "distance_m": _nan(m.distance_m)})
                elif topic == ACTIVE:
                    active.append({"t": _stamp_s(m.header), "source": str(m.source),
                                   "target_cadence_steps_per_min": _nan(m.target_cadence_steps_per_min),
                                   "target_step_length_m": _nan(m.target_step_length_m),
                                   "command_id": int(m.command_id)})
        except BagError as exc:
            raise VisualError(str(exc)) from None
    body = _body_timeline(body_msgs, where)
    run_warnings: list[str] = []
    params = model_from_manifest(manifest, body.qpos.shape[1], body.model_digest, run_warnings, where)
    from flexgait_common.layout import Layout
    layout = Layout.from_params(params)
    if body.activation.shape[1] not in (0, layout.n_muscles):
        raise VisualError(f"{where}: /body_state carries {body.activation.shape[1]} activations per sample, the "
                          f"model has {layout.n_muscles} muscles")
    if body.layout_id and body.layout_id != layout.layout_id:
        raise VisualError(f"{where}: /body_state layout_id {body.layout_id!r} is not the recorded model's "
                          f"{layout.layout_id!r}; the muscle order differs, so activations cannot be shown")
    for lst in (events, metrics, active):
        lst.sort(key=lambda d: d["t"])
    return Run(path=path, run_id=default_run_id(path, manifest), manifest=manifest, params=params, body=body,
               events=events, metrics=metrics, active=active, warnings=run_warnings)
