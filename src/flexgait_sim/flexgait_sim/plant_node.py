"""``plant`` node: the body (flexgait_sim.plant.Plant) as a ROS 2 node.

Owns simulated time and publishes /clock. Subscribes /efferent (MuscleStimulation) and applies
the sample stamped t at t + the efferent delay. Publishes /afferent (AfferentSignals, every
tick, batched), /body_state (BodyState), /joint_states (MuJoCo hinge angles), per-foot
/foot_wrench/left|right, /markers (segments, feet, muscles coloured by activation),
/gait/events and /gait/metrics (ground-truth gait measures), /afferent/initial (latched: the
body at rest before t = 0) and its heartbeat.

    ros2 run flexgait_sim plant --ros-args -p duration_s:=20.0 -p pace:=realtime
"""
from __future__ import annotations

import json
import math
import pathlib
import time

import numpy as np
from geometry_msgs.msg import WrenchStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from flexgait_msgs.msg import BodyState, GaitEvent, GaitMetrics

from flexgait_common.delays import Pathways
from flexgait_common.ros.node_base import ModelNode, run_node
from flexgait_common.ros.qos import DATA_QOS, LATCHED_QOS
from flexgait_common.ros.ros_io import AfferentCodec, StimulationCodec, tick_ns
from flexgait_common.topics import TOPICS

from .gait_measures import GaitMeasures
from .params import load_model
from .plant import Plant
from .plant_messages import BODY_PERIOD_S, MARKERS_PERIOD_S, VIZ_PERIOD_S, PlantMessages


# seconds of the 10 ms trunk trajectory the node's gait measures keep (gait_measures.GaitMeasures)
MEASURE_HISTORY_S = 120.0


