"""The gait library (basis points) and interpolation of control parameters for a target gait.

A library is a table of basis points: one control-parameter set each (the 10 library columns
of :mod:`control_parameters`), the gait it was measured to produce (cadence in steps/min, step
length in m), and where it came from. Paper sections 3.2-3.3 and appendix A2; MODEL_REFERENCE
section 7. The file format and methods are described in docs/GAIT_LIBRARY.md.

Interpolation methods (:meth:`GaitLibrary.interpolate`):

* ``"original"``: what ``LinearCombinationsNN.m`` of the original code does (MODEL_REFERENCE
  7.2): range-normalized gait space, the 5 nearest rows, unit direction vectors, the zero first
  row included, pseudo-inverse, every column (v_init too) combined with the same weights.
* ``"paper"``: appendix A2 in its consistent reading (MODEL_REFERENCE 7.2): the 5 nearest by
  Euclidean distance in raw (cadence, step length), alpha = pinv(N^T) n'_des, m = m_1 + M^T alpha.
* ``"nearest"``: the set of the nearest basis point (range-normalized distance), unchanged.

The covered region is the convex hull of the library's gait points; targets outside it are
refused unless extrapolation is allowed.
"""
from __future__ import annotations

import csv
import math
import pathlib
from dataclasses import dataclass
from importlib import resources
from typing import Iterable, Sequence

import numpy as np

from .control_parameters import (
    ControlParameterError,
    ControlParameters,
    GaitRequestError,
    LIBRARY_PARAMETER_COLUMNS,
    format_value,
)
from .gait_region import (
    convex_hull,
    denormalize_gait,
    in_human_region,
    normalize_gait,
    points_in_polygon,
)

GAIT_COLUMNS = ("cadence_steps_per_min", "step_length_m")
PROVENANCE_COLUMNS = ("source", "measurement", "date", "notes")
COLUMNS = LIBRARY_PARAMETER_COLUMNS + GAIT_COLUMNS + PROVENANCE_COLUMNS
METHODS = ("original", "paper", "nearest", "simplex")
DEFAULT_LIBRARY = "basis_library_original.csv"

# Neighbours per interpolation: the nearest plus four supporting points [P appendix A2]. A
# smaller library (one being built up, like the project's own) uses all of its points; three
# is the least that can span the (cadence, step length) plane.
N_NEIGHBOURS = 5
MIN_POINTS = 3

# Sanity limits on a target gait, applied even when extrapolation is allowed: ~5 steps/s is
# a sprinter's stepping rate, 3 m longer than any human step.
TARGET_LIMITS = {
    "cadence_steps_per_min": (0.0, 300.0, "steps/min"),
    "step_length_m": (0.0, 3.0, "m"),
}

# Hull-membership tolerance in range-normalized units (1 = width of a human interval), so that
# a basis point on the hull boundary counts as covered despite rounding.
_HULL_TOL = 1e-9


class LibraryFileError(ValueError):
    """A gait-library file is missing, unreadable, or has a wrong header or row."""


class GaitTargetError(GaitRequestError):
    """A target gait is not a finite positive number in range, or lies outside the covered
    region of the library while extrapolation is not allowed."""


@dataclass(frozen=True)
class BasisPoint:
    """One library row: a control-parameter set and the gait it was measured to produce."""

    parameters: ControlParameters
    cadence_steps_per_min: float
    step_length_m: float
    source: str
    measurement: str = ""
    date: str = ""
    notes: str = ""


