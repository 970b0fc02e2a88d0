"""The graph launcher: the node set as separate processes, what `ros2 launch` would do here.

    with GraphLauncher(work_dir, parameters, duration_s=30, pace="fast", bag_dir=bags, run_id=rid) as g:
        g.start(schedule)               # recorder, plant, spinal_cord, supraspinal; the schedule's
                                        # GaitCommand messages (apply_at_s) reach the planner first
        g.send_schedule(later)          # more commands while it runs (they apply when they arrive)
        result = g.wait()               # until the plant's run is over, a node dies, or Ctrl-C

Each node's stdout/stderr go to <node>.log in :attr:`GraphLauncher.logs_dir`: <work_dir>/logs for
a run that is not recorded; for a recorded one, <bag_dir>/<run_id>/logs as soon as the recorder has
made the bag folder (until then <bag_dir>/.<run_id>-logs, renamed into it: same file system, so
the open logs go on being written), so that the logs are in the bag also when the launcher is
killed or crashes. The recorder writes <bag_dir>/<run_id>/. A node that dies (any exit while the
run is on) is reported by name and the others are stopped; ``wait`` then returns with
``ok=False``. Every process inherits the environment, so DDS stays where env.sh put it
(ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, the run's ROS_DOMAIN_ID).

Ending (docs/RECORDING.md, "Stopping a run"): each node runs in a session and process group of
its own (so that a terminal's Ctrl-C or hang-up reaches the launcher only, which stops them in
order), and each is started with the Linux parent-death signal set to SIGTERM, so that a node never
outlives its launcher, whatever ends it (SIGKILL, a crash). With ``handle_signals`` the launcher
turns SIGINT, SIGTERM and SIGHUP into a clean stop of every node (the recorder finalizes its
bag); it sets those handlers explicitly, so a launcher started with SIGINT ignored (a background
job of a script) still stops on SIGINT.
"""
from __future__ import annotations

import ctypes
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field

from flexgait_common.ros.shm_hygiene import remove_stale_segments

from .parameter_set import ParameterSet
from .warmup import ensure_warm

NODES = {  # name -> (package, executable)
    "recorder": ("flexgait_bringup", "recorder"),
    "plant": ("flexgait_sim", "plant"),
    "spinal_cord": ("flexgait_spinal", "spinal_cord"),
    "supraspinal": ("flexgait_supraspinal", "supraspinal"),
    "live": ("flexgait_bringup", "live"),
}
# nodes started as `python -m MODULE` (this interpreter, whatever the install): the live bridge is
# optional and pure Python, and this way a source checkout runs its own code
MODULE_NODES = {"live": "flexgait_bringup.live.bridge_node"}
LIVE_DEFAULTS = {"host": "127.0.0.1", "port": 8765, "http_port": 8766}


