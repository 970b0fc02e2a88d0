"""The in-process runner: plant, spinal cord and supraspinal planner composed in one process
with the same cores and the same delay lines as the ROS node graph (docs/TIMING.md).

Tick k (t_k = k * tick_s), in this order; every pathway between the cores has a delay of at
least one tick, so the order inside a tick does not change any result:
  1. the planner computes the descending command of t_k (ascending inputs delayed);
  2. the spinal cord computes the stimulation of t_k (afferent and descending inputs delayed);
  3. the plant applies the stimulation generated at t_k - efferent delay, steps t_k -> t_k+1 and
     returns the completed afferent sample of t_k, which goes to both nervous layers.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field

import numpy as np

from flexgait_common.delays import DelayLine, Pathways
from flexgait_common.layout import Layout
from flexgait_common.signals import AfferentLayout
from flexgait_sim.gait_measures import GaitMeasures
from flexgait_sim.params import ModelParams, load_model
from flexgait_sim.plant import Plant
from flexgait_spinal.cord import SpinalCord
from flexgait_supraspinal.gait_commands import GaitSchedule, ScheduledCommand, apply_tick
from flexgait_supraspinal.planner import Supraspinal

from . import state_snapshot
from .fused_loop import FusedLoop
from .parameter_set import ParameterSet
from .runner_tick import STOP_FALL, STOP_MEASURES, STOP_SPINAL


@dataclass(frozen=True)
class RunnerSnapshot:
    """The whole state of an InProcessRunner after ``tick`` ticks (see state_snapshot)."""

    tick: int
    record: tuple = field(repr=False)

    @property
    def runner(self) -> "InProcessRunner":
        return self.record[1]          # state_snapshot's record of the runner: (kind, object, state)

    @property
    def t_s(self) -> float:
        return self.tick * self.runner.tick_s


@dataclass
class RunResult:
    duration_s: float               # simulated time reached
    fell: bool
    fall_time_s: float
    fall_reason: str | None
    distance_m: float
    measures: GaitMeasures
    wall_s: float
    ticks: int
    applied: list = field(default_factory=list)   # (tick, label) of applied commands

    @property
    def realtime_factor(self) -> float:
        return self.duration_s / self.wall_s if self.wall_s > 0 else float("inf")

    def summary(self, window_s: float = 10.0) -> dict:
        m = self.measures
        return {"fell": self.fell, "fall_time_s": self.fall_time_s if self.fell else None,
                "fall_reason": self.fall_reason, "duration_s": self.duration_s,
                **m.summary(self.duration_s, window_s), "steps": len(m.steps),
                "wall_s": self.wall_s, "realtime_factor": self.realtime_factor}


def two_thread_refusal(pathways: Pathways) -> str | None:
    """Why the two-thread loop cannot run on this pathway table (None if it can): it pipelines the
    nervous side one tick behind the body, so every link needs a tick and the cord's afferents two."""
    al = AfferentLayout(Layout.from_params(load_model("human_3d")))
    aff = int(pathways.afferent_ticks(al).min())
    got = (pathways.ascending_ticks, pathways.descending_ticks, pathways.efferent_ticks, aff)
    if min(got[:3]) >= 1 and aff >= 2:
        return None
    return ("threads=2 needs ascending, descending and efferent delays of at least one tick and spinal afferent "
            f"delays of at least two (this pathway table: {got[0]}, {got[1]}, {got[2]} and {aff} ticks; the "
            "original has no efferent delay, and neither has the shipped table)")