@dataclass(frozen=True)
class Interpolation:
    """Result of :meth:`GaitLibrary.interpolate`.

    ``coefficients[j]`` is the weight of library row ``neighbour_rows[j]`` in the affine
    combination m = sum_j coefficients[j] * m_j that the method amounts to (they sum to 1).
    ``predicted_*`` is the gait obtained by combining the basis points' measured gaits with the
    same weights; it equals the target whenever the neighbours' directions span the plane.
    """

    parameters: ControlParameters
    method: str
    target_cadence_steps_per_min: float
    target_step_length_m: float
    neighbour_rows: tuple[int, ...]  # 0-based library rows, nearest first
    coefficients: tuple[float, ...]
    predicted_cadence_steps_per_min: float
    predicted_step_length_m: float
    nearest_distance: float  # to row neighbour_rows[0], in the method's gait space
    direction_rank: int  # rank of the gait-direction matrix (2 = the neighbours span the plane)
    inside_covered_region: bool
    inside_human_region: bool
    library: str

    @property
    def extrapolated(self) -> bool:
        """True when the target lies outside the library's covered region."""
        return not self.inside_covered_region

    def to_dict(self) -> dict:
        """Parameter names as keys, plus the neighbours and diagnostics (for JSON output)."""
        d: dict = dict(self.parameters.to_dict())
        d.update(
            neighbour_rows=list(self.neighbour_rows),
            coefficients=list(self.coefficients),
            method=self.method,
            target={"cadence_steps_per_min": self.target_cadence_steps_per_min,
                    "step_length_m": self.target_step_length_m},
            predicted={"cadence_steps_per_min": self.predicted_cadence_steps_per_min,
                       "step_length_m": self.predicted_step_length_m},
            nearest_distance=self.nearest_distance,
            direction_rank=self.direction_rank,
            inside_covered_region=self.inside_covered_region,
            inside_human_region=self.inside_human_region,
            library=self.library,
        )
        return d


def default_library_path() -> pathlib.Path:
    """The shipped library (currently the ORIGINAL model's 98 points; see data/README.md)."""
    return pathlib.Path(str(resources.files("flexgait_supraspinal") / "data" / DEFAULT_LIBRARY))


def check_target(cadence_steps_per_min, step_length_m) -> tuple[float, float]:
    """Return the target as floats if both are finite, > 0 and within :data:`TARGET_LIMITS`;
    raise :class:`GaitTargetError` naming the field and the allowed range otherwise."""
    out = []
    for name, value in (("cadence_steps_per_min", cadence_steps_per_min), ("step_length_m", step_length_m)):
        low, high, unit = TARGET_LIMITS[name]
        allowed = f"a finite number in ({low:g}, {high:g}] {unit}"
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise GaitTargetError(name, f"target {name} = {value!r} is not a number: expected {allowed}") from None
        if isinstance(value, bool) or not math.isfinite(v) or not low < v <= high:
            raise GaitTargetError(name, f"target {name} = {format_value(v, low, high)} is not allowed: expected {allowed}")
        out.append(v)
    return out[0], out[1]


