"""The running node graph: conduction delays per pathway, determinism, graph = in-process.

Delays are measured with fault injection: a node adds a step to one channel of one sample it
publishes (test_perturb_* parameters); the run is otherwise identical to an unperturbed one
(the graph is deterministic, checked below), so the first tick at which the receiver's recorded
output differs is when the step took effect there.
"""
import numpy as np
import pytest

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.inprocess_record import InProcessRecorder
from flexgait_bringup.recording import BagWriter
from flexgait_common.delays import Pathways

from conftest import TICK_S, Streams, first_difference, walking_parameters

pytestmark = pytest.mark.ros

DURATION_S = 0.25
T0 = 49            # tick of the injected step; left leg in stance (the run starts in S0)


@pytest.fixture(scope="module")
def baseline(tmp_path_factory):
    from conftest import GraphRun

    tmp = tmp_path_factory.mktemp("baseline")
    runs = []
    for i in range(2):
        r = GraphRun(tmp, f"base{i}", DURATION_S).start()
        r.wait()
        r.check_clean()
        runs.append(r)
    return runs


def test_two_graph_runs_give_identical_physics(baseline):
    a, b = (Streams(r.bag) for r in baseline)
    for topic in ("/afferent", "/efferent", "/descending"):
        x, y = a.array(topic), b.array(topic)
        assert len(x) == len(y) and len(x) >= DURATION_S / TICK_S - 2
        assert np.array_equal(x, y, equal_nan=True), f"{topic} differs between two identical runs"


def test_the_plant_publishes_whole_batches(graph, baseline):
    # the shortest loop through the plant (efferent 1 + spindle afferent 1 = 2 ticks, against
    # efferent 1 + descending 1 + ascending 1) bounds a batch of the plant, and the plant waits
    # for them (min_batch_ticks) even when its input comes one tick per message, as it does once a
    # graph has fallen into one-tick messages (forced here: the spinal cord publishes every tick
    # alone). Without the wait the plant answers each efferent tick with a one-tick batch and the
    # graph stays there, with three times the messages. Exceptions: the first tick (nothing before
    # it to batch with), the run's remainder, and a batch cut short by the 5 ms bound if a peer
    # stalls (a loaded CI machine): at most a tenth. Batching never changes the values.
    pw = Pathways.load()
    aff = int(pw.afferent_ticks(Streams(baseline[0].bag).al).min())
    loop = min(pw.efferent_ticks + aff, pw.efferent_ticks + pw.descending_ticks + pw.ascending_ticks)
    assert loop == 2
    r = graph("one_tick_cord", DURATION_S, overrides={"spinal_cord": {"max_batch_ticks": 1}}).start()
    r.wait()
    r.check_clean()
    got = Streams(r.bag)
    assert max(got.batches["/efferent"]) == 1
    for sizes in (got.batches["/afferent"], Streams(baseline[0].bag).batches["/afferent"]):
        assert max(sizes) == loop
        assert sum(n == loop for n in sizes) >= 0.9 * len(sizes), sizes
    base = Streams(baseline[0].bag)
    for topic in ("/afferent", "/efferent", "/descending"):
        assert np.array_equal(got.array(topic), base.array(topic), equal_nan=True), topic


def test_graph_and_inprocess_runner_are_bit_identical(baseline, tmp_path):
    runner = InProcessRunner(walking_parameters())
    w = BagWriter(tmp_path, run_id="inproc")
    runner.run(DURATION_S, recorder=InProcessRecorder(w, runner), stop_on_fall=False)
    w.close()
    g, ip = Streams(baseline[0].bag), Streams(w.path)
    for topic in ("/afferent", "/efferent", "/descending"):
        x, y = g.array(topic), ip.array(topic)
        n = min(len(x), len(y))
        assert n >= DURATION_S / TICK_S - 2
        assert np.array_equal(x[:n], y[:n], equal_nan=True), f"{topic}: graph and in-process runner differ"


def _perturbed(graph, name, node, index, delta, **kw):
    r = graph(name, DURATION_S, overrides={node: {"test_perturb_tick": T0, "test_perturb_index": int(index),
                                                  "test_perturb_delta": float(delta)}}, **kw).start()
    r.wait()
    r.check_clean()
    assert "test perturbation applied at tick" in r.log(node)
    return Streams(r.bag)


