"""Recording an in-process run: the same topics, message types and stamps as the node graph
records (the plant's outputs through flexgait_sim.plant_messages, the spinal cord's and the
planner's through the same codecs), written straight into a bag."""
from __future__ import annotations

import numpy as np

from flexgait_common.cdr import cdr_header_stamp_ns
from flexgait_common.ros.ros_io import DescendingCodec, StimulationCodec, stamp_of_tick
from flexgait_common.topics import LATCHED_TOPICS, TOPIC_TYPES, TOPICS
from flexgait_sim.plant_messages import PlantMessages

from .recording import BagWriter


class InProcessRecorder:
    """Pass ``recorder.on_tick`` to ``InProcessRunner.run`` (it also needs ``before``/``start``)."""

    def __init__(self, writer: BagWriter, runner, *, batch_ticks: int = 10):
        self.w = writer
        self.r = runner
        self.batch = batch_ticks
        for topic, type_name in TOPIC_TYPES.items():
            writer.add_topic(topic, type_name, latched=topic in LATCHED_TOPICS)
        self.stim = StimulationCodec(runner.plant.layout, runner.tick_s)
        self.desc = DescendingCodec(runner.planner.dl, runner.tick_s)
        self.tns = self.stim.tns

    def start(self, s0, cmd0) -> None:
        r = self.r
        self.msgs = PlantMessages(r.plant, r.measures, r.tick_s)
        self._write(*self.msgs.initial(s0))
        self._write(TOPICS["descending"] + "/initial", self.desc.encode(0, cmd0))
        self._aff, self._stim, self._desc = [], [], []
        self._first = 0
        self._clock_ns = 0
        if getattr(self, "start_hook", None):
            self.start_hook()

    def _write(self, topic, msg) -> None:
        # log time as the graph's recorder takes it: the simulated stamp, or for messages
        # without a header the latest /clock time
        if isinstance(msg, bytes):      # the signal batches, CDR-encoded as the nodes publish them
            self.w.write(topic, cdr_header_stamp_ns(msg), msg)
            return
        if topic == TOPICS["clock"]:
            st = msg.clock
        elif hasattr(msg, "header"):
            st = msg.header.stamp
        else:
            self.w.write(topic, self._clock_ns, msg)
            return
        t = st.sec * 1_000_000_000 + st.nanosec
        if topic == TOPICS["clock"]:
            self._clock_ns = t
        self.w.write(topic, t, msg)

    def write_message(self, topic, msg, t_ns: int) -> None:
        self.w.write(topic, t_ns, msg)

    def active_gait(self, tick: int, control, source: str, target=(float("nan"), float("nan")), command_id: int = 0):
        """Record /gait/active as the planner node publishes it when a set takes effect."""
        from flexgait_msgs.msg import ActiveGait

        m = ActiveGait()
        m.header.stamp = stamp_of_tick(tick, self.tns)
        control.fill_msg(m.parameters)
        m.source = source
        m.target_cadence_steps_per_min, m.target_step_length_m = float(target[0]), float(target[1])
        m.command_id = int(command_id)
        self.w.write(TOPICS["gait_active"], tick * self.tns, m)

    def before_tick(self, k: int) -> None:
        self.msgs.before_tick(k)

    def on_tick(self, k: int, sample, stim, desc) -> None:
        self.msgs.after_tick(k, sample)
        self._aff.append(sample.copy())
        self._stim.append(stim.copy())
        self._desc.append(desc.copy())
        if len(self._aff) >= self.batch:
            self.flush(k + 1)

    def flush(self, next_tick: int) -> None:
        if not self._aff:
            return
        first = self._first
        for topic, msg in self.msgs.flush(first, np.array(self._aff), next_tick):
            self._write(topic, msg)
        self._write(TOPICS["efferent"], self.stim.encode(first, np.array(self._stim)))
        self._write(TOPICS["descending"], self.desc.encode(first, np.array(self._desc)))
        self._first = next_tick
        self._aff, self._stim, self._desc = [], [], []