class GaitLibrary:
    """A table of basis points with nearest-neighbour search and interpolation.

    Rows are numbered from 0 in file order (ActiveGait.neighbour_rows uses these numbers).
    """

    def __init__(self, points: Sequence[BasisPoint], path: str | pathlib.Path | None = None):
        if len(points) == 0:
            raise LibraryFileError(f"{path or 'gait library'}: no basis points")
        self.points: tuple[BasisPoint, ...] = tuple(points)
        self.path = None if path is None else pathlib.Path(path)
        # (n, 10) library columns, (n, 2) measured gait (cadence, step length)
        self.parameter_matrix = np.array([p.parameters.to_library_vector() for p in self.points])
        self.gait = np.array([[p.cadence_steps_per_min, p.step_length_m] for p in self.points])
        self.gait_normalized = normalize_gait(self.gait[:, 0], self.gait[:, 1])
        self._hull: np.ndarray | None = None
        self._triangles = None

    def __len__(self) -> int:
        return len(self.points)

    @property
    def name(self) -> str:
        """The file the library was read from, for messages."""
        return str(self.path) if self.path is not None else "<in memory>"

    # --- files -------------------------------------------------------------------------------
    @classmethod
    def load(cls, path: str | pathlib.Path | None = None) -> "GaitLibrary":
        """Read a library CSV (header = :data:`COLUMNS`, any order); default: the shipped one."""
        p = default_library_path() if path is None else pathlib.Path(path)
        if not p.is_file():
            raise LibraryFileError(f"gait library file not found: {p}")
        try:
            fh = p.open("r", encoding="utf-8", newline="")
        except OSError as e:
            raise LibraryFileError(f"gait library file {p} cannot be read: {e}") from None
        with fh:
            reader = csv.reader(fh)
            try:
                header = next(reader)
            except StopIteration:
                raise LibraryFileError(f"{p}: empty file; expected a header with the columns {', '.join(COLUMNS)}") from None
            except (csv.Error, UnicodeDecodeError) as e:
                raise LibraryFileError(f"{p}: unreadable header ({e})") from None
            header = [h.strip() for h in header]
            missing = [c for c in COLUMNS if c not in header]
            unknown = [h for h in header if h not in COLUMNS]
            duplicate = sorted({h for h in header if header.count(h) > 1})
            if missing or unknown or duplicate:
                parts = [f"missing column(s) {', '.join(missing)}"] if missing else []
                parts += [f"unknown column(s) {', '.join(unknown)}"] if unknown else []
                parts += [f"duplicate column(s) {', '.join(duplicate)}"] if duplicate else []
                raise LibraryFileError(f"{p}: header: {'; '.join(parts)}; expected the columns {', '.join(COLUMNS)}")
            col = {h: i for i, h in enumerate(header)}
            points = []
            try:
                for cells in reader:
                    if not cells or all(not c.strip() for c in cells):
                        continue
                    points.append(_parse_row(cells, col, f"{p}, line {reader.line_num}"))
            except (csv.Error, UnicodeDecodeError) as e:
                raise LibraryFileError(f"{p}, line {reader.line_num}: unreadable row ({e})") from None
        if not points:
            raise LibraryFileError(f"{p}: the header is there but no basis points follow")
        return cls(points, p)

    def write(self, path: str | pathlib.Path) -> pathlib.Path:
        """Write the library as CSV in :data:`COLUMNS` order; floats are written with repr, so
        they read back bit-exactly."""
        p = pathlib.Path(path)
        with p.open("w", encoding="utf-8", newline="") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(COLUMNS)
            for pt, vec in zip(self.points, self.parameter_matrix):
                w.writerow([repr(float(x)) for x in vec]
                           + [repr(float(pt.cadence_steps_per_min)), repr(float(pt.step_length_m))]
                           + [pt.source, pt.measurement, pt.date, pt.notes])
        return p

    # --- region and neighbours ---------------------------------------------------------------
    def covered_region(self) -> np.ndarray:
        """Vertices (cadence, step length) of the convex hull of the gait points, the region
        within which interpolation is allowed without extrapolation (counter-clockwise)."""
        c, s = denormalize_gait(self._hull_normalized())
        return np.stack([c, s], axis=1)

    def _hull_normalized(self) -> np.ndarray:
        if self._hull is None:
            try:
                self._hull = convex_hull(self.gait_normalized)
            except ValueError as e:
                raise LibraryFileError(f"{self.name}: the gait points cover no area, so no target can be "
                                       f"interpolated ({e})") from None
        return self._hull

    def covers(self, cadence_steps_per_min: float, step_length_m: float) -> bool:
        """Whether the target lies in the convex hull of the library's gait points (boundary
        included)."""
        t = normalize_gait(cadence_steps_per_min, step_length_m)
        return bool(points_in_polygon(t[None, :], self._hull_normalized(), _HULL_TOL)[0])

    def nearest(self, cadence_steps_per_min: float, step_length_m: float, k: int = N_NEIGHBOURS,
                space: str = "normalized") -> tuple[np.ndarray, np.ndarray]:
        """The k nearest rows (0-based, nearest first) and their Euclidean distances.

        ``space="normalized"``: in range-normalized gait space (:func:`normalize_gait`, the
        original code); ``space="raw"``: in (steps/min, m) as the paper states. Ties keep file
        order, as MATLAB's ``mink`` does.
        """
        if space == "normalized":
            g, t = self.gait_normalized, normalize_gait(cadence_steps_per_min, step_length_m)
        elif space == "raw":
            g, t = self.gait, np.array([cadence_steps_per_min, step_length_m], dtype=float)
        else:
            raise ValueError(f"nearest: space must be 'normalized' or 'raw', got {space!r}")
        if not 1 <= k <= len(self):
            raise ValueError(f"nearest: k must be between 1 and the library size {len(self)}, got {k}")
        dist = np.sqrt(((g - t) ** 2).sum(axis=1))
        rows = np.argsort(dist, kind="stable")[:k]
        return rows, dist[rows]

    # --- interpolation -----------------------------------------------------------------------
    def interpolate(self, target_cadence: float, target_step_length: float, method: str = "original",
                    allow_extrapolation: bool = False, initial_speed_m_s: float | None = None) -> Interpolation:
        """Control parameters for a target gait (cadence [steps/min], step length [m]).

        Refuses (:class:`GaitTargetError`) targets that are not finite positive numbers, and
        targets outside :meth:`covered_region` unless ``allow_extrapolation``. Raises
        :class:`ControlParameterError` if the combination leaves a parameter's allowed range
        (possible only when extrapolating far).

        ``initial_speed_m_s``: use this v_init instead of the interpolated one (a switch during a
        run keeps the running gait's; v_init acts only at t = 0), so that an extrapolated v_init
        the set would never use cannot refuse it.
        """
        if method not in METHODS:
            raise ValueError(f"interpolate: method must be one of {', '.join(METHODS)}, got {method!r}")
        c, s = check_target(target_cadence, target_step_length)
        if method != "nearest" and len(self) < MIN_POINTS:
            raise LibraryFileError(f"{self.name}: interpolation needs at least {MIN_POINTS} basis points (the "
                                   f"nearest and two directions that span the gait plane), the library has "
                                   f"{len(self)}; method 'nearest' works with any number")
        inside = self.covers(c, s)
        if not inside and not allow_extrapolation:
            raise GaitTargetError("cadence_steps_per_min, step_length_m", self._outside_message(c, s))
        if method == "original":
            rows, dist, coef, vec, pred, rank = self._original(c, s)
        elif method == "paper":
            rows, dist, coef, vec, pred, rank = self._paper(c, s)
        elif method == "simplex":
            rows, dist, coef, vec, pred, rank = self._simplex(c, s)
        else:
            rows, dist = self.nearest(c, s, k=1)
            coef, vec, pred, rank = np.ones(1), self.parameter_matrix[rows[0]], self.gait[rows[0]], 0
        if initial_speed_m_s is not None:
            vec = np.array(vec, float)
            vec[LIBRARY_PARAMETER_COLUMNS.index("v_init")] = initial_speed_m_s
        try:
            params = ControlParameters.from_library_vector(vec)
        except ControlParameterError as e:
            raise ControlParameterError(e.field, f"interpolation ({method}) for target cadence {c:g} steps/min, "
                                                 f"step length {s:g} m gives an invalid set: {e.reason}") from None
        return Interpolation(
            parameters=params, method=method,
            target_cadence_steps_per_min=c, target_step_length_m=s,
            neighbour_rows=tuple(int(r) for r in rows), coefficients=tuple(float(x) for x in coef),
            predicted_cadence_steps_per_min=float(pred[0]), predicted_step_length_m=float(pred[1]),
            nearest_distance=float(dist[0]), direction_rank=int(rank),
            inside_covered_region=inside, inside_human_region=bool(in_human_region(c, s)),
            library=self.name,
        )

    def _original(self, c: float, s: float):
        """LinearCombinationsNN.m (MODEL_REFERENCE 7.2, steps 1-7).

        X = [m, n_norm] rows of the 5 nearest (normalized distance); D = (X - X_1) / |n_norm - n_1,norm|
        (zero row for the nearest); alpha = pinv(D_gait^T) (t_norm - n_1,norm); p = D^T alpha + X_1.
        """
        rows, dist = self.nearest(c, s, min(N_NEIGHBOURS, len(self)), space="normalized")
        t = normalize_gait(c, s)
        x = np.hstack([self.parameter_matrix[rows], self.gait_normalized[rows]])
        shift = x - x[0]
        norm = np.sqrt((shift[:, -2:] ** 2).sum(axis=1))
        # 0/0 on the nearest row gives NaN, which the original sets to 0. A duplicate gait point
        # would give x/0 = inf there (and a NaN result); we zero such rows as well.
        scale = np.divide(1.0, norm, out=np.zeros_like(norm), where=norm > 0)
        d = shift * scale[:, None]
        d_gait_t = d[:, -2:].T
        alpha = _pinv(d_gait_t) @ (t - x[0, -2:])
        # a column-wise sum (not a BLAS product) so that identical columns (the two ankle
        # entries) give bit-identical results
        p = (d * alpha[:, None]).sum(axis=0) + x[0]
        coef = alpha * scale
        coef = np.concatenate([[1.0 - coef[1:].sum()], coef[1:]])
        pred = denormalize_gait(p[-2:])
        return rows, dist, coef, p[:-2], pred, np.linalg.matrix_rank(d_gait_t)

    def _paper(self, c: float, s: float):
        """Appendix A2, eqs. B1-B6 in the consistent reading of MODEL_REFERENCE 7.2: the 5 nearest
        in raw (cadence, step length); N, M = rows of n_i - n_1, m_i - m_1 (i = 2..5);
        alpha = pinv(N^T) (n_des - n_1); m_des = m_1 + M^T alpha (v_init combined likewise)."""
        rows, dist = self.nearest(c, s, min(N_NEIGHBOURS, len(self)), space="raw")
        n = self.gait[rows]
        m = self.parameter_matrix[rows]
        n_dir = n[1:] - n[0]
        m_dir = m[1:] - m[0]
        alpha = _pinv(n_dir.T) @ (np.array([c, s]) - n[0])
        vec = m[0] + (m_dir * alpha[:, None]).sum(axis=0)
        pred = n[0] + (n_dir * alpha[:, None]).sum(axis=0)
        coef = np.concatenate([[1.0 - alpha.sum()], alpha])
        return rows, dist, coef, vec, pred, np.linalg.matrix_rank(n_dir.T)

    def _simplex(self, c: float, s: float):
        """Barycentric recombination on the Delaunay triangulation of the gait points
        (range-normalized gait space): m = sum_j w_j m_j over the triangle that holds the target,
        w_j >= 0, sum w_j = 1, the target's barycentric coordinates. Unlike the five-neighbour
        methods it never puts a negative weight on a point inside the covered region, and it
        returns a basis point's own set at that point. Outside the covered region (extrapolation)
        it takes the triangle whose smallest barycentric coordinate is largest, the least
        extrapolating one."""
        t = normalize_gait(c, s)
        here = np.flatnonzero(np.all(self.gait_normalized == t, axis=1))
        if len(here):
            # at a basis point: its own set, bit for bit (barycentric coordinates carry rounding)
            rows = here[:1]
            return rows, np.zeros(1), np.ones(1), self.parameter_matrix[rows[0]], self.gait[rows[0]], 0
        tri = self._triangulation()
        # barycentric coordinates of t in every triangle (scipy's affine transforms)
        lam = np.einsum("kij,kj->ki", tri.transform[:, :2], t - tri.transform[:, 2])
        bary = np.hstack([lam, 1.0 - lam.sum(axis=1, keepdims=True)])
        k = int(np.argmax(bary.min(axis=1)))
        # the weights again from the triangle's own three points (Cramer's rule, rows ascending):
        # qhull's transforms carry rounding of the whole point set, so a point added far away
        # would change the last bits of every target's set, and a walk is chaotic in them
        tri_rows = np.sort(tri.simplices[k])
        p0, p1, p2 = self.gait_normalized[tri_rows]
        a, b, r = p1 - p0, p2 - p0, t - p0
        det = a[0] * b[1] - a[1] * b[0]
        w1 = (r[0] * b[1] - r[1] * b[0]) / det
        w2 = (a[0] * r[1] - a[1] * r[0]) / det
        w_tri = np.array([1.0 - w1 - w2, w1, w2])
        d = np.sqrt(((self.gait_normalized[tri_rows] - t) ** 2).sum(axis=1))
        order = np.argsort(d, kind="stable")
        rows, w, dist = tri_rows[order], w_tri[order], d[order]
        # a column-wise sum, so that identical columns (the two ankle entries) stay identical
        vec = (self.parameter_matrix[rows] * w[:, None]).sum(axis=0)
        pred = (self.gait[rows] * w[:, None]).sum(axis=0)
        return rows, dist, w, vec, pred, np.linalg.matrix_rank(self.gait_normalized[rows[1:]] - self.gait_normalized[rows[0]])

    def _triangulation(self):
        if self._triangles is None:
            from scipy.spatial import Delaunay, QhullError

            try:
                self._triangles = Delaunay(self.gait_normalized)
            except (QhullError, ValueError) as e:
                raise LibraryFileError(f"{self.name}: the gait points cannot be triangulated (method 'simplex' "
                                       f"needs three points that span the gait plane): {e}") from None
        return self._triangles

    def _outside_message(self, c: float, s: float) -> str:
        g = self.gait
        msg = (f"target gait (cadence {c:g} steps/min, step length {s:g} m) lies outside the region the gait "
               f"library {self.name} covers: the convex hull of its {len(self)} gait points, which spans cadence "
               f"{g[:, 0].min():.1f}-{g[:, 0].max():.1f} steps/min and step length "
               f"{g[:, 1].min():.3f}-{g[:, 1].max():.3f} m")
        at_s = _hull_slice(self.covered_region(), s, axis=1)
        at_c = _hull_slice(self.covered_region(), c, axis=0)
        slices = []
        if at_s is not None:
            slices.append(f"at step length {s:g} m it covers cadence {at_s[0]:.1f}-{at_s[1]:.1f} steps/min")
        if at_c is not None:
            slices.append(f"at cadence {c:g} steps/min it covers step length {at_c[0]:.3f}-{at_c[1]:.3f} m")
        if slices:
            msg += " (" + "; ".join(slices) + ")"
        return msg + "; allow extrapolation (allow_extrapolation=True, CLI --allow-extrapolation) to interpolate anyway"

    # --- summary -----------------------------------------------------------------------------
    def summary(self) -> dict:
        """Number of points, column ranges, how many lie in the human region, sources."""
        cols = {name: (float(self.parameter_matrix[:, i].min()), float(self.parameter_matrix[:, i].max()))
                for i, name in enumerate(LIBRARY_PARAMETER_COLUMNS)}
        cols["cadence_steps_per_min"] = (float(self.gait[:, 0].min()), float(self.gait[:, 0].max()))
        cols["step_length_m"] = (float(self.gait[:, 1].min()), float(self.gait[:, 1].max()))
        speed = self.gait[:, 0] * self.gait[:, 1] / 60.0
        sources: dict[str, int] = {}
        for p in self.points:
            sources[p.source] = sources.get(p.source, 0) + 1
        return {
            "library": self.name,
            "points": len(self),
            "ranges": cols,
            "speed_m_s": (float(speed.min()), float(speed.max())),
            "inside_human_region_polygon": int(np.sum(in_human_region(self.gait[:, 0], self.gait[:, 1]))),
            "inside_human_region_exact": int(np.sum(in_human_region(self.gait[:, 0], self.gait[:, 1], exact=True))),
            "covered_region_vertices": int(len(self._hull_normalized())),
            "sources": sources,
        }


