"""Conduction delays: the pathway table and the one delay-line type every pathway uses.

Time is counted in integer control ticks (``tick_s``, 1 ms) so that "the signal as it was
exactly ``delay`` ago" is an exact index, with no floating-point rounding. A sample pushed for
tick k is read back at tick k + delay[c] for channel c; the result is the same whether samples
arrive one at a time or in batches.
"""
from __future__ import annotations

import copy
import pathlib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources

import numpy as np
import yaml

from .compiled import kernel
from .layout import Layout
from .signals import AfferentLayout


class DelayError(RuntimeError):
    """A delayed sample was asked for before it arrived (or after it was overwritten)."""


@kernel
def gather_delayed(ring, tick_of_row, delays, tick, initial, out):
    """out[c] = the sample pushed for tick - delays[c] (``initial`` before tick 0); False where one
    is not in the ring (DelayLine.read; also called from other kernels on a DelayLine's arrays)."""
    cap = ring.shape[0]
    base = tick % cap
    ok = True
    for c in range(ring.shape[1]):
        d = delays[c]
        k = tick - d
        if k < 0:
            out[c] = initial[c]
            continue
        # k % cap from the tick's row, without an integer division per channel (a third of the
        # gather's time); a delay outside [0, cap), which DelayLine never builds, takes the division
        row = base - d
        if row < 0:
            row += cap
        if row < 0 or row >= cap:
            row = k % cap
        if tick_of_row[row] != k:
            ok = False
            out[c] = np.nan
        else:
            out[c] = ring[row, c]
    return ok


@kernel(inline="always")
def push_row(ring, tick_of_row, tick, sample):
    """DelayLine.push's store of ``sample`` for ``tick`` on a DelayLine's arrays, from compiled code
    (the caller keeps the line's ``newest`` and checks the order)."""
    row = tick % ring.shape[0]
    for c in range(sample.shape[0]):
        ring[row, c] = sample[c]
    tick_of_row[row] = tick


@kernel(inline="always")
def copy_row(src, src_rows, dst, dst_rows, tick):
    """The row of ``tick`` from one delay line's ring into another's (of any capacities)."""
    rs = tick % src.shape[0]
    rd = tick % dst.shape[0]
    for c in range(src.shape[1]):
        dst[rd, c] = src[rs, c]
    dst_rows[rd] = src_rows[rs]


@kernel
def copy_rows(src, src_rows, dst, dst_rows, first, last):
    """copy_row for the ticks ``first`` ... ``last``."""
    for j in range(first, last + 1):
        copy_row(src, src_rows, dst, dst_rows, j)


# Links that may have no delay in the node graph: the plant steps tick k with the stimulation the
# cord computed for tick k, whose inputs are all a tick old or more (validate keeps them so).
ZERO_DELAY_LINKS = ("efferent",)


