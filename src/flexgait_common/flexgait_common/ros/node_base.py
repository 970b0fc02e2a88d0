"""The common shell of the three model nodes: parameters, the pump loop, pacing, shutdown.

A model node holds one core and its input delay lines. Its loop alternates between taking
every message that has arrived (pushing samples into the delay lines) and computing as many
ticks as those inputs allow, publishing the results in one batch. Nothing waits on a
lock-step: the conduction delays are the lookahead (docs/TIMING.md). This module imports rclpy.
"""
from __future__ import annotations

import json
import os
import signal
import sys
import time

import numpy as np
import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from .heartbeat import HeartbeatMonitor


def make_executor():
    """The C++ events executor (rclpy.experimental): about 150 us less per callback than the Python
    executor (ROS_ON_PIP.md), which is most of a tick's cost in the graph. FLEXGAIT_EXECUTOR=single
    selects rclpy's SingleThreadedExecutor instead."""
    if os.environ.get("FLEXGAIT_EXECUTOR", "events") == "single":
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor

    return EventsExecutor()


class ModelNode(Node):
    """Base class: subclasses implement ``advance() -> bool`` (did anything) and may set
    ``self.done`` when their run is over."""

    def __init__(self, name: str, **kwargs):
        super().__init__(name, **kwargs)
        self.declare_parameter("duration_s", 0.0)
        self.declare_parameter("peers", [""])
        # finish once every node named here reports done (the plant ends a run with a duration;
        # without this a node started by hand with `ros2 run` would wait for Ctrl-C)
        self.declare_parameter("stop_with", [""])
        self.declare_parameter("heartbeat_timeout_s", 1.0)
        self.declare_parameter("recorded", False)
        # fault injection for tests of the conduction delays: add test_perturb_delta to channel
        # test_perturb_index of the sample of tick test_perturb_tick in this node's data output
        # (the plant's /afferent, the spinal cord's /efferent, the planner's /descending)
        self.declare_parameter("test_perturb_tick", -1)
        self.declare_parameter("test_perturb_index", 0)
        self.declare_parameter("test_perturb_delta", 0.0)
        self.duration_s = float(self.get_parameter("duration_s").value)
        self.peers = [p for p in self.get_parameter("peers").value if p]
        self.stop_with = [p for p in self.get_parameter("stop_with").value if p]
        self.heartbeat = HeartbeatMonitor(self, name, timeout_s=float(self.get_parameter("heartbeat_timeout_s").value),
                                          on_lost=self._peer_lost)
        self.recorded = bool(self.get_parameter("recorded").value)
        self.done = False
        self.failed = None
        self._outputs: list = []          # (publisher, subscribers it must have before data flows)
        self._outputs_ready = False
        self.executor_ = make_executor()
        self.executor_.add_node(self)

    def _peer_lost(self, peer: str) -> None:
        # a peer that died cannot send what this node waits for: report and stop
        if not self.done and peer in self.peers:
            self.failed = f"peer node '{peer}' died or stopped responding"
            self.get_logger().error(self.failed)
            self.heartbeat.state = self.heartbeat.msg_type.STATE_ERROR
            self.heartbeat.detail = self.failed

    def publish(self, publisher, msg) -> None:
        """Publish, and let the heartbeat monitor check at once when the call held this thread
        up: Fast DDS's shared-memory transport can block a publish for 1 s per message to a
        reader whose process was killed mid-read (measured: docs/TIMING.md, "A node dies")."""
        t0 = time.monotonic()
        publisher.publish(msg)
        self.heartbeat.note_slow_call(time.monotonic() - t0)

    def perturb(self, first_tick: int, samples) -> None:
        """Apply the configured test perturbation to a batch of outgoing samples, in place."""
        k = int(self.get_parameter("test_perturb_tick").value)
        if k < first_tick or k >= first_tick + samples.shape[0]:
            return
        samples[k - first_tick, int(self.get_parameter("test_perturb_index").value)] += float(
            self.get_parameter("test_perturb_delta").value)
        self.get_logger().warn(f"test perturbation applied at tick {k}")

    def require_subscribers(self, publisher, count: int) -> None:
        """Hold this node's data back until ``publisher`` has ``count`` matched subscribers (+1 when
        the run is recorded): samples published before a subscriber matches are lost, and a gap
        would stall the receiver's delay line."""
        self._outputs.append((publisher, count + (1 if self.recorded else 0)))

    def outputs_ready(self) -> bool:
        if not self._outputs_ready:
            self._outputs_ready = all(p.get_subscription_count() >= n for p, n in self._outputs)
            if self._outputs_ready:
                self.get_logger().info("outputs matched: data flows")
        return self._outputs_ready

    def report_running(self) -> None:
        """Heartbeat state RUNNING from now on: this node has its initial inputs and its outputs
        have matched their subscribers, so what it is sent will flow on at once. The plant starts
        simulated time only when every peer says so (before, it started on seeing the peers'
        heartbeats, and a peer still waiting for a subscriber to match held the run for up to 2 s,
        which realtime pace then carried as a lag)."""
        if self.heartbeat.state == self.heartbeat.msg_type.STATE_STARTING:
            self.heartbeat.state = self.heartbeat.msg_type.STATE_RUNNING

    def declare_model(self) -> dict:
        """Declare the parameters naming the body every model node computes with: ``model`` (a
        model name or parameter file) and ``sagittal`` (its sagittal-plane variant); their values
        as the keyword arguments of flexgait_sim.params.load_model."""
        self.declare_parameter("model", "human_3d")
        self.declare_parameter("sagittal", False)
        return {"name_or_path": str(self.get_parameter("model").value),
                "sagittal": bool(self.get_parameter("sagittal").value)}

    def advance(self) -> bool:  # pragma: no cover - abstract
        raise NotImplementedError

    def idle_wait(self, ex) -> None:
        """What the loop does when the last round found no work: wait for the next event (at
        most 2 ms, so that the loop's own checks keep running)."""
        ex.spin_once(timeout_sec=0.002)

    def spin_until_done(self) -> int:
        ex = self.executor_
        idle = 0
        # CPU time of this process in the executor (receiving, callbacks, timers) and in advance()
        # (the cores and publishing), for the graph benchmark's profile (bench/graph_speed.py)
        cpu_spin = cpu_advance = 0.0
        clock = time.process_time
        cpu0 = clock()
        while rclpy.ok() and not self.done:
            # take what has arrived without blocking, then compute; block briefly only when idle
            c0 = clock()
            if idle == 0:
                ex.spin_once(timeout_sec=0.0)
            else:
                self.idle_wait(ex)
            c1 = clock()
            worked = self.advance()
            cpu_advance += clock() - c1
            cpu_spin += c1 - c0
            idle = 0 if worked else idle + 1
            if self.failed:
                break
            if not worked and self.stop_with and all(
                    self.heartbeat.peer_state.get(p) == self.heartbeat.msg_type.STATE_DONE for p in self.stop_with):
                self.done = True
                self.stop_reason = f"{', '.join(self.stop_with)} done"
                self.get_logger().info(f"{self.get_name()}: run over ({self.stop_reason})")
        self.get_logger().info(f"cpu: {clock() - cpu0:.3f} s in the run loop, {cpu_advance:.3f} s of it in advance() "
                               f"(cores, publishing), {cpu_spin:.3f} s in the executor (receiving, callbacks)")
        if not self.failed:
            self.heartbeat.state = self.heartbeat.msg_type.STATE_DONE
        # keep answering (heartbeats, latched topics) for a moment so that peers see the end
        end = time.monotonic() + 0.3
        while rclpy.ok() and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        return 1 if self.failed else 0