def _pinv(a: np.ndarray) -> np.ndarray:
    # MATLAB's pinv tolerance, max(size(A)) * norm(A) * eps (numpy's rtol is relative to the
    # largest singular value, which is norm(A))
    return np.linalg.pinv(a, rtol=max(a.shape) * np.finfo(float).eps)


def _hull_slice(poly: np.ndarray, value: float, axis: int):
    """The interval of the other coordinate where the line coord[axis] = value cuts a convex
    polygon, or None if it misses it."""
    other = 1 - axis
    hits = []
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        lo, hi = sorted((a[axis], b[axis]))
        if lo <= value <= hi:
            if a[axis] == b[axis]:
                hits += [a[other], b[other]]
            else:
                t = (value - a[axis]) / (b[axis] - a[axis])
                hits.append(a[other] + t * (b[other] - a[other]))
    return (min(hits), max(hits)) if hits else None


def _parse_row(cells: list[str], col: dict[str, int], where: str) -> BasisPoint:
    if len(cells) != len(col):
        raise LibraryFileError(f"{where}: {len(cells)} cells, the header has {len(col)}")
    values = {}
    for name in LIBRARY_PARAMETER_COLUMNS + GAIT_COLUMNS:
        text = cells[col[name]].strip()
        try:
            v = float(text)
        except ValueError:
            raise LibraryFileError(f"{where}: column {name}: {text!r} is not a number") from None
        if not math.isfinite(v):
            raise LibraryFileError(f"{where}: column {name}: {text!r} is not a finite number")
        values[name] = v
    for name in GAIT_COLUMNS:
        if values[name] <= 0:
            raise LibraryFileError(f"{where}: column {name}: {values[name]:g} must be > 0")
    try:
        params = ControlParameters.from_library_vector([values[c] for c in LIBRARY_PARAMETER_COLUMNS])
    except ControlParameterError as e:
        raise LibraryFileError(f"{where}: {e.reason}") from None
    source = cells[col["source"]].strip()
    if not source:
        raise LibraryFileError(f"{where}: column source is empty; say where the point comes from")
    return BasisPoint(params, values["cadence_steps_per_min"], values["step_length_m"], source,
                      cells[col["measurement"]].strip(), cells[col["date"]].strip(), cells[col["notes"]].strip())


