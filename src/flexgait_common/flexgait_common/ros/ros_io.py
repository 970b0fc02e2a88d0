"""Message-side helpers shared by the flexgait nodes and recorders: time stamps in ticks and the
codecs of the batched signal messages. It uses the generated message classes only, not rclpy
(topic names and types: flexgait_common.topics; QoS profiles: flexgait_common.ros.qos).

Time: every signal sample belongs to an integer control tick k (t = k * tick_s). Stamps are
builtin_interfaces/Time of exactly k * tick_ns nanoseconds, so a receiver recovers k exactly.
"""
from __future__ import annotations

import array

import numpy as np
from builtin_interfaces.msg import Time

from flexgait_common.cdr import BatchCdr
from flexgait_common.layout import Layout
from flexgait_common.signals import AfferentLayout, DescendingLayout


def tick_ns(tick_s: float) -> int:
    return int(round(tick_s * 1e9))


def stamp_of_tick(tick: int, tns: int) -> Time:
    ns = tick * tns
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def tick_of_stamp(stamp: Time, tns: int) -> int:
    ns = stamp.sec * 1_000_000_000 + stamp.nanosec
    k, rem = divmod(ns, tns)
    if rem:
        raise ValueError(f"stamp {ns} ns is not a whole number of {tns} ns ticks")
    return int(k)


def _to_array(values: np.ndarray, typecode: str = "d") -> array.array:
    a = array.array(typecode)
    a.frombytes(np.ascontiguousarray(values, dtype=np.float64 if typecode == "d" else np.uint8).tobytes())
    return a


class _BatchCodec:
    """What the three signal codecs share: their message type, tick and layout id, the batch header
    of their messages, and ``encode``/``decode`` through their ``cdr`` (flexgait_common.cdr.BatchCdr),
    the bytes the nodes publish and take from raw subscriptions."""

    cdr: BatchCdr

    def __init__(self, msg_type, layout: Layout, tick_s: float):
        self.msg_type = msg_type
        self.tick_s = tick_s
        self.tns = tick_ns(tick_s)
        self.layout_id = layout.layout_id

    def _new_msg(self, first_tick: int, n_samples: int):
        """A message of ``n_samples`` samples from ``first_tick`` on, with its header and batch
        fields (stamp, layout id, sample period, count) set; the caller fills the signals."""
        m = self.msg_type()
        m.header.stamp = stamp_of_tick(first_tick, self.tns)
        m.layout_id = self.layout_id
        m.sample_period_s = self.tick_s
        m.n_samples = n_samples
        return m

    def encode(self, first_tick: int, samples: np.ndarray) -> bytes:
        """The CDR bytes of ``to_msg(first_tick, samples)``, without building the message."""
        return self.cdr.encode(first_tick, samples)

    def decode(self, data: bytes) -> tuple[int, np.ndarray]:
        """``from_msg`` of the message whose CDR bytes are ``data``."""
        return self.cdr.decode(data)


def _columns(sl: slice) -> range:
    return range(sl.start, sl.stop)


class AfferentCodec(_BatchCodec):
    """AfferentSignals <-> afferent samples [n, AfferentLayout.size]."""

    FIELDS = (("muscle_length_m", "l_ce"), ("muscle_velocity_m_s", "v_ce"), ("muscle_force_n", "force"),
              ("joint_angle_rad", "phi"), ("joint_velocity_rad_s", "phidot"),
              ("joint_acceleration_rad_s2", "phiddot"), ("foot_load_n", "load"), ("trunk_position_m", "trunk_pos"),
              ("trunk_orientation", "trunk_quat"), ("trunk_velocity_m_s", "trunk_vel"),
              ("trunk_angular_velocity_rad_s", "trunk_angvel"), ("center_of_mass_m", "com"),
              ("center_of_pressure_m", "cop"))

    def __init__(self, al: AfferentLayout, tick_s: float):
        from flexgait_msgs.msg import AfferentSignals

        super().__init__(AfferentSignals, al.layout, tick_s)
        self.al = al
        fields = [(f, "f8", _columns(al.fields[c])) for f, c in self.FIELDS[:6]]
        fields += [("foot_contact", "bool", _columns(al.contact))]
        fields += [(f, "f8", _columns(al.fields[c])) for f, c in self.FIELDS[6:]]
        self.cdr = BatchCdr("AfferentSignals", al.layout, tick_s, self.tns, fields, al.size)

    def to_msg(self, first_tick: int, samples: np.ndarray):
        samples = np.atleast_2d(samples)
        m = self._new_msg(first_tick, samples.shape[0])
        for fname, field in self.FIELDS:
            setattr(m, fname, _to_array(samples[:, self.al.fields[field]].ravel()))
        m.foot_contact = _to_array(samples[:, self.al.contact].ravel() > 0.5, "B")
        return m

    def from_msg(self, m) -> tuple[int, np.ndarray]:
        self.al.layout.check(m.layout_id, "AfferentSignals")
        n = m.n_samples
        out = np.empty((n, self.al.size))
        for fname, field in self.FIELDS:
            sl = self.al.fields[field]
            out[:, sl] = np.frombuffer(getattr(m, fname), dtype=np.float64).reshape(n, sl.stop - sl.start)
        out[:, self.al.contact] = np.frombuffer(bytes(m.foot_contact), dtype=np.uint8).reshape(n, 2)
        return tick_of_stamp(m.header.stamp, self.tns), out