class BatchingNode(ModelNode):
    """A node between the others (the spinal cord, the planner): once ``started`` (its initial
    inputs are in) it computes every tick its delayed inputs allow, at most ``max_batch`` ticks at
    a time from ``next_tick`` on and none after ``end_tick`` (None: no end), and publishes each
    batch as one message of ``out_codec`` (``out_width`` values a tick) on ``pub``. Subclasses set
    these and ``tick_s``, and implement ``ready_until()`` (the last tick the inputs allow) and
    ``compute(first, out)`` (the ticks first ... into the rows of ``out``)."""

    def inputs_complete(self) -> bool:
        """Whatever else must have arrived before the node computes (by default nothing)."""
        return True

    def take_batch(self, batch: tuple, push, pending: list) -> None:
        """A received batch (first tick, samples): ``push(first, samples)`` once the node has
        started, before that kept in ``pending`` for the start to push."""
        if self.started:
            push(*batch)
        else:
            pending.append(batch)

    def advance(self) -> bool:
        if not self.started or not self.outputs_ready() or not self.inputs_complete():
            return False
        self.report_running()
        limit = min(self.ready_until(), self.next_tick + self.max_batch - 1)
        if self.end_tick is not None:
            limit = min(limit, self.end_tick)
        if self.next_tick > limit:
            return False
        first = self.next_tick
        out = np.empty((limit - first + 1, self.out_width))
        self.compute(first, out)
        self.next_tick = limit + 1
        self.perturb(first, out)
        self.publish(self.pub, self.out_codec.encode(first, out))
        self.heartbeat.sim_time_s = self.next_tick * self.tick_s
        return True


def run_node(factory, args=None) -> int:
    """Create the node, spin it, and turn SIGINT/SIGTERM/SIGHUP into a clean shutdown (SIGTERM is
    also what a node started by the graph launcher gets when the launcher dies: the parent-death
    signal; SIGHUP, a node run by hand whose terminal closes)."""
    import faulthandler

    faulthandler.register(signal.SIGUSR1, all_threads=True)   # `kill -USR1 <pid>` dumps the stacks
    rclpy.init(args=args if args is not None else sys.argv)
    node = None
    code = 0

    def _stop(signum, frame):
        if node is not None:
            node.done = True
            node.stop_reason = signal.Signals(signum).name

    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, _stop)
    prof_dir = os.environ.get("FLEXGAIT_PROFILE_DIR")   # developers: cProfile each node into this folder
    prof = None
    if prof_dir:
        import cProfile

        prof = cProfile.Profile()
    try:
        node = factory()
        if prof:
            prof.enable()
        code = node.spin_until_done()
        if prof:
            prof.disable()
            prof.dump_stats(os.path.join(prof_dir, f"{node.get_name()}.prof"))
        node.finish()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as exc:  # a clear message and a non-zero exit instead of a bare traceback
        print(f"[{getattr(node, 'get_name', lambda: 'node')()}] error: {exc}", file=sys.stderr)
        import traceback

        traceback.print_exc()
        code = 2
    finally:
        if node is not None:
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code


def summary_line(**kw) -> str:
    return json.dumps(kw, default=float)
