"""Gait measures: step detection, step length, cadence, speed and steadiness (MODEL_REFERENCE 6.1-6.2).

One module, used by the optimizer's evaluation, the node graph's metrics and the experiments.
Fed once per control tick with ground-truth body points and the foot-contact flags (these are
laboratory measurements of the plant, not signals of the nervous system).

Original-model measures ("CMA Data" in the Simulink model):
  * step length: |x_heel,L - x_heel,R| along the heading, held at each onset of double support;
  * mean step length and mean speed: moving averages over the last 10 s (1001 samples every
    10 ms, the current included) of the held step length and of the forward trunk velocity,
    pre-filled with 1.0 m and 1.2 m/s;
  * cadence = 60 * mean speed / mean step length [steps/min];
  * a steadiness measure d_steady from body-point snapshots one stride apart (section 6.2).
Per-step records (for tables and GaitMetrics) come from the heel strikes (contact onsets).

Contact chatter: MuJoCo's soft contacts let a landing foot bounce for a few milliseconds, and a
foot rolling over its ball can lose and regain contact. The original's smooth Simscape contact
hardly does, so its measures use the raw flags. Here a foot counts as off the ground only after
its raw flag has been 0 for ``DEBOUNCE_S`` (30 ms, a tenth of the shortest swing); shorter gaps are
merged into the stance. Every measure (strikes, double support, the step counter, steadiness)
uses these debounced contacts; the model itself (the planner's state machine) uses the raw ones.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from flexgait_common.atomics import padded_zeros
from flexgait_common.compiled import kernel

SAMPLE_PERIOD_S = 0.01
WINDOW_SAMPLES = 1001             # 10 s at 10 ms, the current sample included
PREFILL_STEP_LENGTH_M = 1.0
PREFILL_SPEED_M_S = 1.2
STEADY_POINTS = ("ball_r", "ankle_r", "hip_r", "trunk_ref", "hip_l", "ball_l", "ankle_l")
DEBOUNCE_S = 0.03


def _dot3(a, b) -> float:
    """a . b of two 3-vectors, summed in index order: numpy's ``@`` calls BLAS, whose kernel
    (picked by CPU) sums in another order on another machine, and the measures must not depend on it."""
    return float(a[0]) * float(b[0]) + float(a[1]) * float(b[1]) + float(a[2]) * float(b[2])


def heading_axes(hip_l, hip_r):
    """Forward and left unit vectors of the heading frame from the hip positions (world z up)."""
    dx = float(hip_r[0] - hip_l[0])
    dy = float(hip_r[1] - hip_l[1])
    n = math.hypot(dx, dy) or 1.0
    r0, r1 = dx / n, dy / n                      # right (horizontal)
    return np.array((-r1, r0, 0.0)), np.array((-r0, -r1, -0.0))   # forward = up x right, left


# the debounce state of quiet_tick (GaitMeasures.tick_state): int slots MI, float slots MF
MI_TICK, MI_PREV_L, MI_PREV_R, MI_PREV_DOUBLE, MI_X0_UNSET, MI_ROWS, MI_EVERY = range(7)
MF_LAST_ON_L, MF_LAST_ON_R = range(2)


@kernel(inline="always")
def quiet_tick(t, raw_l, raw_r, MI, MF, sd, points, rows):
    """GaitMeasures.update at time ``t`` with the raw contact flags, compiled, for the ticks on which
    it looks at nothing but the debounce: True if this was one (the last-contact times and the tick
    count moved, and on a 10 ms sample the body's hip_l, hip_r, trunk_ref and trunk velocity, at
    sensordata ``sd[points[p]:][:3]``, went into row MI[MI_ROWS] of ``rows`` for quiet_samples);
    False, with nothing changed, if update() must run whole (a contact change, the onset of double
    support, the first tick, or ``rows`` full)."""
    if raw_l:
        on_l = True
    else:
        on_l = t - MF[MF_LAST_ON_L] < DEBOUNCE_S - 1e-9
    if raw_r:
        on_r = True
    else:
        on_r = t - MF[MF_LAST_ON_R] < DEBOUNCE_S - 1e-9
    prev_l = MI[MI_PREV_L] != 0
    prev_r = MI[MI_PREV_R] != 0
    double = on_l and on_r
    if on_l != prev_l or on_r != prev_r or (double and MI[MI_PREV_DOUBLE] == 0) or MI[MI_X0_UNSET] != 0:
        return False
    if MI[MI_TICK] % MI[MI_EVERY] == 0:
        n = MI[MI_ROWS]
        if n == rows.shape[0]:
            return False
        for p in range(4):
            for q in range(3):
                rows[n, 3 * p + q] = sd[points[p] + q]
        MI[MI_ROWS] = n + 1
    if raw_l:
        MF[MF_LAST_ON_L] = t
    if raw_r:
        MF[MF_LAST_ON_R] = t
    MI[MI_TICK] += 1
    return True


@dataclass
class StepRecord:
    t_s: float
    leg: int                      # 0 left, 1 right: the leg that struck
    index: int
    step_length_m: float          # heel-to-heel along the heading at this heel strike
    step_time_s: float            # since the previous heel strike (of the other leg)
    speed_m_s: float              # mean forward trunk speed since the previous heel strike
    x_m: float                    # trunk forward position at the strike


@dataclass
class GaitMeasures:
    """Accumulates the measures tick by tick (call :meth:`update` every control tick)."""

    tick_s: float = 0.001
    prefill: bool = True
    steps: list = field(default_factory=list)
    # seconds of the 10 ms trunk trajectory kept for windows and the travel direction; None keeps
    # the whole run (runs of bounded length). A node that runs for hours keeps a bounded history:
    # 100 samples a second would otherwise grow its memory by about 50 MB per simulated hour.
    history_s: float | None = None

    def __post_init__(self):
        fill_s = PREFILL_STEP_LENGTH_M if self.prefill else float("nan")
        fill_v = PREFILL_SPEED_M_S if self.prefill else float("nan")
        self._sl = deque([fill_s] * WINDOW_SAMPLES, maxlen=WINDOW_SAMPLES)
        self._v = deque([fill_v] * WINDOW_SAMPLES, maxlen=WINDOW_SAMPLES)
        self._every = max(1, int(round(SAMPLE_PERIOD_S / self.tick_s)))
        self._tick = 0
        self._held_sl = 0.0
        self._prev_contact = (True, True)
        self._prev_double = True
        self._last_raw_on = [0.0, 0.0]          # last time each foot's raw contact flag was 1
        self.events: list[tuple[float, int, str]] = []   # (t, leg, "strike" | "off")
        self._last_strike_t = None
        self._last_strike_x = None
        self._n_l = 0
        self._n_r = 0
        self._snap_parity = None
        self._snap_odd = None
        self._snap_even = None
        self.ss_dist: list[float] = []
        self.ss_dist_logged: list[tuple[float, list[float]]] = []
        self.x0 = None
        self.x = 0.0
        self.t = 0.0
        self._xy: list[tuple[float, float]] = []     # trunk (x, y) every SAMPLE_PERIOD_S
        self._vh: list[float] = []                   # trunk velocity . heading, every SAMPLE_PERIOD_S
        self._slh: list[float] = []                  # the held step length, every SAMPLE_PERIOD_S
        self._t_first_sample = None                  # the time of the first sample ever taken
        self._dropped = 0                            # samples dropped from the front of _xy and _vh
        if self.history_s is not None and not (math.isfinite(self.history_s) and self.history_s > 0):
            raise ValueError(f"GaitMeasures: history_s must be a positive number of seconds or None, got {self.history_s!r}")
        self._keep = None if self.history_s is None else max(1, int(round(self.history_s / SAMPLE_PERIOD_S)))
        self.recontacts: list[tuple[float, int]] = []  # (t, leg): a strike of the foot that struck last
        # quiet_tick's state (load_tick_state, store_tick_state), apart from other arrays' cache lines
        self._tick_I, self._tick_F = padded_zeros(7, np.int64), padded_zeros(2)
        self._tick_I[MI_EVERY] = self._every

    @property
    def n_steps(self) -> int:
        return self._n_l + self._n_r

    def update(self, t_s: float, contact_l: bool, contact_r: bool, body) -> None:
        """One control tick. ``body`` gives the ground truth on demand (read only at gait events
        and every 10 ms, so a tick without either costs next to nothing): ``body.body_points()``
        maps point names (heel_l, heel_r, hip_l, hip_r, ankle_*, ball_*, trunk_ref) to world
        positions [m], ``body.trunk_velocity()`` is the trunk velocity [m/s]."""
        self.t = t_s
        if self._t_first_sample is None:
            self._t_first_sample = t_s
        # debounced contact per foot, written out for both legs: this runs every tick, and a loop
        # over the legs with its lists cost the in-process runner about 1 us a tick
        last_on = self._last_raw_on
        if contact_l:
            last_on[0] = t_s
            contact_l = True
        else:
            contact_l = t_s - last_on[0] < DEBOUNCE_S - 1e-9
        if contact_r:
            last_on[1] = t_s
            contact_r = True
        else:
            contact_r = t_s - last_on[1] < DEBOUNCE_S - 1e-9
        prev_l, prev_r = self._prev_contact
        # a lift-off is known DEBOUNCE_S late; it happened when the raw flag dropped
        if contact_l != prev_l:
            self.events.append((t_s if contact_l else last_on[0] + self.tick_s, 0, "strike" if contact_l else "off"))
        if contact_r != prev_r:
            self.events.append((t_s if contact_r else last_on[1] + self.tick_s, 1, "strike" if contact_r else "off"))
        double = contact_l and contact_r
        strike_l = contact_l and not prev_l
        strike_r = contact_r and not prev_r
        sample = self._tick % self._every == 0
        onset = double and not self._prev_double
        self._prev_double = double
        self._prev_contact = (contact_l, contact_r)
        self._tick += 1
        if not (sample or onset or strike_l or strike_r or self.x0 is None):
            return
        points = body.body_points()
        fwd, _ = heading_axes(points["hip_l"], points["hip_r"])
        trunk = points["trunk_ref"]
        if self.x0 is None:
            self.x0 = float(trunk[0])
        self.x = float(trunk[0])
        if onset:
            self._held_sl = abs(_dot3(np.asarray(points["heel_l"]) - np.asarray(points["heel_r"]), fwd))
        if strike_l:
            self._heel_strike(t_s, 0, points, fwd)
        if strike_r:
            self._heel_strike(t_s, 1, points, fwd)
        if sample:
            self._take_sample(trunk, np.asarray(body.trunk_velocity()), fwd)

    def _take_sample(self, trunk, velocity, fwd) -> None:
        # the 10 ms sample of the moving averages and of the trajectory
        self._sl.append(self._held_sl)
        vh = _dot3(velocity, fwd)
        self._v.append(vh)
        self._vh.append(vh)
        self._slh.append(self._held_sl)
        self._xy.append((float(trunk[0]), float(trunk[1])))
        if self._keep is not None and len(self._vh) >= 2 * self._keep:
            self._drop_old()

    def _drop_old(self) -> None:
        # in place (quiet_samples holds references) and in halves, so a sample costs O(1)
        n = len(self._vh) - self._keep
        del self._vh[:n]
        del self._slh[:n]
        del self._xy[:n]
        self._dropped += n

    def quiet_samples(self, rows) -> None:
        """The 10 ms samples of ticks on which nothing else happened (no contact change, strike or
        onset; the fused loop's, fused_loop.py), in order: each row holds hip_l, hip_r, trunk_ref
        [m] and the trunk velocity [m/s], as ``update`` would have read them from the body."""
        # heading_axes and _take_sample written out on Python floats (5 us a row through them, 0.5 us
        # a tick of the in-process loop): the same operations in the same order, so the same bits
        held = self._held_sl
        hypot = math.hypot
        sl, v, vhs, slh, xy = self._sl, self._v, self._vh, self._slh, self._xy
        x = self.x
        for hlx, hly, _, hrx, hry, _, x, y, _, v0, v1, v2 in np.asarray(rows, dtype=float).tolist():
            dx = hrx - hlx
            dy = hry - hly
            n = hypot(dx, dy) or 1.0
            r0, r1 = dx / n, dy / n
            vh = v0 * -r1 + v1 * r0 + v2 * 0.0        # _dot3(velocity, forward = (-r1, r0, 0))
            sl.append(held)
            v.append(vh)
            vhs.append(vh)
            slh.append(held)
            xy.append((x, y))
        self.x = x
        if self._keep is not None and len(self._vh) >= 2 * self._keep:
            self._drop_old()

    @property
    def tick_state(self) -> tuple[np.ndarray, np.ndarray]:
        """quiet_tick's int and float state (MI_*, MF_*), valid between load_tick_state and store_tick_state."""
        return self._tick_I, self._tick_F

    def load_tick_state(self) -> None:
        """Before quiet_tick runs: the debounce state into tick_state, no rows taken yet."""
        I, F = self._tick_I, self._tick_F
        I[MI_TICK] = self._tick
        I[MI_PREV_L], I[MI_PREV_R] = int(self._prev_contact[0]), int(self._prev_contact[1])
        I[MI_PREV_DOUBLE], I[MI_X0_UNSET] = int(self._prev_double), int(self.x0 is None)
        I[MI_ROWS] = 0
        F[MF_LAST_ON_L], F[MF_LAST_ON_R] = self._last_raw_on

    def store_tick_state(self, rows, t_s: float | None) -> None:
        """After quiet_tick ran: its state back, the 10 ms samples it put in ``rows``, and ``t_s``,
        the time of the last tick it did (None if it did none)."""
        I, F = self._tick_I, self._tick_F
        self._tick = int(I[MI_TICK])
        self._last_raw_on[0], self._last_raw_on[1] = float(F[MF_LAST_ON_L]), float(F[MF_LAST_ON_R])
        if I[MI_ROWS]:
            self.quiet_samples(rows[:int(I[MI_ROWS])])
        if t_s is not None:
            self.t = t_s

    def _heel_strike(self, t_s, leg, points, fwd) -> None:
        # the original's asymmetric alternating step counter (MODEL_REFERENCE 6.1)
        if leg == 0:
            self._n_l = min(max(self._n_l, 0), self._n_r) + 1
        else:
            self._n_r = (self._n_l - 1 if self._n_r > self._n_l - 1 else max(self._n_r, 0)) + 1
        if self.steps and self.steps[-1].leg == leg:
            # the same foot down again (a stumble, a foot that bounced off for longer than the
            # debounce): not a step. The original counter above ignores it too.
            self.recontacts.append((t_s, leg))
        else:
            sl = abs(_dot3(np.asarray(points["heel_l"]) - np.asarray(points["heel_r"]), fwd))
            x = float(points["trunk_ref"][0])
            st = t_s - self._last_strike_t if self._last_strike_t is not None else float("nan")
            sp = (x - self._last_strike_x) / st if self._last_strike_t is not None and st > 0 else float("nan")
            self.steps.append(StepRecord(t_s=t_s, leg=leg, index=len(self.steps) + 1, step_length_m=sl,
                                         step_time_s=st, speed_m_s=sp, x_m=x))
            self._last_strike_t, self._last_strike_x = t_s, x
        self._steadiness_snapshot(points, leg)

    def _steadiness_snapshot(self, points, leg) -> None:
        # snapshots of the vectors right ball -> the other 6 points, latched when
        # rem(floor(nStep/2), 2) toggles (section 6.2); consecutive ones are one stride apart
        parity = (self.n_steps // 2) % 2
        if self._snap_parity is None:
            self._snap_parity = parity
            return
        if parity == self._snap_parity:
            return
        self._snap_parity = parity
        base = np.asarray(points["ball_r"])
        snap = np.concatenate([np.asarray(points[n]) - base for n in STEADY_POINTS[1:]])
        if parity == 1:
            self._snap_odd = snap
        else:
            self._snap_even = snap
        if self._snap_odd is not None and self._snap_even is not None:
            self.ss_dist.append(float(np.abs(self._snap_odd - self._snap_even).sum()))
        if leg == 0 and self.ss_dist:
            self.ss_dist_logged.append((self.t, self.ss_dist[-3:]))

    # ---------------------------------------------------------------- results
    @property
    def mean_step_length_m(self) -> float:
        return float(np.mean(self._sl))

    @property
    def mean_speed_m_s(self) -> float:
        return float(np.mean(self._v))

    @property
    def cadence_steps_per_min(self) -> float:
        s = self.mean_step_length_m
        return 60.0 * self.mean_speed_m_s / s if s > 0 else float("nan")

    def _last_sample_at(self, t_s: float) -> int:
        """Index (0 = the first sample ever, dropped ones counted) of the last 10 ms sample at or
        before ``t_s``: sample i was taken at t_first + i * SAMPLE_PERIOD_S; 1e-9 keeps a time on
        the grid on it."""
        return math.floor((t_s - self._t_first_sample) / SAMPLE_PERIOD_S + 1e-9)

    def original_window(self, t_to: float) -> dict:
        """The original's measures as they read at time ``t_to`` (MODEL_REFERENCE 6.1): the means of
        the held step length and of v . heading over the WINDOW_SAMPLES 10 ms samples up to ``t_to``
        (the prefill before the run's first sample, as the moving averages have it), cadence =
        60 mean speed / mean step length. At the last sample these are the end-of-run properties
        exactly. All nan if the window reaches into history already dropped (``history_s``)."""
        nan = float("nan")
        out = {"mean_speed_m_s": nan, "mean_step_length_m": nan, "cadence_steps_per_min": nan}
        if self._t_first_sample is None or not self._vh:
            return out
        i1 = min(len(self._vh) - 1 + self._dropped, self._last_sample_at(t_to))
        i0 = i1 - WINDOW_SAMPLES + 1
        if i1 < 0 or (self._dropped and i0 < self._dropped):
            return out
        pad = max(0, -i0)
        lo, hi = max(i0, 0) - self._dropped, i1 + 1 - self._dropped
        fill_s = PREFILL_STEP_LENGTH_M if self.prefill else nan
        fill_v = PREFILL_SPEED_M_S if self.prefill else nan
        s = float(np.mean([fill_s] * pad + self._slh[lo:hi]))
        v = float(np.mean([fill_v] * pad + self._vh[lo:hi]))
        return {"mean_speed_m_s": v, "mean_step_length_m": s,
                "cadence_steps_per_min": 60.0 * v / s if s > 0 else nan}

    def sample_series(self) -> dict:
        """The kept 10 ms samples that :meth:`original_window` and the speed windows read (for a run
        summary that another process turns back into measures with :meth:`restore_samples`)."""
        return {"t_first_sample_s": self._t_first_sample, "dropped": self._dropped,
                "held_step_length_m": list(self._slh), "heading_speed_m_s": list(self._vh),
                "trunk_xy_m": [list(p) for p in self._xy]}

    def restore_samples(self, series: dict) -> None:
        """The samples of :meth:`sample_series` back."""
        sl, vh, xy = (list(series[k]) for k in ("held_step_length_m", "heading_speed_m_s", "trunk_xy_m"))
        if not len(sl) == len(vh) == len(xy):
            raise ValueError(f"restore_samples: {len(sl)} step-length, {len(vh)} speed and {len(xy)} position "
                             f"samples; they must be as many")
        self._t_first_sample, self._dropped = series["t_first_sample_s"], int(series["dropped"])
        self._slh, self._vh, self._xy = sl, vh, [(float(x), float(y)) for x, y in xy]

    @property
    def d_steady(self) -> float:
        """Sum of the last three stride-to-stride snapshot distances [m] (inf if fewer than 3)."""
        if len(self.ss_dist) < 3:
            return float("inf")
        return float(sum(self.ss_dist[-3:]))

    @property
    def distance_m(self) -> float:
        return 0.0 if self.x0 is None else self.x - self.x0

    def travel_directions_rad(self, window_s: float = 10.0) -> np.ndarray:
        """Direction of travel atan2(dy, dx) of the trunk over each window of ``window_s`` (every
        SAMPLE_PERIOD_S; 0 = straight along +x, the direction the model starts in), over the kept
        history (``history_s``). Empty if the run is shorter than one window. Not an original measure: the original's speed is taken
        along the body's own heading, so a model that turns keeps its speed; this one shows it."""
        w = int(round(window_s / SAMPLE_PERIOD_S))
        xy = np.asarray(self._xy, float).reshape(-1, 2)
        if len(xy) <= w:
            return np.zeros(0)
        d = xy[w:] - xy[:-w]
        return np.arctan2(d[:, 1], d[:, 0])

    def max_travel_deviation_rad(self, window_s: float = 10.0) -> float:
        """Largest |direction of travel| over any ``window_s`` window (nan if none)."""
        d = self.travel_directions_rad(window_s)
        return float(np.max(np.abs(d))) if d.size else float("nan")

    def summary(self, t_end_s: float, window_s: float = 10.0) -> dict:
        """The run summary both runners report: distance, the means over the last ``window_s``
        (cadence, step length, x speed, heading speed), the original measures, the heading drift."""
        w = self.window_stats(max(0.0, t_end_s - window_s), t_end_s)
        turn = self.max_travel_deviation_rad()
        return {"distance_m": self.distance_m, "cadence_steps_per_min": w["cadence_steps_per_min"],
                "step_length_m": w["step_length_m"], "speed_m_s": w["speed_m_s"],
                "heading_speed_m_s": w["heading_speed_m_s"],
                "original_measures": {"mean_speed_m_s": self.mean_speed_m_s,
                                      "mean_step_length_m": self.mean_step_length_m,
                                      "cadence_steps_per_min": self.cadence_steps_per_min,
                                      "d_steady": self.d_steady},
                "max_turn_deg": math.degrees(turn) if math.isfinite(turn) else None,
                "recontacts": len(self.recontacts)}

    def window_stats(self, t_from: float, t_to: float | None = None) -> dict:
        """Means over [t_from, t_to]: per step over the heel strikes in it, cadence, step length
        (along the heading) and ``speed_m_s``, the trunk's progress along world +x per step time;
        from the 10 ms samples in it, ``heading_speed_m_s``, the mean of v . heading (the quantity
        the original's moving-average speed averages, so the one its eq. 15 margin is for), and
        ``travel_direction_deg``, atan2(dy, dx) of the trunk's displacement over the window
        (0 = along +x). x speed = displacement speed x cos(direction) for a straight path, so the
        two speeds differ by the direction of travel (and the heading's sway)."""
        t_to = self.t if t_to is None else t_to
        vh, direction = self._sampled_window(t_from, t_to)
        sel = [s for s in self.steps if t_from <= s.t_s <= t_to and math.isfinite(s.step_time_s)]
        if len(sel) < 2:
            return {"steps": len(sel), "cadence_steps_per_min": float("nan"), "step_length_m": float("nan"),
                    "speed_m_s": float("nan"), "heading_speed_m_s": vh, "travel_direction_deg": direction}
        times = np.array([s.step_time_s for s in sel])
        return {"steps": len(sel), "cadence_steps_per_min": float(60.0 / times.mean()),
                "step_length_m": float(np.mean([s.step_length_m for s in sel])),
                "speed_m_s": float(np.mean([s.speed_m_s for s in sel])),
                "heading_speed_m_s": vh, "travel_direction_deg": direction}

    def _sampled_window(self, t_from: float, t_to: float) -> tuple[float, float]:
        """(mean v . heading [m/s], direction of travel [deg]) over the 10 ms samples in [t_from, t_to]."""
        if self._t_first_sample is None or not self._vh:
            return float("nan"), float("nan")
        i0 = max(0, math.ceil((t_from - self._t_first_sample) / SAMPLE_PERIOD_S - 1e-9) - self._dropped)
        i1 = min(len(self._vh) - 1, self._last_sample_at(t_to) - self._dropped)
        if i1 <= i0:
            return float("nan"), float("nan")
        vh = float(np.mean(self._vh[i0:i1 + 1]))
        (x0, y0), (x1, y1) = self._xy[i0], self._xy[i1]
        return vh, math.degrees(math.atan2(y1 - y0, x1 - x0))