_DEFAULT: GaitLibrary | None = None


def load_library(path: str | pathlib.Path | None = None) -> GaitLibrary:
    """:meth:`GaitLibrary.load`; the shipped default is read once and cached."""
    global _DEFAULT
    if path is not None:
        return GaitLibrary.load(path)
    if _DEFAULT is None:
        _DEFAULT = GaitLibrary.load()
    return _DEFAULT


def interpolate(target_cadence: float, target_step_length: float, method: str = "original",
                allow_extrapolation: bool = False, library: GaitLibrary | str | pathlib.Path | None = None
                ) -> Interpolation:
    """:meth:`GaitLibrary.interpolate` on ``library`` (a GaitLibrary, a path, or None for the
    shipped one)."""
    lib = library if isinstance(library, GaitLibrary) else load_library(library)
    return lib.interpolate(target_cadence, target_step_length, method, allow_extrapolation)


def merge_libraries(libraries: Sequence[GaitLibrary]) -> GaitLibrary:
    """One in-memory library of the rows of ``libraries`` in order, each keeping its source
    columns; LibraryFileError if two rows share a gait point (the recombinations need unique
    points). The libraries must be of one body (a CSV does not record it)."""
    points, seen = [], {}
    for lib in libraries:
        for k, pt in enumerate(lib.points):
            key = (pt.cadence_steps_per_min, pt.step_length_m)
            if key in seen:
                raise LibraryFileError(f"{lib.name}, row {k + 1} has the gait point ({key[0]:g} steps/min, "
                                       f"{key[1]:g} m) of {seen[key]}; gait points must be unique")
            seen[key] = f"{lib.name}, row {k + 1}"
            points.append(pt)
    return library_from_points(points)


def library_from_points(points: Iterable[BasisPoint]) -> GaitLibrary:
    """An in-memory library (e.g. to build a new one, then :meth:`GaitLibrary.write` it)."""
    return GaitLibrary(list(points))
