#!/usr/bin/env python3
"""Write speed of flexgait's BagWriter (and read speed of BagReader) on plant-like streams.

    source ros2_ws/env.sh && python bench/bag_write.py            # 20 s of simulated data
    python bench/bag_write.py --seconds 60 --repeat 3

Streams (the human_3d model: 22 muscles, 8 joints, nq 15, nv 14), all at 1 kHz of simulated
time unless --batch groups samples: /afferent (AfferentSignals), /body_state (BodyState),
/efferent (MuscleStimulation), /descending (DescendingCommand). The signals are smooth
(sines plus small noise), like simulated data, so compression ratios are realistic. Messages
are serialized before the clock starts for the "CDR bytes" rows (what a recorder with raw
subscriptions writes); the "ROS objects" row times serialization too. The rosbags writer on
the same bytes is the reference (shared/reference/ROS_ON_PIP.md quotes ~104 k msg/s for it).
"""
from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

N_MUSCLES, N_JOINTS, NQ, NV = 22, 8, 15, 14


def make_messages(seconds: float, batch: int, seed: int = 0):
    """(topic, log_time_ns, ROS message) in time order: 4 streams of 1 kHz samples in batches."""
    from flexgait_msgs.msg import AfferentSignals, BodyState, DescendingCommand, MuscleStimulation

    rng = np.random.default_rng(seed)
    dt = 1e-3
    n_msgs = int(seconds / dt / batch)
    phase = rng.uniform(0, 2 * np.pi, 256)
    out = []
    for k in range(n_msgs):
        t = k * batch * dt
        ts = t + dt * np.arange(batch)[:, None]

        def sig(n, scale=1.0, off=0):
            return (scale * np.sin(2 * np.pi * 1.0 * ts + phase[off:off + n])
                    + 1e-3 * rng.standard_normal((batch, n))).ravel()
        stamp = (int(t), int(round((t - int(t)) * 1e9)))
        a = AfferentSignals(layout_id="bench", sample_period_s=dt, n_samples=batch)
        a.muscle_length_m = sig(N_MUSCLES, 0.05)
        a.muscle_velocity_m_s = sig(N_MUSCLES, 0.3, 22)
        a.muscle_force_n = sig(N_MUSCLES, 800.0, 44)
        a.joint_angle_rad = sig(N_JOINTS, 0.5, 66)
        a.joint_velocity_rad_s = sig(N_JOINTS, 3.0, 74)
        a.joint_acceleration_rad_s2 = sig(N_JOINTS, 30.0, 82)
        a.foot_contact = (np.arange(2 * batch) % 3 == 0).astype(np.uint8).tolist()
        a.foot_load_n = sig(2, 600.0, 90)
        for name, n, off in [("trunk_position_m", 3, 92), ("trunk_orientation", 4, 95),
                             ("trunk_velocity_m_s", 3, 99), ("trunk_angular_velocity_rad_s", 3, 102),
                             ("center_of_mass_m", 3, 105), ("center_of_pressure_m", 3, 108)]:
            setattr(a, name, sig(n, 1.0, off))
        b = BodyState(model_digest="bench", sample_period_s=dt, n_samples=batch, nq=NQ, nv=NV, layout_id="bench")
        b.qpos, b.qvel = sig(NQ, 1.0, 111), sig(NV, 2.0, 126)
        b.activation = sig(N_MUSCLES, 0.5, 140)
        b.ground_reaction_n = sig(6, 600.0, 162)
        b.foot_contact = a.foot_contact
        e = MuscleStimulation(layout_id="bench", sample_period_s=dt, n_samples=batch)
        e.stimulation = sig(N_MUSCLES, 0.5, 168)
        d = DescendingCommand(layout_id="bench", sample_period_s=dt, n_samples=batch)
        d.threshold_m, d.threshold_rate_m_s = sig(N_MUSCLES, 0.05, 190), sig(N_MUSCLES, 0.1, 212)
        d.stance_hip_reference_rad = sig(2, 0.2, 234)
        d.leg_phase = [k % 3, (k + 1) % 3] * batch
        for m in (a, b, e, d):
            m.header.stamp.sec, m.header.stamp.nanosec = stamp
        log = int(round(t * 1e9))
        out += [("/afferent", log, a), ("/body_state", log, b), ("/efferent", log, e), ("/descending", log, d)]
    return out


TYPES = {"/afferent": "flexgait_msgs/msg/AfferentSignals", "/body_state": "flexgait_msgs/msg/BodyState",
         "/efferent": "flexgait_msgs/msg/MuscleStimulation", "/descending": "flexgait_msgs/msg/DescendingCommand"}


