#!/usr/bin/env python3
"""What one message costs the graph: encoding and decoding a signal batch (through rclpy's
message objects and through flexgait_common.cdr), and publishing and receiving its bytes between
processes with 0 to 3 subscribers.

  codecs      CPU us per batch of 3 ticks (the graph's batch), per message type
  transport   a publisher sends 3,000 AfferentSignals-sized byte messages (3 per ms, the graph's
              rate) to N raw subscribers (EventsExecutor, each in its own process); CPU us per
              publish and, in each subscriber, per message received

Usage: python bench/message_cost.py [--skip-transport]
The figures are CPU time (time.process_time) of the process concerned, on an otherwise idle machine.
"""
import argparse
import os
import subprocess
import sys
import time

import numpy as np

N_MSG = 3000


def codecs():
    from rclpy.serialization import deserialize_message, serialize_message

    from flexgait_sim.params import load_model
    from flexgait_sim.plant import Plant
    from flexgait_common.ros.ros_io import AfferentCodec, DescendingCodec, StimulationCodec
    from flexgait_common.signals import DescendingLayout

    p = Plant(load_model("human_3d"))
    dl = DescendingLayout(p.layout)
    rng = np.random.default_rng(0)
    print("| message (3 ticks) | bytes | encode, cdr [us] | decode, cdr [us] | encode, rclpy message [us] | decode, rclpy message [us] |")
    print("|---|---|---|---|---|---|")
    for c, size in ((AfferentCodec(p.afferent_layout, 0.001), p.afferent_layout.size),
                    (StimulationCodec(p.layout, 0.001), p.layout.n_muscles), (DescendingCodec(dl, 0.001), dl.size)):
        x = rng.random((3, size))
        b = c.encode(7, x)
        clock = time.process_time
        t = []
        for f in (lambda: c.encode(7, x), lambda: c.decode(b), lambda: serialize_message(c.to_msg(7, x)),
                  lambda: c.from_msg(deserialize_message(b, c.msg_type))):
            f()
            t0 = clock()
            for _ in range(N_MSG):
                f()
            t.append((clock() - t0) / N_MSG * 1e6)
        print(f"| {c.msg_type.__name__} | {len(b)} | {t[0]:.1f} | {t[1]:.1f} | {t[2]:.1f} | {t[3]:.1f} |")


def role_sub(seconds: float):
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node

    from flexgait_msgs.msg import AfferentSignals
    from flexgait_common.ros.qos import DATA_QOS

    rclpy.init()
    n = Node(f"cost_sub_{os.getpid()}")
    got = [0, 0.0]

    def cb(data):
        got[0] += 1

    n.create_subscription(AfferentSignals, "/bench/message_cost", cb, DATA_QOS, raw=True)
    ex = EventsExecutor()
    ex.add_node(n)
    t_end = time.monotonic() + seconds
    busy = 0.0
    while time.monotonic() < t_end and got[0] < N_MSG:
        c0 = time.process_time()
        ex.spin_once(timeout_sec=0.01)
        busy += time.process_time() - c0
    print(f"{got[0]} {busy / max(got[0], 1) * 1e6:.1f}", flush=True)


def role_pub(n_sub: int):
    import rclpy
    from rclpy.node import Node

    from flexgait_msgs.msg import AfferentSignals
    from flexgait_common.ros.qos import DATA_QOS

    rclpy.init()
    n = Node(f"cost_pub_{os.getpid()}")
    pub = n.create_publisher(AfferentSignals, "/bench/message_cost", DATA_QOS)
    data = b"\x00\x01\x00\x00" + bytes(2824)
    t_end = time.monotonic() + 20
    while pub.get_subscription_count() < n_sub and time.monotonic() < t_end:
        time.sleep(0.01)
    time.sleep(0.3)
    c0 = time.process_time()
    for i in range(N_MSG):
        pub.publish(data)
        if i % 3 == 2:
            time.sleep(0.001)
    print(f"{(time.process_time() - c0) / N_MSG * 1e6:.1f}", flush=True)
    time.sleep(0.5)


def transport():
    env = dict(os.environ, ROS_DOMAIN_ID=os.environ.get("FLEXGAIT_BENCH_DOMAIN", "91"))
    print("\n| subscribers | publish [CPU us] | receive, each subscriber [CPU us per message] | received |")
    print("|---|---|---|---|")
    for n_sub in range(4):
        subs = [subprocess.Popen([sys.executable, __file__, "--role", "sub"], env=env, stdout=subprocess.PIPE, text=True)
                for _ in range(n_sub)]
        pub = subprocess.run([sys.executable, __file__, "--role", "pub", "--n-sub", str(n_sub)], env=env,
                             capture_output=True, text=True, timeout=120)
        outs = [s.communicate(timeout=60)[0].split() for s in subs]
        recv = ", ".join(o[1] for o in outs) or "-"
        counts = ", ".join(o[0] for o in outs) or "-"
        print(f"| {n_sub} | {pub.stdout.strip()} | {recv} | {counts} of {N_MSG} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--role", choices=("pub", "sub"))
    ap.add_argument("--n-sub", type=int, default=0)
    ap.add_argument("--skip-transport", action="store_true")
    args = ap.parse_args()
    if args.role == "sub":
        return role_sub(15.0)
    if args.role == "pub":
        return role_pub(args.n_sub)
    codecs()
    if not args.skip_transport:
        transport()


if __name__ == "__main__":
    main()