def executable(package: str, name: str) -> str:
    """The installed node executable, found like `ros2 run` does (ament index, lib/<package>)."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        prefix = get_package_prefix(package)
    except PackageNotFoundError:
        raise FileNotFoundError(f"package '{package}' is not installed (source ros2_ws/env.sh after "
                                f"ros2_ws/setup.sh)") from None
    path = pathlib.Path(prefix) / "lib" / package / name
    if not path.exists():
        raise FileNotFoundError(f"no executable '{name}' in package '{package}' ({path})")
    return str(path)


def _params_yaml(node: str, params: dict) -> str:
    """A ROS 2 parameters file for one node (what `--params-file` reads)."""
    import yaml

    clean = {}
    for k, v in params.items():
        if isinstance(v, (list, tuple)):
            v = [float(x) if not isinstance(x, str) else x for x in v] or [""]
        elif hasattr(v, "item"):
            v = v.item()
        clean[k] = v
    return yaml.safe_dump({node: {"ros__parameters": clean}}, sort_keys=False)


# the signals that stop a launcher cleanly (with handle_signals)
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
# what a node gets when its launcher dies: the nodes turn SIGTERM into a clean shutdown
PARENT_DEATH_SIGNAL = signal.SIGTERM
_PR_SET_PDEATHSIG = 1
try:
    _libc = ctypes.CDLL(None, use_errno=True) if sys.platform.startswith("linux") else None
    _prctl = _libc.prctl if _libc is not None else None
except (OSError, AttributeError):      # pragma: no cover - not glibc/musl
    _prctl = None


def _child_setup(launcher_pid: int):
    """What runs in the child between fork and exec: the parent-death signal, then a check that
    the launcher is still there (it may have died before the signal was armed)."""

    def setup():
        if _prctl is not None:
            _prctl(_PR_SET_PDEATHSIG, int(PARENT_DEATH_SIGNAL), 0, 0, 0)
        if os.getppid() != launcher_pid:
            os._exit(70)

    return setup


def _death(name: str, code: int) -> str:
    if code < 0:
        try:
            sig = signal.Signals(-code).name
        except ValueError:
            sig = f"signal {-code}"
        return f"node '{name}' died (killed by {sig})"
    return f"node '{name}' died (exit code {code})"


@dataclass
class GraphResult:
    """How a run of the node graph ended: ``ok`` with every node exiting 0 (``message`` says why
    not), the plant's run summary (its summary file: gait measures, fall), each node's exit code,
    the bag folder (None without recording) and the wall time from launch to the nodes' exit [s]."""
    ok: bool
    message: str
    summary: dict = field(default_factory=dict)
    exit_codes: dict = field(default_factory=dict)
    bag: pathlib.Path | None = None
    wall_s: float = 0.0