def time_flexgait(msgs, tmp: Path, compression, objects: bool = False):
    from flexgait_bringup.recording import BagWriter

    t0 = time.perf_counter()
    w = BagWriter(tmp, compression=compression)
    for topic, type_name in TYPES.items():
        w.add_topic(topic, type_name)
    for topic, log, data in msgs:
        w.write(topic, log, data)
    t1 = time.perf_counter()
    w.close()  # last chunk, summary, and an fsync of the whole file
    return time.perf_counter() - t0, t1 - t0, w.mcap_path


def time_rosbags(msgs, tmp: Path):
    from rosbags.rosbag2 import StoragePlugin, Writer

    from flexgait_bringup.recording import definitions
    t0 = time.perf_counter()
    with Writer(tmp / "rosbags_bag", version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conns = {t: w.add_connection(t, ty, msgdef=definitions.message_definition(ty),
                                     rihs01=definitions.type_hash(ty)) for t, ty in TYPES.items()}
        for topic, log, data in msgs:
            w.write(conns[topic], log, data)
        t1 = time.perf_counter()
    return time.perf_counter() - t0, t1 - t0, next((tmp / "rosbags_bag").glob("*.mcap"))


def time_read(path: Path, deserialize: bool):
    from flexgait_bringup.recording import BagReader

    t0 = time.perf_counter()
    n = 0
    with BagReader(path) as r:
        it = r.messages() if deserialize else r.raw_messages()
        for _ in it:
            n += 1
    return time.perf_counter() - t0, n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds of data (default 20)")
    ap.add_argument("--batch", type=int, default=1, help="samples per message (default 1: 1 kHz messages)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per row; the median is shown (default 3)")
    args = ap.parse_args()

    from rclpy.serialization import serialize_message

    from flexgait_bringup.recording.definitions import message_class
    from flexgait_common.cdr import cdr_length

    objs = make_messages(args.seconds, args.batch)
    cdr = []
    for topic, log, m in objs:
        raw = serialize_message(m)
        cdr.append((topic, log, raw[:cdr_length(raw, TYPES[topic], message_class)]))
    payload = sum(len(d) for _, _, d in cdr)
    n = len(cdr)
    print(f"{n} messages, {payload / 1e6:.1f} MB of CDR ({payload / n:.0f} B/message), "
          f"{args.seconds:g} s of simulated time, batch {args.batch}; median of {args.repeat} runs")
    print("k msg/s and MB/s: from opening to closed; 'loop' the same without close() (flexgait's close")
    print("fsyncs the file, rosbags' does not); x real time: simulated seconds recorded per wall second")
    print(f"{'writer':<36}{'k msg/s':>8}{'MB/s':>7}{'loop MB/s':>10}{'close s':>8}{'file MB':>8}{'ratio':>6}"
          f"{'x real':>7}")
    rows = [("flexgait, CDR bytes, zstd", lambda d: time_flexgait(cdr, d, "zstd")),
            ("flexgait, CDR bytes, lz4", lambda d: time_flexgait(cdr, d, "lz4")),
            ("flexgait, CDR bytes, uncompressed", lambda d: time_flexgait(cdr, d, None)),
            ("flexgait, ROS objects, zstd", lambda d: time_flexgait(objs, d, "zstd")),
            ("rosbags 0.11.9, CDR bytes, uncompr.", lambda d: time_rosbags(cdr, d))]
    keep = None
    for label, fn in rows:
        times, loops, size = [], [], 0
        for _ in range(args.repeat):
            d = Path(tempfile.mkdtemp(prefix="fg_bench_"))
            try:
                dt, dloop, path = fn(d)
                times.append(dt)
                loops.append(dloop)
                size = path.stat().st_size
                if label.startswith("flexgait, CDR bytes, zstd") and keep is None:
                    keep = Path(tempfile.mkdtemp(prefix="fg_bench_keep_"))
                    shutil.copytree(path.parent, keep / "bag")
            finally:
                shutil.rmtree(d, ignore_errors=True)
        t, tl = statistics.median(times), statistics.median(loops)
        print(f"{label:<36}{n / t / 1e3:>8.1f}{payload / t / 1e6:>7.1f}{payload / tl / 1e6:>10.1f}"
              f"{t - tl:>8.2f}{size / 1e6:>8.2f}{payload / size:>6.2f}{args.seconds / t:>7.0f}")
    try:
        for label, deser in (("BagReader.raw_messages", False), ("BagReader.messages (deserialized)", True)):
            t, count = time_read(keep / "bag", deser)
            print(f"{label:<36}{count / t / 1e3:>8.1f}{payload / t / 1e6:>7.1f}")
    finally:
        shutil.rmtree(keep, ignore_errors=True)


if __name__ == "__main__":
    main()
