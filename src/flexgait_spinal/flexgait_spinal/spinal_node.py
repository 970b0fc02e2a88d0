"""``spinal_cord`` node: the spinal cord (flexgait_spinal.cord.SpinalCord) as a ROS 2 node.

Subscribes /afferent (AfferentSignals) and /descending (DescendingCommand), applies each
pathway's conduction delay to the samples' stamps (the pathway table; delays are exposed as
parameters), publishes /efferent (MuscleStimulation) in batches. It computes a tick as soon as
the delayed inputs of that tick are there. Before t = 0 its delay lines return the latched
/afferent/initial and /descending/initial samples.

    ros2 run flexgait_spinal spinal_cord --ros-args -p form:=original
"""
from __future__ import annotations

from flexgait_common.delays import Pathways
from flexgait_common.ros.node_base import BatchingNode, run_node
from flexgait_common.ros.qos import DATA_QOS, LATCHED_QOS
from flexgait_common.ros.ros_io import AfferentCodec, DescendingCodec, StimulationCodec
from flexgait_common.topics import TOPICS
from flexgait_sim.params import load_model

from .cord import SpinalCord
from .parameters import SpinalParameters


class SpinalNode(BatchingNode):
    def __init__(self):
        super().__init__("spinal_cord")
        dp = self.declare_parameter
        dp("parameters", "reference")
        dp("form", "original")
        dp("max_batch_ticks", 50)
        pw = Pathways.load()
        # the delays of this node's input pathways, as parameters (defaults: the pathway table):
        # ROS parameter name -> the table's name of the delay
        inputs = {f"afferent_delay_{grp}_s": f"afferent.{grp}" for grp in pw.delay_s("afferent")}
        inputs["afferent_delay_trunk_s"] = "afferent.trunk"
        inputs["descending_delay_s"] = "descending"
        table = pw.delays()
        for param, name in inputs.items():
            dp(param, table[name])
        g = lambda n: self.get_parameter(n).value  # noqa: E731
        pw = pw.with_delays({name: float(g(param)) for param, name in inputs.items()})
        self.pathways = pw
        self.params = load_model(**self.declare_model())
        sp = SpinalParameters.load(g("parameters"))
        self.cord = SpinalCord(self.params, sp, pw, form=str(g("form")))
        self.tick_s = pw.tick_s
        # load (or compile) the cord's kernels now, before the node goes live
        al, dl = self.cord.afferent_layout, self.cord.descending_layout
        s0 = al.empty()
        s0[al.trunk_quat.start] = 1.0
        d0 = dl.empty()
        self.cord.reset(s0, d0)
        self.cord.step(0)
        self.max_batch = max(1, int(g("max_batch_ticks")))
        self.end_tick = int(round(self.duration_s / self.tick_s)) if self.duration_s > 0 else None
        self.aff = AfferentCodec(self.cord.afferent_layout, self.tick_s)
        self.desc = DescendingCodec(self.cord.descending_layout, self.tick_s)
        self.stim = StimulationCodec(self.aff.al.layout, self.tick_s)
        self.out_codec, self.out_width = self.stim, self.aff.al.layout.n_muscles
        self.initial_aff = None
        self.initial_desc = None
        self.started = False
        self.next_tick = 0
        self.pub = self.create_publisher(self.stim.msg_type, TOPICS["efferent"], DATA_QOS)
        self.require_subscribers(self.pub, 1)       # the plant
        # raw: the signal batches arrive as CDR bytes and are read with numpy (flexgait_common.cdr)
        self.create_subscription(self.aff.msg_type, TOPICS["afferent"] + "/initial", self._on_aff0, LATCHED_QOS, raw=True)
        self.create_subscription(self.desc.msg_type, TOPICS["descending"] + "/initial", self._on_desc0, LATCHED_QOS,
                                 raw=True)
        self._pending_aff = []
        self._pending_desc = []
        self.create_subscription(self.aff.msg_type, TOPICS["afferent"], self._on_aff, DATA_QOS, raw=True)
        self.create_subscription(self.desc.msg_type, TOPICS["descending"], self._on_desc, DATA_QOS, raw=True)

    def _on_aff0(self, msg) -> None:
        self.initial_aff = self.aff.decode(msg)[1][0]
        self._try_start()

    def _on_desc0(self, msg) -> None:
        self.initial_desc = self.desc.decode(msg)[1][0]
        self._try_start()

    def _try_start(self) -> None:
        if self.started or self.initial_aff is None or self.initial_desc is None:
            return
        self.cord.reset(self.initial_aff, self.initial_desc)
        self.started = True
        for k0, x in self._pending_aff:
            self.cord.push_afferent(k0, x)       # the whole batch (n, size), checked once
        for k0, x in self._pending_desc:
            self.cord.push_descending(k0, x)
        self._pending_aff, self._pending_desc = [], []

    def _on_aff(self, msg) -> None:
        self.take_batch(self.aff.decode(msg), self.cord.push_afferent, self._pending_aff)

    def _on_desc(self, msg) -> None:
        self.take_batch(self.desc.decode(msg), self.cord.push_descending, self._pending_desc)

    def ready_until(self) -> int:
        return self.cord.ready_until()

    def compute(self, first: int, out) -> None:
        for i in range(out.shape[0]):
            out[i] = self.cord.step(first + i)

    def finish(self) -> None:
        pass


def main(args=None) -> int:
    return run_node(SpinalNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