class StimulationCodec(_BatchCodec):
    def __init__(self, layout: Layout, tick_s: float):
        from flexgait_msgs.msg import MuscleStimulation

        super().__init__(MuscleStimulation, layout, tick_s)
        self.layout = layout
        self.cdr = BatchCdr("MuscleStimulation", layout, tick_s, self.tns,
                            [("stimulation", "f8", range(layout.n_muscles))], layout.n_muscles)

    def to_msg(self, first_tick: int, samples: np.ndarray):
        samples = np.atleast_2d(samples)
        m = self._new_msg(first_tick, samples.shape[0])
        m.stimulation = _to_array(samples.ravel())
        return m

    def from_msg(self, m) -> tuple[int, np.ndarray]:
        self.layout.check(m.layout_id, "MuscleStimulation")
        x = np.frombuffer(m.stimulation, dtype=np.float64).reshape(m.n_samples, self.layout.n_muscles)
        return tick_of_stamp(m.header.stamp, self.tns), x.copy()


class DescendingCodec(_BatchCodec):
    def __init__(self, dl: DescendingLayout, tick_s: float):
        from flexgait_msgs.msg import DescendingCommand

        super().__init__(DescendingCommand, dl.layout, tick_s)
        self.dl = dl
        self.cdr = BatchCdr("DescendingCommand", dl.layout, tick_s, self.tns,
                            [("threshold_m", "f8", _columns(dl.threshold)),
                             ("threshold_rate_m_s", "f8", _columns(dl.threshold_rate)),
                             ("stance_hip_reference_rad", "f8", _columns(dl.hip_ref)),
                             ("leg_phase", "round", _columns(dl.phase))],
                            dl.size)

    def to_msg(self, first_tick: int, samples: np.ndarray):
        samples = np.atleast_2d(samples)
        dl = self.dl
        m = self._new_msg(first_tick, samples.shape[0])
        m.threshold_m = _to_array(samples[:, dl.threshold].ravel())
        m.threshold_rate_m_s = _to_array(samples[:, dl.threshold_rate].ravel())
        m.stance_hip_reference_rad = _to_array(samples[:, dl.hip_ref].ravel())
        m.leg_phase = _to_array(np.rint(samples[:, dl.phase]).ravel(), "B")
        return m

    def from_msg(self, m) -> tuple[int, np.ndarray]:
        dl = self.dl
        dl.layout.check(m.layout_id, "DescendingCommand")
        n, nm = m.n_samples, dl.layout.n_muscles
        out = np.empty((n, dl.size))
        out[:, dl.threshold] = np.frombuffer(m.threshold_m, dtype=np.float64).reshape(n, nm)
        out[:, dl.threshold_rate] = np.frombuffer(m.threshold_rate_m_s, dtype=np.float64).reshape(n, nm)
        out[:, dl.hip_ref] = np.frombuffer(m.stance_hip_reference_rad, dtype=np.float64).reshape(n, 2)
        out[:, dl.phase] = np.frombuffer(bytes(m.leg_phase), dtype=np.uint8).reshape(n, 2)
        return tick_of_stamp(m.header.stamp, self.tns), out
