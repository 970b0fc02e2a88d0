"""Strides and steps of a recorded run: heel strikes, stride-normalized signals, step measures.

A stride of one leg runs from one of its heel strikes to the next (0-100 % of the gait cycle).
Heel strikes come from /gait/events when the bag has any, else from the contact onsets in
/body_state (a foot already down at the first sample is not a heel strike).
"""
from __future__ import annotations

import math

import numpy as np

from .run import HEEL_STRIKE

CYCLE_POINTS = 101           # samples of a normalized stride: 0, 1, ..., 100 % of the gait cycle
MIN_STRIDE_S = 0.3           # a heel strike this soon after the last one of the same leg is contact
                             # chatter, not a new stride (human strides last 0.8-1.4 s)


def debounce(times, min_interval_s: float = MIN_STRIDE_S) -> np.ndarray:
    """Sorted times without those closer than ``min_interval_s`` to the last one kept."""
    kept: list[float] = []
    for t in sorted(float(x) for x in times):
        if not kept or t - kept[-1] >= min_interval_s:
            kept.append(t)
    return np.array(kept)


def heel_strikes(run) -> list[np.ndarray]:
    """Heel-strike times [s] per leg (left, right), sorted and debounced (MIN_STRIDE_S)."""
    if run.events:
        return [debounce(e["t"] for e in run.events if e["event"] == HEEL_STRIKE and e["leg"] == leg)
                for leg in (0, 1)]
    c = run.body.contact
    t = run.body.t
    out = []
    for leg in (0, 1):
        onset = np.flatnonzero(c[1:, leg] & ~c[:-1, leg]) + 1
        out.append(debounce(t[onset]))
    return out


def strides(strikes: np.ndarray, t_start: float, t_end: float) -> list[tuple[float, float]]:
    """(start, end) of each stride whose both heel strikes lie within the recorded [t_start, t_end]."""
    s = [float(x) for x in strikes if t_start - 1e-9 <= x <= t_end + 1e-9]
    return [(a, b) for a, b in zip(s[:-1], s[1:]) if b > a]


def normalize(t: np.ndarray, y: np.ndarray, spans: list[tuple[float, float]], n: int = CYCLE_POINTS) -> np.ndarray:
    """``y`` (samples at times ``t``, shape (len(t), ...)) resampled over each stride by linear
    interpolation at n evenly spaced points from its start to its end: shape (strides, n, ...)."""
    y = np.asarray(y, dtype=float)
    flat = y.reshape(len(t), -1)
    out = np.empty((len(spans), n, flat.shape[1]))
    for i, (a, b) in enumerate(spans):
        tt = np.linspace(a, b, n)
        for j in range(flat.shape[1]):
            out[i, :, j] = np.interp(tt, t, flat[:, j])
    return out.reshape((len(spans), n) + y.shape[1:])


def mean_sd(cycles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean and sample standard deviation over strides (axis 0); SD is 0 for a single stride."""
    if len(cycles) == 0:
        shape = cycles.shape[1:]
        return np.full(shape, np.nan), np.full(shape, np.nan)
    sd = cycles.std(axis=0, ddof=1) if len(cycles) > 1 else np.zeros(cycles.shape[1:])
    return cycles.mean(axis=0), sd


class Kinematics:
    """Internal joint angles and body points of recorded states, through the run's own model."""

    def __init__(self, params):
        import mujoco

        from flexgait_sim import mjcf
        from flexgait_sim.angles import AngleMap
        from flexgait_common.layout import Layout

        self.model = mjcf.build_model(params)
        self.data = mujoco.MjData(self.model)
        self.layout = Layout.from_params(params)
        self.angles = AngleMap(params)
        self.qadr = np.array([self.model.jnt_qposadr[j] if (j := mujoco.mj_name2id(
            self.model, mujoco.mjtObj.mjOBJ_JOINT, n)) >= 0 else -1 for n in self.layout.joints])
        self.present = self.qadr >= 0
        self._site = {}

    def joint_angles(self, qpos: np.ndarray) -> np.ndarray:
        """Internal angles [rad], (n, n_joints) in layout order; joints the model lacks read NaN."""
        q = np.zeros((len(qpos), len(self.qadr)))
        q[:, self.present] = qpos[:, self.qadr[self.present]]
        phi = self.angles.phi_from_q(q)
        phi[:, ~self.present] = np.nan
        return phi

    def site(self, qpos: np.ndarray, name: str) -> np.ndarray:
        """World position [m] of a site (e.g. ``heel_l``) in one state."""
        import mujoco

        sid = self._site.get(name)
        if sid is None:
            sid = self._site[name] = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, name)
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        return np.array(self.data.site_xpos[sid])


def step_table(run, kin: Kinematics | None = None) -> list[dict]:
    """Per-step measures: /gait/metrics when recorded, else computed from the body state.

    Computed steps (same definitions as flexgait_sim.gait_measures): at each heel strike, step
    length = heel-to-heel distance along the heading (perpendicular to the hip-to-hip line),
    cadence = 60 / time since the previous heel strike of either leg.
    """
    if run.metrics:
        return [dict(m) for m in run.metrics]
    from flexgait_sim.gait_measures import heading_axes

    kin = kin or Kinematics(run.params)
    b = run.body
    events = sorted((float(t), leg) for leg, ts in enumerate(heel_strikes(run)) for t in ts)
    out, prev = [], None
    for i, (t, leg) in enumerate(events):
        k = int(np.clip(np.searchsorted(b.t, t - 1e-9), 0, b.n - 1))
        q = b.qpos[k]
        fwd, _ = heading_axes(kin.site(q, "hip_l"), kin.site(q, "hip_r"))
        sl = abs(float((kin.site(q, "heel_l") - kin.site(q, "heel_r")) @ fwd))
        st = t - prev if prev is not None else math.nan
        out.append({"t": t, "leg": leg, "step_index": i + 1, "step_length_m": sl, "step_time_s": st,
                    "cadence_steps_per_min": 60.0 / st if st > 0 else math.nan, "speed_m_s": math.nan})
        prev = t
    return out