def usable_cpus() -> int:
    """Processors this process may run on (its affinity mask where the system has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:     # no affinity masks on this system
        return os.cpu_count() or 1


class InProcessRunner:
    """One simulation: plant + spinal cord + planner, ticked together."""

    def __init__(self, parameters: ParameterSet | None = None, model: ModelParams | str | None = None, *,
                 pathways: Pathways | None = None, spinal_form: str = "original", sagittal: bool = False,
                 fused_loop: bool = True, threads: int = 1):
        """``fused_loop``: run the ticks of a run without per-tick callbacks in one compiled call
        (fused_loop.py; the same bits as the Python loop, which ``False`` forces). ``threads=2``:
        the fused loop runs the planner on a second thread, pipelined through the one-tick
        ascending and descending delays (the same bits; for a single walk on a machine with a
        core to spare, not for the optimizer, whose workers already fill the cores)."""
        self.parameters = parameters or ParameterSet.reference()
        self.model = model if isinstance(model, ModelParams) else load_model(model or "human_3d", sagittal=sagittal)
        self.pathways = pathways or Pathways.load()
        ps = self.parameters
        self.plant = Plant(self.model, pathways=self.pathways)
        self.spinal = SpinalCord(self.model, ps.spinal, self.pathways, form=spinal_form)
        self.planner = Supraspinal(self.model, ps.planner, ps.control, self.pathways, spinal=ps.spinal,
                                   spinal_form=spinal_form)
        self.tick_s = self.pathways.tick_s
        self.fused_loop = bool(fused_loop)
        if threads not in (1, 2):
            raise ValueError(f"threads must be 1 or 2, got {threads!r}")
        if threads == 2 and usable_cpus() < 2:
            # the two sides wait for each other tick by tick: on one processor each wait lasts
            # until the other is scheduled (measured: 11 x real time against 39 x on one thread)
            raise ValueError(f"threads=2 needs two processors; this process may use {usable_cpus()}")
        if threads == 2 and (why := two_thread_refusal(self.pathways)):
            raise ValueError(why)
        self.threads = int(threads)
        self.muscle_split = None      # threads=2: where the fused loop's rebalancing left the split, for the next run
        if abs(self.plant.dt - self.tick_s) > 1e-12:
            raise ValueError(f"the plant's time step {self.plant.dt} s must equal the control tick {self.tick_s} s")
        n = self.plant.layout.n_muscles
        # per-tick buffers of the loop: the spinal output and the delayed stimulation the plant gets
        self._stim_buf, self._eff_buf = np.empty(n), np.empty(n)
        self.tick = 0

    @property
    def efferent(self) -> DelayLine:
        """The plant's efferent delay line (the fused loop reads it from here)."""
        return self.plant.efferent

    def set_parameters(self, ps: ParameterSet) -> None:
        self.parameters = ps
        self.spinal.set_parameters(ps.spinal)
        self.planner.set_planner_parameters(ps.planner)
        self.planner.control = ps.control

    def reset(self) -> tuple[np.ndarray, np.ndarray]:
        """Initial state at t = 0; returns the initial afferent sample and descending command."""
        ps = self.parameters
        s0 = self.plant.reset(initial_speed=ps.control.initial_speed_m_s).copy()
        self.planner.control = ps.control
        cmd0 = self.planner.reset(s0)
        self.spinal.reset(s0, cmd0)
        self.tick = 0
        self.measures = GaitMeasures(tick_s=self.tick_s)
        return s0, cmd0

    def snapshot(self) -> RunnerSnapshot:
        """The state after the last run (``self.tick`` ticks), to resume from with ``run(resume=...)``
        as often as wanted: a resumed run equals the uninterrupted one bit for bit."""
        if self.plant.fallen:
            raise ValueError("snapshot: the run has fallen; only a walking state can be resumed")
        return RunnerSnapshot(self.tick, state_snapshot.capture(self))

    def snapshots_at(self, times_s, name: str = "the walk") -> dict:
        """Walk the parameters in force from rest and take a snapshot at each of ``times_s``:
        {time [s]: snapshot}, walked once up to the latest. Raises ValueError if it falls before one."""
        snaps, last = {}, None
        for t in sorted({float(t) for t in times_s}):
            res = self.run(t, resume=last)
            if res.fell:
                raise ValueError(f"{name} falls at {res.fall_time_s:.2f} s, before {t} s")
            last = snaps[t] = self.snapshot()
        return snaps

    def run(self, duration_s: float, schedule: list[ScheduledCommand] | None = None, *, stop_on_fall: bool = True,
            on_tick=None, recorder=None, on_switch=None, resume: RunnerSnapshot | None = None) -> RunResult:
        """Simulate from the reset state (or from ``resume``, a snapshot) until ``duration_s``.

        ``schedule``: gait switches (gait_commands.ScheduledCommand), each applied at its tick
        (gait_commands.apply_tick; equal ticks in the order of their times, then as given).
        ``on_tick(runner, sample)`` sees every tick; ``recorder`` (InProcessRecorder) records the
        run's topics; ``on_switch(tick, command)`` is told when a scheduled command takes effect.
        With ``resume`` the simulated time goes on from the snapshot's (``duration_s`` is the end
        time, not a length), scheduled commands must not lie before it, and ``wall_s`` and
        ``applied`` cover the resumed part only.
        """
        k0 = 0
        if resume is None:
            s0, cmd0 = self.reset()
        else:
            if resume.runner is not self:
                raise ValueError("resume: the snapshot was taken from another runner")
            if recorder is not None:
                raise ValueError("resume: a resumed run cannot be recorded (the bag would miss its start)")
            early = [c for c in (schedule or []) if apply_tick(c.t_s, 0, self.tick_s) < resume.tick]
            if early:
                raise ValueError(f"resume: scheduled command at {early[0].t_s} s lies before the snapshot's "
                                 f"{resume.t_s} s; only later commands can be applied")
            state_snapshot.restore(resume.record)
            k0 = resume.tick
        if recorder is not None:
            recorder.start(s0, cmd0)
        plant, spinal, planner, eff, meas = self.plant, self.spinal, self.planner, self.efferent, self.measures
        al = plant.afferent_layout
        ci = al.contact.start
        n = int(round(duration_s / self.tick_s))
        pending = GaitSchedule()
        for c in sorted(schedule or [], key=lambda c: c.t_s):
            pending.add(c, k0, self.tick_s)
        applied = []
        fall_t = float("nan")
        fused = None
        if self.fused_loop and on_tick is None and recorder is None and planner.tick_pack is not None:
            fused = FusedLoop(self, self.threads)
        tick_s = self.tick_s
        t0 = time.perf_counter()
        k = k0
        try:
            while k < n:
                for item in pending.due(k):
                    c = item.command
                    planner.set_control(c.control)
                    applied.append((k, c.label))
                    if on_switch is not None:
                        on_switch(k, c)
                if fused is not None and fused.usable():
                    # compiled ticks up to the next scheduled command (fused_loop.py); the tick it
                    # stops at is finished here as the Python loop below would finish it
                    k_end = n if not pending else min(n, pending.next_tick())
                    stop = fused.run(k, k_end, stop_on_fall=stop_on_fall)
                    last = fused.stopped_at
                    if stop >= STOP_SPINAL:
                        self.tick = last + 1
                        fused.raise_error(stop, last + 1)
                    if stop == STOP_MEASURES or stop == STOP_FALL:
                        s = plant.sample
                        meas.update(last * tick_s, s[ci] > 0.5, s[ci + 1] > 0.5, plant)
                    if fused.fell_at >= 0:
                        fall_t = fused.fall_time_s
                    k = last + 1
                    if stop == STOP_FALL:
                        break
                    continue
                desc = planner.step(k)
                spinal.push_descending(k, desc)
                stim = spinal.step(k, self._stim_buf)
                eff.push(k, stim)
                if recorder is not None:
                    recorder.before_tick(k)
                sample = plant.tick(eff.read(k, self._eff_buf))
                if recorder is not None:
                    recorder.on_tick(k, sample, stim, desc)
                spinal.push_afferent(k, sample)
                planner.push_afferent(k, sample)
                meas.update(k * tick_s, sample[ci] > 0.5, sample[ci + 1] > 0.5, plant)
                if on_tick is not None:
                    on_tick(self, sample)
                k += 1
                if plant.fallen:
                    fall_t = plant.time
                    if stop_on_fall:
                        break
        finally:
            if fused is not None:
                fused.close()     # its nervous thread, if two threads ran
        wall = time.perf_counter() - t0
        self.tick = k
        if recorder is not None:
            recorder.flush(self.tick)
        return RunResult(duration_s=self.tick * self.tick_s, fell=bool(plant.fallen), fall_time_s=fall_t,
                         fall_reason=plant.fallen, distance_m=meas.distance_m, measures=meas, wall_s=wall,
                         ticks=self.tick, applied=applied)
