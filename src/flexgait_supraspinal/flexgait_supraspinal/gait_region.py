"""The normal human walking region in the cadence–step-length plane, and point-in-region tests.

Gait coordinates throughout: cadence in steps/min, step length in m (one step, heel strike to
the other foot's heel strike), speed = cadence * step_length / 60 in m/s.

The region (paper section 3.2, Fig. 2; MODEL_REFERENCE section 7.3) is the intersection of the
95% intervals of human data (Inman et al. 1981) for cadence, step length and speed. The original
code (``LinearCombinationsNN.m``) draws it as a 6-vertex polygon whose two speed edges are chords
of the hyperbolas cadence * step_length = const; :data:`HUMAN_REGION_POLYGON` keeps those
vertices, and ``in_human_region(..., exact=True)`` tests the three intervals themselves.

The cadence and step-length intervals also set the range normalization of the original
interpolation code (:func:`normalize_gait`), so they live here once.
"""
from __future__ import annotations

import numpy as np

# 95% intervals of normal human walking [Inman 1981, via MODEL_REFERENCE 7.3]. The step-length
# interval is the stride interval 1.25-1.85 m halved.
HUMAN_CADENCE_STEPS_PER_MIN = (91.0, 135.0)
HUMAN_STEP_LENGTH_M = (0.625, 0.925)
# The speed interval is quoted as "about" 1.105-1.80 m/s; with these bounds the exact test
# counts 81 of the 98 original basis points inside, as MODEL_REFERENCE 7.1 states.
HUMAN_SPEED_M_S = (1.105, 1.80)

# The repo's polygon, (cadence [steps/min], step length [m]), clockwise from the top-left
# corner [R:LinearCombinationsNN.m]. Its speed edges are straight chords, so it holds slightly
# more than the exact intersection (83 of the 98 original basis points).
HUMAN_REGION_POLYGON = (
    (91.0, 0.925),
    (116.8, 0.925),
    (135.0, 0.800),
    (135.0, 0.625),
    (106.2, 0.625),
    (91.0, 0.7284),
)

# Boundary tolerance in range-normalized units (1 = the width of a human interval): points on
# an edge, e.g. a library point that is a vertex of its own hull, count as inside.
_BOUNDARY_TOL = 1e-9


def normalize_gait(cadence_steps_per_min, step_length_m):
    """Range-normalized gait coordinates of the original code (MODEL_REFERENCE 7.2 step 1).

    c_n = (c - 91) / (135 - 91),  s_n = (s - 0.625) / (0.925 - 0.625): the human cadence and
    step-length intervals map to [0, 1]. Accepts scalars or arrays; returns an array (..., 2).
    """
    c0, c1 = HUMAN_CADENCE_STEPS_PER_MIN
    s0, s1 = HUMAN_STEP_LENGTH_M
    c = (np.asarray(cadence_steps_per_min, dtype=float) - c0) / (c1 - c0)
    s = (np.asarray(step_length_m, dtype=float) - s0) / (s1 - s0)
    return np.stack(np.broadcast_arrays(c, s), axis=-1)


def denormalize_gait(normalized):
    """Inverse of :func:`normalize_gait`: (..., 2) normalized -> (cadence, step_length) arrays."""
    n = np.asarray(normalized, dtype=float)
    c0, c1 = HUMAN_CADENCE_STEPS_PER_MIN
    s0, s1 = HUMAN_STEP_LENGTH_M
    return c0 + n[..., 0] * (c1 - c0), s0 + n[..., 1] * (s1 - s0)


def convex_hull(points) -> np.ndarray:
    """Vertices of the convex hull of 2-D points, counter-clockwise (Andrew's monotone chain).

    Collinear boundary points are dropped. Raises ValueError for fewer than 3 non-collinear
    points, since such a set covers no area.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise ValueError(f"convex_hull: expected an (n, 2) array of points, got shape {pts.shape}")
    order = np.lexsort((pts[:, 1], pts[:, 0]))
    pts = pts[order]

    def half(seq):
        chain: list[np.ndarray] = []
        for p in seq:
            while len(chain) >= 2 and _cross(chain[-2], chain[-1], p) <= 0.0:
                chain.pop()
            chain.append(p)
        return chain

    lower = half(pts)
    upper = half(pts[::-1])
    hull = np.array(lower[:-1] + upper[:-1])
    if len(hull) < 3:
        raise ValueError(f"convex_hull: the {len(pts)} points are collinear or coincide; they cover no area")
    return hull


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def points_in_polygon(points, polygon, tol: float = 0.0) -> np.ndarray:
    """Boolean mask: which (n, 2) points lie inside or on the edge of a simple polygon.

    Even-odd ray casting; a point within ``tol`` (distance, in the points' own units) of an
    edge counts as inside.
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    poly = np.asarray(polygon, dtype=float)
    x, y = pts[:, 0], pts[:, 1]
    inside = np.zeros(len(pts), dtype=bool)
    on_edge = np.zeros(len(pts), dtype=bool)
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        crosses = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_at_y = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x < x_at_y)
        # distance to the segment, for the boundary tolerance
        dx, dy = x2 - x1, y2 - y1
        seg2 = dx * dx + dy * dy
        t = np.clip(((x - x1) * dx + (y - y1) * dy) / seg2, 0.0, 1.0) if seg2 > 0 else np.zeros_like(x)
        dist2 = (x - (x1 + t * dx)) ** 2 + (y - (y1 + t * dy)) ** 2
        on_edge |= dist2 <= tol * tol
    return inside | on_edge


def in_human_region(cadence_steps_per_min, step_length_m, exact: bool = False):
    """Whether gait points lie in the normal human walking region (MODEL_REFERENCE 7.3).

    ``exact=False``: inside the repo's 6-vertex polygon :data:`HUMAN_REGION_POLYGON`.
    ``exact=True``: cadence, step length and speed = c * s / 60 all inside their intervals.
    Boundaries count as inside. Scalars give a bool, arrays a boolean array.
    """
    c = np.asarray(cadence_steps_per_min, dtype=float)
    s = np.asarray(step_length_m, dtype=float)
    scalar = c.ndim == 0 and s.ndim == 0
    c, s = np.broadcast_arrays(np.atleast_1d(c), np.atleast_1d(s))
    if exact:
        v = c * s / 60.0
        mask = ((c >= HUMAN_CADENCE_STEPS_PER_MIN[0]) & (c <= HUMAN_CADENCE_STEPS_PER_MIN[1])
                & (s >= HUMAN_STEP_LENGTH_M[0]) & (s <= HUMAN_STEP_LENGTH_M[1])
                & (v >= HUMAN_SPEED_M_S[0]) & (v <= HUMAN_SPEED_M_S[1]))
    else:
        # in normalized units, so that the edge tolerance means the same along both axes
        poly = normalize_gait(*np.array(HUMAN_REGION_POLYGON).T)
        mask = points_in_polygon(normalize_gait(c.ravel(), s.ravel()), poly, _BOUNDARY_TOL).reshape(c.shape)
    return bool(mask.ravel()[0]) if scalar else mask