class DelayLine:
    """Ring buffer of samples indexed by tick, read back with a per-channel delay (in ticks).

    ``read(t)`` returns, for each channel c, the sample pushed for tick t - delay[c]; for
    t - delay[c] < 0 (before the run started) it returns ``initial`` (the original model's
    transport delays output their initial value until the delay has elapsed).
    """

    def __init__(self, width: int, delay_ticks, *, capacity: int | None = None, initial=0.0):
        self.width = int(width)
        d = np.broadcast_to(np.asarray(delay_ticks, dtype=np.int64), (self.width,)).copy()
        if (d < 0).any():
            raise ValueError(f"delay_ticks must be >= 0, got {d.min()}")
        self.delays = d
        self.max_delay = int(d.max()) if self.width else 0
        self.min_delay = int(d.min()) if self.width else 0
        cap = capacity if capacity is not None else max(8, 2 * (self.max_delay + 64))
        if cap <= self.max_delay:
            raise ValueError(f"capacity {cap} must exceed the largest delay {self.max_delay}")
        self.capacity = int(cap)
        self.ring = np.zeros((self.capacity, self.width))
        self.tick_of_row = np.full(self.capacity, -1, dtype=np.int64)
        self.initial = np.broadcast_to(np.asarray(initial, dtype=float), (self.width,)).copy()
        self.newest = -1  # last tick pushed

    def reset(self) -> None:
        self.tick_of_row[:] = -1
        self.newest = -1

    def push(self, tick: int, sample) -> None:
        """Store the sample generated at ``tick``; ticks must arrive in order without gaps."""
        if tick != self.newest + 1:
            raise DelayError(f"delay line expected tick {self.newest + 1}, got {tick}")
        row = tick % self.capacity
        self.ring[row] = sample
        self.tick_of_row[row] = tick
        self.newest = tick

    def push_batch(self, first_tick: int, samples) -> None:
        """Store consecutive samples generated at first_tick, first_tick + 1, ..."""
        samples = np.asarray(samples, dtype=float).reshape(-1, self.width)
        for k in range(samples.shape[0]):
            self.push(first_tick + k, samples[k])

    def readable_until(self) -> int:
        """The last tick at which every channel can be read with the samples held now."""
        return self.newest + self.min_delay

    def read(self, tick: int, out: np.ndarray | None = None) -> np.ndarray:
        """The delayed sample for ``tick`` (channel c as pushed for tick - delay[c])."""
        if out is None:
            out = np.empty(self.width)
        if not gather_delayed(self.ring, self.tick_of_row, self.delays, int(tick), self.initial, out):
            raise DelayError(f"delayed sample for tick {tick} not available (newest pushed: {self.newest}, "
                             f"delays {self.min_delay}..{self.max_delay} ticks, capacity {self.capacity})")
        return out


# ----------------------------------------------------------------------------- pathway table
def pathways_path() -> pathlib.Path:
    return pathlib.Path(str(resources.files("flexgait_common") / "config" / "pathways.yaml"))