class GraphLauncher:
    def __init__(self, run_dir: pathlib.Path, parameters: ParameterSet, *, duration_s: float = 30.0,
                 pace: str = "fast", seed: int = 0, record: bool = True, bag_dir: pathlib.Path | None = None,
                 run_id: str = "", manifest: dict | None = None, model: str = "human_3d", sagittal: bool = False,
                 spinal_form: str = "original", node_overrides: dict | None = None,
                 handle_signals: bool = False, live: dict | None = None):
        """``live``: start the live bridge too (keys of LIVE_DEFAULTS: host, port, http_port)."""
        self.run_dir = pathlib.Path(run_dir)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.parameters = parameters
        self.duration_s = duration_s
        self.pace = pace
        self.seed = seed
        self.record = record
        self.bag_dir = pathlib.Path(bag_dir) if bag_dir else self.run_dir.parent
        self.run_id = run_id or self.run_dir.name
        self.manifest = manifest or {}
        self.model = model
        self.sagittal = sagittal
        self.spinal_form = spinal_form
        self.node_overrides = node_overrides or {}   # node -> extra ROS parameters (tests)
        self.live = None if live is None else {**LIVE_DEFAULTS, **live}
        self.live_info_path = self.run_dir / "live.json"
        self.procs: dict[str, subprocess.Popen] = {}
        self.logs: dict[str, object] = {}
        self.summary_path = self.run_dir / "plant_summary.json"
        self._node = None
        self._startup_schedule: list = []
        self.handle_signals = handle_signals
        self.stop_signal: int | None = None      # the signal that ended the run, if one did
        self._old_handlers: dict = {}
        if self.record:
            self.bag_path = self.bag_dir / self.run_id
            self.logs_dir = self.bag_dir / f".{self.run_id}-logs"    # renamed into the bag when it exists
        else:
            self.bag_path = None
            self.logs_dir = self.run_dir / "logs"

    # ------------------------------------------------------------------ processes
    def _node_params(self) -> dict[str, dict]:
        ps = self.parameters
        spinal_file = ps.spinal.save(self.run_dir / "spinal_parameters.yaml")
        common = {"duration_s": float(self.duration_s), "model": self.model, "sagittal": self.sagittal,
                  "recorded": bool(self.record)}
        names = [n for n in ("recorder", "plant", "spinal_cord", "supraspinal") if n != "recorder" or self.record]
        peers = [n for n in names if n != "recorder"]
        manifest_path = self.run_dir / "manifest.json"
        manifest_path.write_text(json.dumps(self.manifest, default=str))
        return {
            "recorder": {"bag_dir": str(self.bag_dir), "run_id": self.run_id, "manifest_path": str(manifest_path),
                         "stop_with": peers},
            "plant": {**common, "pace": self.pace, "initial_speed_m_s": ps.control.initial_speed_m_s,
                      "seed": int(self.seed), "summary_path": str(self.summary_path),
                      "peers": [p for p in peers if p != "plant"] + (["recorder"] if self.record else [])},
            "spinal_cord": {**common, "parameters": str(spinal_file), "form": self.spinal_form,
                            "peers": ["plant", "supraspinal"], "stop_with": ["plant"]},
            "supraspinal": {**common, "gains": list(ps.planner.to_vector()),
                            "planner_constants_json": json.dumps(ps.planner.constants),
                            "spinal_parameters": str(spinal_file), "form": self.spinal_form,
                            "control_json": ps.control.to_json(), "library": ps.library,
                            "library_method": ps.library_method,
                            "startup_commands": len(self._startup_schedule),
                            "peers": ["plant", "spinal_cord"], "stop_with": ["plant"]},
            "live": {**(self.live or {}), "library": ps.library or "", "model": self.model,
                     "info_path": str(self.live_info_path), "stop_with": ["plant"]},
        }

    def write_params_files(self) -> dict[str, pathlib.Path]:
        """One ROS 2 parameter file per node (``<node>.params.yaml`` in the run folder), what each
        node gets with ``--ros-args --params-file``; also for ``ros2 run`` by hand."""
        params = self._node_params()
        names = ["recorder", "supraspinal", "spinal_cord", "plant"] if self.record else \
            ["supraspinal", "spinal_cord", "plant"]
        if self.live is not None:
            names.append("live")
        out = {}
        for name in names:
            pfile = self.run_dir / f"{name}.params.yaml"
            pfile.write_text(_params_yaml(name, {**params[name], **self.node_overrides.get(name, {})}))
            out[name] = pfile
        return out

    # ------------------------------------------------------------------ signals
    def install_signal_handlers(self) -> None:
        """SIGINT, SIGTERM and SIGHUP stop the run cleanly (``wait`` returns, every node is
        stopped). Set explicitly, whatever the launcher inherited: an ignored SIGINT (a job started
        in the background by a script) would otherwise never stop it. A caught signal is reset to
        the default in the nodes on exec, so they do not inherit the ignored SIGINT either."""
        if threading.current_thread() is not threading.main_thread():
            return
        for sig in STOP_SIGNALS:
            if sig not in self._old_handlers:
                self._old_handlers[sig] = signal.signal(sig, self._on_stop_signal)

    def _on_stop_signal(self, signum, frame) -> None:
        if self.stop_signal is None:
            self.stop_signal = signum
            try:
                print(f"flexgait graph: {signal.Signals(signum).name}: stopping the nodes", file=sys.stderr, flush=True)
            except (OSError, ValueError):      # the terminal is gone (SIGHUP)
                pass

    def restore_signal_handlers(self) -> None:
        for sig, h in self._old_handlers.items():
            signal.signal(sig, h if h is not None else signal.SIG_DFL)
        self._old_handlers = {}

    # ------------------------------------------------------------------ logs
    def log_path(self, name: str) -> pathlib.Path:
        return self.logs_dir / f"{name}.log"

    def _logs_into_bag(self) -> None:
        """Once the recorder has made the bag folder, rename the logs folder into it (the open
        log files go on being written: a rename keeps them)."""
        if not self.record or self.logs_dir.parent == self.bag_path or not self.bag_path.is_dir():
            return
        dest = self.bag_path / "logs"
        try:
            os.rename(self.logs_dir, dest)
        except OSError:
            return
        self.logs_dir = dest

    def collect_logs(self) -> pathlib.Path:
        """Where the logs end up after the run: in the bag; for a run without a bag (not recorded,
        or the recorder never made it) they stay where they are, a staging folder renamed to
        <bag_dir>/<run_id>-logs."""
        self._logs_into_bag()
        if self.record and self.logs_dir.parent != self.bag_path:
            dest = self.bag_dir / f"{self.run_id}-logs"
            try:
                os.rename(self.logs_dir, dest)
                self.logs_dir = dest
            except OSError:
                pass
        return self.logs_dir

    # ------------------------------------------------------------------ start
    def start(self, schedule: list | None = None) -> None:
        """Start the nodes. ``schedule`` (gait_commands.ScheduledCommand), if given, is published
        at once, and the planner is told how many commands to wait for before it reports running,
        so that simulated time starts only when each has been answered: an apply time is never
        passed before its command arrives, whatever discovery takes (on a loaded CI machine a
        burst sent after start arrived 3.2 s of a fast run's simulated time late)."""
        from flexgait_common.topics import COMMAND_DEPTH

        self._startup_schedule = list(schedule or [])
        if len(self._startup_schedule) > COMMAND_DEPTH:
            raise ValueError(f"a start-up schedule of {len(self._startup_schedule)} commands: at most "
                             f"{COMMAND_DEPTH} (the gait command topic's transient-local depth, what a "
                             "planner that starts later still receives)")
        if self.handle_signals:
            self.install_signal_handlers()
        # compile once here if this code's kernels are not cached yet: otherwise every node process
        # would compile them at start-up, all at once (minutes on two cores)
        ensure_warm(say=lambda m: print(m, file=sys.stderr, flush=True))
        if self.stop_signal is not None:
            return                              # stopped while compiling: start nothing
        if os.environ.get("FLEXGAIT_SHM_CLEAN", "1") != "0":
            # a node killed in an earlier run left its Fast DDS segment in /dev/shm for good
            remove_stale_segments()
        files = self.write_params_files()
        self.live_info_path.unlink(missing_ok=True)
        self.logs_dir.mkdir(parents=True, exist_ok=True)
        me = os.getpid()
        for name, pfile in files.items():
            if self.stop_signal is not None:
                break
            pkg, exe = NODES[name]
            log = open(self.log_path(name), "wb")
            self.logs[name] = log
            exe_cmd = [sys.executable, "-m", MODULE_NODES[name]] if name in MODULE_NODES else [executable(pkg, exe)]
            cmd = exe_cmd + ["--ros-args", "--params-file", str(pfile)]
            # each node in a session (and process group) of its own that the launcher owns: a
            # terminal's signals reach the launcher only, which stops the nodes in order, and stop()
            # can end a node's whole group. Not one group for all: in one session the nodes would
            # share one scheduler autogroup, where the recorder's nice 10 really starves it (its
            # heartbeat lapsed 1.5 s into a fast run); in sessions of their own it is as measured
            p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                 env=os.environ.copy(), start_new_session=True, preexec_fn=_child_setup(me))
            self.procs[name] = p
        self._logs_into_bag()
        if self._startup_schedule and self.stop_signal is None:
            self.send_schedule(self._startup_schedule)

    def live_info(self, timeout_s: float = 20.0) -> dict:
        """The live bridge's addresses ({"ws_url", "ws_port", "page_url"}) once it serves; {} if it
        did not within ``timeout_s`` or died."""
        end = time.monotonic() + timeout_s
        p = self.procs.get("live")
        while p is not None and time.monotonic() < end and p.poll() is None:
            if self.live_info_path.exists():
                try:
                    return json.loads(self.live_info_path.read_text())
                except ValueError:
                    pass          # being written
            time.sleep(0.05)
        return {}

    def node_pids(self) -> dict[str, int]:
        return {n: p.pid for n, p in self.procs.items()}

    def send_schedule(self, commands: list) -> None:
        """Publish a schedule (gait_commands.ScheduledCommand) as GaitCommand messages, each as it
        was asked (gait_commands.schedule_messages; transient-local: a planner or recorder that
        starts later still receives them). Sent after :meth:`start`, a command whose apply time
        has passed when it arrives applies at the planner's next tick: give a run's schedule to
        :meth:`start` instead."""
        if not commands:
            return
        import rclpy

        from flexgait_msgs.msg import GaitCommand
        from flexgait_common.ros.qos import COMMAND_QOS
        from flexgait_common.topics import TOPICS
        from flexgait_supraspinal.gait_commands import schedule_messages

        if not rclpy.ok():
            rclpy.init()
        self._node = rclpy.create_node("flexgait_walk")
        pub = self._node.create_publisher(GaitCommand, TOPICS["gait_command"], COMMAND_QOS)
        for m in schedule_messages(commands):
            pub.publish(m)
        self._pub = pub

    def wait(self, timeout_s: float | None = None) -> GraphResult:
        """Until the plant is done (exit 0), a node dies, the timeout, or Ctrl-C."""
        t0 = time.monotonic()
        message, ok = "", True
        try:
            while True:
                if self.stop_signal is not None:
                    ok, message = False, f"interrupted ({signal.Signals(self.stop_signal).name})"
                    break
                if self._node is not None:
                    import rclpy
                    rclpy.spin_once(self._node, timeout_sec=0.05)
                else:
                    time.sleep(0.05)
                self._logs_into_bag()
                plant = self.procs.get("plant")
                if plant is not None and plant.poll() is not None:
                    if plant.returncode != 0:
                        ok, message = False, _death("plant", plant.returncode)
                    else:
                        # the others stop with the plant (stop_with) and the recorder after them,
                        # finalizing its bag; give them a moment before stop() interrupts them
                        t_end = time.monotonic()
                        while time.monotonic() - t_end < 3.0 and any(p.poll() is None for p in self.procs.values()):
                            time.sleep(0.02)
                    break
                # exit code 0 is a node whose run is over (it stops with the plant), not a death
                dead = [n for n, p in self.procs.items() if n != "plant" and p.poll() not in (None, 0)]
                if dead:
                    ok, message = False, _death(dead[0], self.procs[dead[0]].returncode)
                    break
                if timeout_s is not None and time.monotonic() - t0 > timeout_s:
                    ok, message = False, f"the run did not finish within {timeout_s:.0f} s of wall time"
                    break
            if not ok and "died" in message:
                # let the survivors notice (heartbeat timeout) and report it in their logs: they
                # stop themselves when a peer they depend on is gone
                t_dead = time.monotonic()
                while time.monotonic() - t_dead < 2.5 and any(p.poll() is None for n, p in self.procs.items()
                                                              if n != "recorder"):
                    time.sleep(0.05)
        except KeyboardInterrupt:
            ok, message = False, "interrupted (Ctrl-C)"
        wall = time.monotonic() - t0
        codes = self.stop()
        self._logs_into_bag()
        summary = {}
        if self.summary_path.exists():
            summary = json.loads(self.summary_path.read_text())
        if ok:
            bad = {n: c for n, c in codes.items() if c not in (0, None)}
            if bad:
                ok, message = False, "node(s) exited with errors: " + ", ".join(f"{n} ({c})" for n, c in bad.items())
        bag = (self.bag_dir / self.run_id) if self.record else None
        return GraphResult(ok=ok, message=message or "run complete", summary=summary, exit_codes=codes, bag=bag,
                           wall_s=wall)

    def stop(self, grace_s: float = 3.5) -> dict:
        """SIGINT every live node (each finalizes: the recorder closes its bag), SIGKILL after
        ``grace_s`` (every node is gone within 5 s of a stop signal to the launcher); then the
        group once more, for anything a node started."""
        for p in self.procs.values():
            if p.poll() is None:
                try:
                    os.kill(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + grace_s
        for p in self.procs.values():
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                try:
                    os.kill(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait()
        for p in self.procs.values():      # its group, led by the node: gone once the node and all it started are
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        for f in self.logs.values():
            f.close()
        self.restore_signal_handlers()
        if self._node is not None:
            import rclpy
            self._node.destroy_node()
            self._node = None
            if rclpy.ok():
                rclpy.shutdown()
        return {n: p.returncode for n, p in self.procs.items()}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if any(p.poll() is None for p in self.procs.values()):
            self.stop()

    def log_tail(self, name: str, n: int = 20) -> str:
        path = self.log_path(name)
        if not path.exists():
            return ""
        return "\n".join(path.read_text(errors="replace").splitlines()[-n:])


def main_entry() -> int:  # pragma: no cover - convenience for `python -m flexgait_bringup.graph`
    print("use `flexgait graph up` or `flexgait walk`", file=sys.stderr)
    return 2