# the steps are large enough that G * step lifts the stance sum above its 0.01 floor (SOL's gain
# in the walking set is 2.9e-6 / N)
@pytest.mark.parametrize("muscle,group,step_n", [("GLU_l", "hip", 500.0), ("VAS_l", "knee", 500.0),
                                                 ("SOL_l", "ankle", 5000.0)])
def test_afferent_delay_by_muscle_group(graph, baseline, muscle, group, step_n):
    """A step in the stance leg's force signal of a compliant-leg muscle (positive force feedback
    S += G F(t - delay)) changes the spinal cord's output exactly one group delay later."""
    pw = Pathways.load()
    base = Streams(baseline[0].bag)
    al = base.al
    idx = al.force.start + al.layout.muscle(muscle)
    pert = _perturbed(graph, f"aff-{group}", "plant", idx, step_n)
    # the plant's own afferent stream carries the step at T0 (only there)
    da = first_difference(base.array("/afferent"), pert.array("/afferent"))
    assert da == T0
    de = first_difference(base.array("/efferent"), pert.array("/efferent"))
    assert de == T0 + pw.ticks(pw.delay_s("afferent")[group], group)


def test_afferent_delay_of_the_trunk(graph):
    """The trunk's roll rate reaches the stance leg's lateral balance (HAB/HAD) after the trunk
    roll's delay (15 + 2.5 ms in the original: one tick on the afferent link, the rest the cord's
    own delay line). The paper form of the spinal cord reads
    the delayed angular velocity itself, which no other node reads (the planner takes the trunk's
    orientation, the original form differentiates the roll angle), so only this pathway carries
    the step."""
    pw = Pathways.load()
    b = graph("trunk-base", DURATION_S, spinal_form="paper").start()
    b.wait()
    b.check_clean()
    base = Streams(b.bag)
    idx = base.al.trunk_angvel.start          # x: roll rate
    pert = _perturbed(graph, "aff-trunk", "plant", idx, 2.0, spinal_form="paper")
    assert first_difference(base.array("/afferent"), pert.array("/afferent")) == T0
    de = first_difference(base.array("/efferent"), pert.array("/efferent"))
    assert de == T0 + pw.ticks(pw.cord_delay_s("trunk_roll"), "trunk roll")


def test_ascending_delay(graph, baseline):
    """A step in the stance leg's knee angle reaches the planner one ascending delay later (the
    planner's heavy part runs every planner period; T0 + 1 is one of its ticks)."""
    pw = Pathways.load()
    base = Streams(baseline[0].bag)
    idx = base.al.phi.start + base.al.layout.joint("knee_l")
    pert = _perturbed(graph, "asc", "plant", idx, 0.2)
    dd = first_difference(base.array("/descending"), pert.array("/descending"))
    assert dd == T0 + pw.ascending_ticks


def test_descending_delay(graph, baseline):
    """A step in the stretch-reflex threshold of the stance SOL changes the spinal cord's output
    one descending delay later. The channel must be one whose reflex is active at T0: in the
    shipped walking set the stance SOL's is (a threshold 0.05 m higher or lower both change its
    stimulation at T0 + 1, in-process), the stance GLU's is not (only a lower threshold changes it
    at T0 + 1, a higher one at T0 + 2, through the threshold's filtered rate)."""
    pw = Pathways.load()
    base = Streams(baseline[0].bag)
    idx = base.dl.threshold.start + base.dl.layout.muscle("SOL_l")
    pert = _perturbed(graph, "desc", "supraspinal", idx, +0.05)
    assert first_difference(base.array("/descending"), pert.array("/descending")) == T0
    de = first_difference(base.array("/efferent"), pert.array("/efferent"))
    assert de == T0 + pw.descending_ticks


def test_efferent_delay(graph, baseline):
    """A step in the stimulation of VAS_l generated at T0 is applied by the plant at T0 + efferent
    delay, over the step to the next tick: the first afferent sample that differs is
    T0 + efferent delay + 1 (a sample holds the state at the start of its tick). The step is
    downwards: VAS_l is saturated at 1.0 around T0, and the plant clips stimulation to [0, 1]."""
    pw = Pathways.load()
    base = Streams(baseline[0].bag)
    idx = base.al.layout.muscle("VAS_l")
    pert = _perturbed(graph, "eff", "spinal_cord", idx, -0.3)
    assert first_difference(base.array("/efferent"), pert.array("/efferent")) == T0
    da = first_difference(base.array("/afferent"), pert.array("/afferent"))
    assert da == T0 + pw.efferent_ticks + 1
