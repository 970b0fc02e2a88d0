"""The plant's outputs as ROS messages, shared by the plant node (which publishes them) and the
in-process runner's recorder (which writes them into a bag), so both record the same thing.

Uses the generated message classes only (no rclpy). Call :meth:`before_tick` before and
:meth:`after_tick` after every ``Plant.tick``; :meth:`flush` returns the messages of the
ticks collected since the last flush as (topic, message) pairs.
"""
from __future__ import annotations

import numpy as np
from geometry_msgs.msg import Point, WrenchStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from flexgait_msgs.msg import BodyState, GaitEvent, GaitMetrics

from flexgait_common.ros.ros_io import AfferentCodec, stamp_of_tick, tick_ns
from flexgait_common.topics import TOPICS

from .gait_measures import GaitMeasures
from .plant import Plant


# how often the plant's outputs for people and tools are published, in simulated time
BODY_PERIOD_S = VIZ_PERIOD_S = CLOCK_PERIOD_S = 0.010
MARKERS_PERIOD_S = 0.033


def _ticks(period_s: float, tick_s: float) -> int:
    return max(1, round(period_s / tick_s))


class PlantMessages:
    def __init__(self, plant: Plant, measures: GaitMeasures, tick_s: float, *, body_every: int | None = None,
                 viz_every: int | None = None, markers_every: int | None = None, clock_every: int | None = None):
        """``*_every``: publish every so many ticks (default: the periods above in ticks of ``tick_s``)."""
        self.plant = plant
        self.measures = measures
        self.tick_s = tick_s
        self.tns = tick_ns(tick_s)
        self.body_every = body_every or _ticks(BODY_PERIOD_S, tick_s)
        self.viz_every = viz_every or _ticks(VIZ_PERIOD_S, tick_s)
        self.markers_every = markers_every or _ticks(MARKERS_PERIOD_S, tick_s)
        self.clock_every = clock_every or _ticks(CLOCK_PERIOD_S, tick_s)
        self.aff_codec = AfferentCodec(plant.afferent_layout, tick_s)
        self.digest = plant.params.digest()
        self.reset()

    def reset(self) -> None:
        self._body = []
        self._out = []
        self._pre = None
        self._prev_contact = (True, True)
        self._steps_done = 0
        self._events_done = 0
        self._clock_block = -1

    def initial(self, s0) -> tuple[str, object]:
        return TOPICS["afferent"] + "/initial", self.aff_codec.encode(0, s0)

    # ------------------------------------------------------------------ per tick
    def before_tick(self, k: int) -> None:
        # the state of t_k, before the step (its ground reaction is known only after it)
        if k % self.body_every == 0:
            p = self.plant
            self._pre = (k, p.data.qpos.copy(), p.data.qvel.copy(), p.A.copy())
        else:
            self._pre = None

    def after_tick(self, k: int, sample) -> None:
        p, al = self.plant, self.plant.afferent_layout
        if self._pre is not None:
            self._body.append(self._pre + (p.grf.ravel().copy(), sample[al.contact].copy()))
        ci = al.contact.start
        self._events(k, sample[ci] > 0.5, sample[ci + 1] > 0.5)
        if k % self.viz_every == 0:
            self._viz(k)
        if k % self.markers_every == 0:
            self._out.append((TOPICS["markers"], self._markers(stamp_of_tick(k, self.tns))))

    # ------------------------------------------------------------------ batches
    def flush(self, first_tick: int, samples: np.ndarray, next_tick: int) -> list:
        out = [(TOPICS["afferent"], self.aff_codec.encode(first_tick, samples))]   # CDR bytes
        if self._body:
            out.append((TOPICS["body_state"], self._body_msg()))
            self._body = []
        out += self._out
        self._out = []
        # /clock every clock_every ticks of simulated time (each message costs a publish and a
        # receive in every listener; 10 ms is far finer than any consumer of /clock needs), one
        # message per period even when a batch spans several (a realtime plant catching up)
        for block in range(self._clock_block + 1, next_tick // self.clock_every + 1):
            clock = Clock()
            clock.clock = stamp_of_tick(block * self.clock_every, self.tns)
            out.append((TOPICS["clock"], clock))
        self._clock_block = max(self._clock_block, next_tick // self.clock_every)
        return out

    def _body_msg(self) -> BodyState:
        b = self._body
        m = BodyState()
        m.header.stamp = stamp_of_tick(b[0][0], self.tns)
        m.header.frame_id = "world"
        m.model_digest = self.digest
        m.sample_period_s = self.body_every * self.tick_s
        m.n_samples = len(b)
        m.nq, m.nv = self.plant.model.nq, self.plant.model.nv
        m.qpos = np.concatenate([x[1] for x in b]).tolist()
        m.qvel = np.concatenate([x[2] for x in b]).tolist()
        m.activation = np.concatenate([x[3] for x in b]).tolist()
        m.layout_id = self.plant.layout.layout_id
        m.ground_reaction_n = np.concatenate([x[4] for x in b]).tolist()
        m.foot_contact = [int(c > 0.5) for x in b for c in x[5]]
        return m

    def _events(self, k: int, cl: bool, cr: bool) -> None:
        # the gait measures' (debounced) heel strikes and lift-offs
        ev = self.measures.events
        while self._events_done < len(ev):
            t, leg, kind = ev[self._events_done]
            self._events_done += 1
            e = GaitEvent()
            e.header.stamp = stamp_of_tick(int(round(t / self.tick_s)), self.tns)
            e.event = GaitEvent.HEEL_STRIKE if kind == "strike" else GaitEvent.TOE_OFF
            e.leg = leg
            e.step_index = len(self.measures.steps)
            self._out.append((TOPICS["events"], e))
        steps, m = self.measures.steps, self.measures
        while self._steps_done < len(steps):
            s = steps[self._steps_done]
            self._steps_done += 1
            g = GaitMetrics()
            g.header.stamp = stamp_of_tick(int(round(s.t_s / self.tick_s)), self.tns)
            g.step_index, g.leg = s.index, s.leg
            g.step_length_m, g.step_time_s = s.step_length_m, s.step_time_s
            g.cadence_steps_per_min = 60.0 / s.step_time_s if s.step_time_s and s.step_time_s > 0 else float("nan")
            g.speed_m_s = s.speed_m_s
            g.mean_cadence_steps_per_min = m.cadence_steps_per_min
            g.mean_step_length_m = m.mean_step_length_m
            g.mean_speed_m_s = m.mean_speed_m_s
            g.window_s = 10.0
            g.distance_m = m.distance_m
            self._out.append((TOPICS["metrics"], g))

    def _viz(self, k: int) -> None:
        # after tick k mjData's positions are those of t_k+1 and its sensors and the ground
        # reaction those of t_k; each message carries the stamp of what it holds
        p = self.plant
        stamp = stamp_of_tick(k, self.tns)
        js = JointState()
        js.header.stamp = stamp_of_tick(k + 1, self.tns)
        js.name = list(p.layout.joints)
        js.position = [float(p.data.qpos[a]) if a >= 0 else 0.0 for a in p.JQ]
        js.velocity = [float(p.data.qvel[a]) if a >= 0 else 0.0 for a in p.JD]
        js.effort = [float(t) for t in p.angles.qfrc_from_tau(p.tau_muscle + p.tau_limit)]
        self._out.append((TOPICS["joint_states"], js))
        for leg, topic in ((0, TOPICS["wrench_left"]), (1, TOPICS["wrench_right"])):
            w = WrenchStamped()
            w.header.stamp = stamp
            w.header.frame_id = "world"
            w.wrench.force.x, w.wrench.force.y, w.wrench.force.z = (float(x) for x in p.grf[leg])
            self._out.append((topic, w))

    def _markers(self, stamp) -> MarkerArray:
        p = self.plant
        pts = p.body_points()
        arr = MarkerArray()
        seg = Marker()
        seg.header.stamp, seg.header.frame_id = stamp, "world"
        seg.ns, seg.id, seg.type, seg.action = "segments", 0, Marker.LINE_LIST, Marker.ADD
        seg.scale.x = 0.03
        seg.color = ColorRGBA(r=0.45, g=0.55, b=0.7, a=1.0)
        chains = [("trunk_ref", "hip_l"), ("trunk_ref", "hip_r"), ("hip_l", "hip_r")]
        for leg in "lr":
            chains += [(f"hip_{leg}", f"knee_{leg}"), (f"knee_{leg}", f"ankle_{leg}"), (f"ankle_{leg}", f"heel_{leg}"),
                       (f"heel_{leg}", f"ball_{leg}"), (f"ball_{leg}", f"ankle_{leg}")]
        for a, b in chains:
            seg.points += [_pt(pts[a]), _pt(pts[b])]
        arr.markers.append(seg)
        mus = Marker()
        mus.header.stamp, mus.header.frame_id = stamp, "world"
        mus.ns, mus.id, mus.type, mus.action = "muscles", 1, Marker.LINE_LIST, Marker.ADD
        mus.scale.x = 0.012
        # schematic: a muscle as a line from the segment above its first joint to the segment
        # below its last, coloured by activation (blue 0 .. red 1)
        above = {"hip_flex": "trunk_ref", "hip_abd": "trunk_ref", "knee": "hip", "ankle": "knee"}
        below = {"hip_flex": "knee", "hip_abd": "knee", "knee": "ankle", "ankle": "ball"}
        n = len(p.params.muscles)
        for li, leg in enumerate("lr"):
            for k, m in enumerate(p.params.muscles):
                a = float(p.A[li * n + k])
                j0, j1 = m.joints[0].joint, m.joints[-1].joint
                prox = above[j0] if above[j0] == "trunk_ref" else f"{above[j0]}_{leg}"
                mus.points += [_pt(pts[prox]), _pt(pts[f"{below[j1]}_{leg}"])]
                c = ColorRGBA(r=a, g=0.2, b=1.0 - a, a=0.9)
                mus.colors += [c, c]
        arr.markers.append(mus)
        feet = Marker()
        feet.header.stamp, feet.header.frame_id = stamp, "world"
        feet.ns, feet.id, feet.type, feet.action = "feet", 2, Marker.SPHERE_LIST, Marker.ADD
        feet.scale.x = feet.scale.y = feet.scale.z = 0.04
        for leg in "lr":
            for pt in ("heel", "ball"):
                feet.points.append(_pt(pts[f"{pt}_{leg}"]))
                feet.colors.append(ColorRGBA(r=0.9, g=0.3, b=0.2, a=1.0))
        arr.markers.append(feet)
        return arr


def _pt(x) -> Point:
    return Point(x=float(x[0]), y=float(x[1]), z=float(x[2]))