class PlantNode(ModelNode):
    def __init__(self):
        super().__init__("plant")
        dp = self.declare_parameter
        dp("initial_speed_m_s", -1.0)
        dp("pace", "fast")
        dp("realtime_rate", 1.0)
        # compute a batch only once this many ticks can be computed (-1: the shortest loop through
        # the plant in the pathway table, 3 ticks), see advance()
        dp("min_batch_ticks", -1)
        # -1: every 10 ms (body state, joint states, wrenches), 33 ms (markers) of simulated time
        dp("body_state_every_ticks", -1)
        dp("viz_every_ticks", -1)
        dp("markers_every_ticks", -1)
        dp("max_batch_ticks", 50)
        dp("seed", 0)
        dp("summary_path", "")
        dp("efferent_delay_s", -1.0)
        dp("standalone_stimulation", -1.0)   # >= 0: no spinal cord; hold this stimulation on every muscle
        dp("afferent_subscribers", -1)       # subscribers /afferent needs before the run starts (-1: 2, or 0 standalone)
        g = lambda n: self.get_parameter(n).value  # noqa: E731
        self.params = load_model(**self.declare_model())
        over = {} if g("efferent_delay_s") < 0 else {"efferent": float(g("efferent_delay_s"))}
        self.pathways = Pathways.load(overrides=over)
        # the plant's efferent delay line holds the batches of messages in flight
        self.plant = Plant(self.params, pathways=self.pathways, efferent_capacity=4096)
        self.tick_s = self.pathways.tick_s
        self.tns = tick_ns(self.tick_s)
        self.pace = str(g("pace"))
        if self.pace not in ("fast", "realtime"):
            raise ValueError(f"pace: '{self.pace}' is not one of fast, realtime")
        self.rate = float(g("realtime_rate"))
        if not (math.isfinite(self.rate) and self.rate > 0):
            raise ValueError(f"realtime_rate: {self.rate} must be a positive number")
        def every(name: str, period_s: float) -> int:
            n = int(g(name))
            return n if n > 0 else max(1, round(period_s / self.tick_s))
        self.every_body = every("body_state_every_ticks", BODY_PERIOD_S)
        self.every_viz = every("viz_every_ticks", VIZ_PERIOD_S)
        self.every_markers = every("markers_every_ticks", MARKERS_PERIOD_S)
        self.max_batch = max(1, int(g("max_batch_ticks")))
        self.summary_path = str(g("summary_path"))
        v0 = float(g("initial_speed_m_s"))
        self.s0 = self.plant.reset(initial_speed=None if v0 < 0 else v0).copy()
        self.end_tick = int(round(self.duration_s / self.tick_s)) if self.duration_s > 0 else None
        lay = self.plant.layout
        mb = int(g("min_batch_ticks"))
        if mb < 0:
            pw = self.pathways
            mb = min(pw.efferent_ticks + int(pw.afferent_ticks(self.plant.afferent_layout).min()),
                     pw.efferent_ticks + pw.descending_ticks + pw.ascending_ticks)
        self.min_batch = max(1, mb)
        self._batch_wait_since = None
        self.aff_codec = AfferentCodec(self.plant.afferent_layout, self.tick_s)
        self.stim_codec = StimulationCodec(lay, self.tick_s)
        # a node runs for hours: keep a bounded trunk trajectory (the summary's windows are 10 s)
        self.measures = GaitMeasures(tick_s=self.tick_s, history_s=MEASURE_HISTORY_S)
        self.out = PlantMessages(self.plant, self.measures, self.tick_s, body_every=self.every_body,
                                 viz_every=self.every_viz, markers_every=self.every_markers)
        self.next_tick = 0
        types = {"afferent": self.aff_codec.msg_type, "body_state": BodyState, "clock": Clock,
                 "joint_states": JointState, "wrench_left": WrenchStamped, "wrench_right": WrenchStamped,
                 "markers": MarkerArray, "events": GaitEvent, "metrics": GaitMetrics}
        self.pubs = {TOPICS[k]: self.create_publisher(t, TOPICS[k], DATA_QOS) for k, t in types.items()}
        self.pub_aff = self.pubs[TOPICS["afferent"]]
        self.standalone = float(g("standalone_stimulation"))
        n_subs = int(g("afferent_subscribers"))
        if n_subs < 0:
            n_subs = 2 if self.standalone < 0 else 0    # spinal cord and supraspinal
        # every data topic waits for the recorder when the run is recorded (the bag would miss the
        # first /clock, /body_state, ... messages otherwise); /afferent also for its model readers
        for topic, pub in self.pubs.items():
            self.require_subscribers(pub, max(n_subs, 0) if pub is self.pub_aff else 0)
        self.pub_aff0 = self.create_publisher(self.aff_codec.msg_type, TOPICS["afferent"] + "/initial", LATCHED_QOS)
        if self.standalone < 0:
            self.sub_eff = self.create_subscription(self.stim_codec.msg_type, TOPICS["efferent"], self._on_efferent,
                                                    DATA_QOS, raw=True)     # CDR bytes, read with numpy
        self.publish(self.pub_aff0, self.aff_codec.encode(0, self.s0))
        self._standalone_stim = np.full(lay.n_muscles, max(self.standalone, 0.0))
        self.started = False
        self.wall0 = None
        self.wall_end = None       # when the run ended (not after the linger of spin_until_done)
        self.fall_tick = None
        self.heartbeat.state = self.heartbeat.msg_type.STATE_RUNNING
        self.get_logger().info(f"plant: model {self.params.name} ({self.params.digest()}), tick {self.tick_s} s, "
                               f"pace {self.pace}, duration {self.duration_s or 'unlimited'} s")

    # ------------------------------------------------------------------ inputs
    def _on_efferent(self, msg) -> None:
        k0, stim = self.stim_codec.decode(msg)
        self.plant.efferent.push_batch(k0, stim)

    # ------------------------------------------------------------------ the pump
    def _ready_to_start(self) -> bool:
        running = self.heartbeat.msg_type.STATE_RUNNING
        return self.outputs_ready() and all(self.heartbeat.seen(p) and self.heartbeat.peer_state.get(p) == running
                                            for p in self.peers)

    def advance(self) -> bool:
        if not self.started:
            if not self._ready_to_start():
                return False
            self.started = True
            self.wall0 = time.monotonic()
            self.get_logger().info("all peers up: simulation starts")
        limit = self.plant.efferent.readable_until() if self.standalone < 0 else self.next_tick + self.max_batch - 1
        if self.end_tick is not None:
            limit = min(limit, self.end_tick - 1)
        limit = min(limit, self.next_tick + self.max_batch - 1)
        if self.pace == "realtime":
            limit = min(limit, int((time.monotonic() - self.wall0) * self.rate / self.tick_s))
        # Wait for a whole batch: computing each tick as soon as it can be lets the graph settle
        # into one-tick messages (each node's output then allows one more tick downstream), two to
        # three times the messages of the batches the loop allows, which on two cores costs more than
        # real time (docs/TIMING.md, "What the graph's messages cost"). After publishing through k - 1 the
        # plant is always given k .. k + loop - 1 without further input, so waiting cannot deadlock;
        # the 5 ms bound only guards a loop shorter than min_batch_ticks (a misconfiguration).
        n, want = limit - self.next_tick + 1, self.min_batch
        if self.end_tick is not None:
            want = min(want, self.end_tick - self.next_tick)
        if 0 < n < want:
            now = time.monotonic()
            if self._batch_wait_since is None:
                self._batch_wait_since = now
            if now - self._batch_wait_since < 0.005:
                return False
        self._batch_wait_since = None
        if self.next_tick > limit:
            if self.end_tick is not None and self.next_tick >= self.end_tick:
                self._finish_run("duration reached")
            return False
        first = self.next_tick
        plant, al = self.plant, self.plant.afferent_layout
        ci = al.contact.start
        samples = np.empty((limit - first + 1, al.size))
        for i, k in enumerate(range(first, limit + 1)):
            self.out.before_tick(k)
            sample = plant.tick(plant.efferent.read(k) if self.standalone < 0 else self._standalone_stim)
            samples[i] = sample
            self.measures.update(k * self.tick_s, sample[ci] > 0.5, sample[ci + 1] > 0.5, plant)
            self.out.after_tick(k, sample)
            if plant.fallen:
                self.fall_tick = k
                samples = samples[:i + 1]
                break
        self.next_tick = first + samples.shape[0]
        self.perturb(first, samples)      # tests only: the published sample, not the body
        for topic, msg in self.out.flush(first, samples, self.next_tick):
            self.publish(self.pubs[topic], msg)
        self.heartbeat.sim_time_s = self.next_tick * self.tick_s
        if self.fall_tick is not None:
            self._finish_run(f"fell at {self.fall_time_s():.4f} s: {plant.fallen}")
        return True

    # ------------------------------------------------------------------ end
    def _finish_run(self, why: str) -> None:
        if self.done:
            return
        self.done = True
        self.stop_reason = why
        self.wall_end = time.monotonic()
        self.heartbeat.state = self.heartbeat.msg_type.STATE_DONE
        self.heartbeat.detail = why
        self.get_logger().info(f"plant: run over ({why})")

    def fall_time_s(self) -> float:
        """The simulated time of the fallen state: the end of the tick that fell (the body's own clock
        after that step, as the in-process runner reports it)."""
        return (self.fall_tick + 1) * self.tick_s

    def finish(self) -> None:
        if not self.summary_path:
            return
        m = self.measures
        t_end = self.next_tick * self.tick_s
        out = {"fell": self.fall_tick is not None, "fall_time_s": None if self.fall_tick is None else self.fall_time_s(),
               "fall_reason": self.plant.fallen, "duration_s": t_end, **m.summary(t_end),
               "steps": [vars(s) for s in m.steps], "samples": m.sample_series(),
               "stop_reason": getattr(self, "stop_reason", None),
               "wall_s": None if self.wall0 is None else (self.wall_end or time.monotonic()) - self.wall0}
        pathlib.Path(self.summary_path).write_text(json.dumps(out, default=float))


def main(args=None) -> int:
    return run_node(PlantNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