@dataclass
class Pathways:
    """The pathway table (config/pathways.yaml) with delays converted to ticks."""

    raw: dict
    tick_s: float

    @classmethod
    def load(cls, path: str | pathlib.Path | None = None, overrides: Mapping[str, float] | None = None) -> "Pathways":
        """The table from ``path`` (default: the shipped one) with ``overrides`` of delays [s] by
        name (:meth:`with_delays`)."""
        p = pathlib.Path(path) if path else pathways_path()
        try:
            raw = yaml.safe_load(p.read_text())
        except (OSError, yaml.YAMLError) as exc:
            raise ValueError(f"cannot read the pathway table {p}: {exc}") from exc
        return cls(raw=raw, tick_s=float(raw["tick_s"])).with_delays(overrides or {})

    @classmethod
    def exact(cls, path: str | pathlib.Path | None = None) -> "Pathways":
        """The table nearest the original's continuous model that a tick allows, in-process only:
        no descending and no efferent delay (the original has neither), each force-feedback loop's
        whole delay (2.5 / 5 / 10 ms) on its afferent link, and one tick wherever a signal comes
        from the body (the sample of t_k is complete only after the step from t_k: ascending,
        spindles, joints, trunk). A reflex loop is then its afferent delay alone, the stretch
        reflex's one tick, and the planner's loop one tick, where the node graph's table has two
        each (its batches of two ticks; one would make the graph run in lockstep, so it is not
        offered there)."""
        base = cls.load(path)
        zero_ok = cls(raw={**base.raw, "zero_link_delays": ["efferent", "descending"]}, tick_s=base.tick_s)
        eff = base.efferent_ticks
        loops = {f"afferent.{g}": (base.ticks(v, f"afferent.{g}") + eff) * base.tick_s
                 for g, v in base.delay_s("afferent").items()}
        body = {f"afferent.{k}": base.tick_s for k in ("spindle", "joint", "trunk")}
        return zero_ok.with_delays({"efferent": 0.0, "descending": 0.0, **loops, **body})

    @property
    def in_process_only(self) -> bool:
        """Whether a link of this table has no delay (:meth:`exact`): no node graph can run it."""
        return bool(self.raw.get("zero_link_delays"))

    def delays(self) -> dict[str, float]:
        """Every delay of the table that :meth:`with_delays` can set [s], by name: a pathway
        (``efferent``), an afferent muscle group (``afferent.knee``) or an afferent signal kind
        (``afferent.spindle``, ``afferent.joint``, ``afferent.trunk``)."""
        out = {}
        for name, pw in self.raw["pathways"].items():
            d = pw["delay_s"]
            if isinstance(d, dict):
                out.update({f"{name}.{g}": float(v) for g, v in d.items()})
            else:
                out[name] = float(d)
            out.update({f"{name}.{k[:-len('_delay_s')]}": float(v) for k, v in pw.items() if k.endswith("_delay_s")})
        return out

    def with_delays(self, overrides: Mapping[str, float]) -> "Pathways":
        """A copy of the table with some delays [s] changed, each by its name in :meth:`delays`
        (the one way to override a delay; ValueError for an unknown name or a delay that is not a
        whole number of ticks, or under one tick between nodes)."""
        raw = copy.deepcopy(self.raw)
        for name, delay in overrides.items():
            pathway, _, part = name.partition(".")
            if pathway not in raw["pathways"]:
                raise ValueError(f"delay override {name!r}: no pathway {pathway!r}; the table has "
                                 f"{', '.join(raw['pathways'])}")
            pw = raw["pathways"][pathway]
            if not part and not isinstance(pw["delay_s"], dict):
                pw["delay_s"] = delay
            elif isinstance(pw["delay_s"], dict) and part in pw["delay_s"]:
                pw["delay_s"][part] = delay
            elif part and f"{part}_delay_s" in pw:
                pw[f"{part}_delay_s"] = delay
            else:
                allowed = [k for k in self.delays() if k.partition(".")[0] == pathway]
                raise ValueError(f"delay override {name!r}: pathway {pathway} has no {part!r}; allowed: "
                                 f"{', '.join(allowed)}")
        obj = type(self)(raw=raw, tick_s=self.tick_s)
        obj.validate()
        return obj

    def ticks(self, seconds: float, what: str) -> int:
        n = round(float(seconds) / self.tick_s)
        if abs(n * self.tick_s - float(seconds)) > 1e-9:
            raise ValueError(f"{what}: delay {seconds} s is not a whole number of {self.tick_s} s ticks")
        return int(n)

    def validate(self) -> None:
        """ValueError unless every delay is a whole number of ticks, and one tick or more between nodes,
        but on the efferent link (the plant applies the stimulation the cord computed for the tick it
        steps: causal, since every input of the cord is a tick old or more) and on the links an
        in-process table, :meth:`exact`, names in ``zero_link_delays``."""
        zero_ok = set(self.raw.get("zero_link_delays") or ()) | set(ZERO_DELAY_LINKS)
        for name, pw in self.raw["pathways"].items():
            if name == "gait_command":
                continue
            d = pw["delay_s"]
            values = list(d.values()) if isinstance(d, dict) else [d]
            # the afferent signal kinds (spindle_delay_s, ...) are links from the body as well
            values += [v for k, v in pw.items() if k.endswith("_delay_s")]
            for v in values:
                if self.ticks(v, f"pathway {name}") < (0 if name in zero_ok else 1):
                    raise ValueError(f"pathway {name}: every pathway between nodes needs a delay of at least "
                                     f"one tick ({self.tick_s} s), got {v}")

    def delay_s(self, name: str):
        return self.raw["pathways"][name]["delay_s"]

    @property
    def efferent_ticks(self) -> int:
        return self.ticks(self.delay_s("efferent"), "efferent")

    @property
    def ascending_ticks(self) -> int:
        return self.ticks(self.delay_s("ascending"), "ascending")

    @property
    def descending_ticks(self) -> int:
        return self.ticks(self.delay_s("descending"), "descending")

    def cord_delay_s(self, name: str) -> float:
        """A transport delay inside the spinal cord (``cord_delays_s``), measured from the signal's
        generation: the cord subtracts the afferent link it arrives by."""
        try:
            return float(self.raw["cord_delays_s"][name])
        except KeyError:
            raise ValueError(f"pathway table: cord_delays_s.{name} is missing") from None

    def group_of_muscle(self, muscle_type: str) -> str:
        return self.raw["muscle_group"][muscle_type]

    def group_of_joint(self, joint_type: str) -> str:
        return self.raw["joint_group"][joint_type]

    def afferent_ticks(self, al: AfferentLayout) -> np.ndarray:
        """Per-channel delays (ticks) of the afferent sample on the plant -> spinal cord pathway.

        Muscle forces (Golgi tendon organs, the stance force feedback) take their muscle's group
        delay; fibre length and velocity (spindles) the ``spindle_delay_s`` and joint signals the
        ``joint_delay_s`` where the table gives them (the original's stretch reflex and FMCH inputs
        have low-pass filters but no transport delay), else their group's; trunk signals the trunk
        delay; foot and whole-body signals (not used by the spinal cord) the largest group delay.
        """
        lay: Layout = al.layout
        pw = self.raw["pathways"]["afferent"]
        by_group = {g: self.ticks(v, f"afferent.{g}") for g, v in self.delay_s("afferent").items()}
        trunk = self.ticks(pw["trunk_delay_s"], "afferent.trunk")
        d = np.full(al.size, max(by_group.values()), dtype=np.int64)
        mg = [by_group[self.group_of_muscle(n.rsplit("_", 1)[0])] for n in lay.muscles]
        jg = [by_group[self.group_of_joint(n.rsplit("_", 1)[0])] for n in lay.joints]
        d[al.fields["force"]] = mg
        spindle = [self.ticks(pw["spindle_delay_s"], "afferent.spindle")] * len(mg) if "spindle_delay_s" in pw else mg
        joint = [self.ticks(pw["joint_delay_s"], "afferent.joint")] * len(jg) if "joint_delay_s" in pw else jg
        for field in ("l_ce", "v_ce"):
            d[al.fields[field]] = spindle
        for field in ("phi", "phidot", "phiddot"):
            d[al.fields[field]] = joint
        for field in ("trunk_pos", "trunk_quat", "trunk_vel", "trunk_angvel"):
            d[al.fields[field]] = trunk
        return d

    def rows(self) -> list[dict]:
        """One row per pathway (and per afferent group) for tables and parameters."""
        out = []
        for name, pw in self.raw["pathways"].items():
            d = pw["delay_s"]
            if isinstance(d, dict):
                for g, v in d.items():
                    out.append(dict(pathway=f"{name}.{g}", frm=pw["from"], to=pw["to"], topic=pw["topic"],
                                    delay_s=float(v), source=pw["source"]))
                for key in ("trunk", "spindle", "joint"):
                    if f"{key}_delay_s" in pw:
                        out.append(dict(pathway=f"{name}.{key}", frm=pw["from"], to=pw["to"], topic=pw["topic"],
                                        delay_s=float(pw[f"{key}_delay_s"]), source=pw["source"]))
            else:
                out.append(dict(pathway=name, frm=pw["from"], to=pw["to"], topic=pw["topic"], delay_s=float(d),
                                source=pw["source"]))
        return out

    def markdown(self) -> str:
        lines = ["| pathway | from | to | topic | one-way delay | source |", "|---|---|---|---|---|---|"]
        for r in self.rows():
            lines.append(f"| {r['pathway']} | {r['frm']} | {r['to']} | `{r['topic']}` | "
                         f"{r['delay_s'] * 1e3:g} ms | {r['source']} |")
        return "\n".join(lines)
