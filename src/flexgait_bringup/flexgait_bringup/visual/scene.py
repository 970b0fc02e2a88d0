"""Scene decoration: muscle lines coloured by activation, foot contacts, ground reaction forces.

Muscle paths are schematic but follow the model's own moment-arm data (flexgait_sim.muscles):
for each joint a muscle spans, its line passes the joint axis at the muscle's moment arm r, on
the side where pulling turns the joint the way the model's torque sign says. With the joint
torque tau_phi = -s r F (internal convention) and q = (phi - offset) / sign, a line parallel to
the segment (world z at the reference pose) offset by r u from the axis a gives
tau_q = r F a . (u x z), so u = -s sign (z x a) / |z x a|: HFL, RF, VAS and TA in front, GLU,
HAM, BFSH, GAS and SOL behind, HAB lateral and HAD medial. All points are placed at the
reference pose (every hinge at q = 0, where the segment frames coincide) and then carried by
their segments.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from flexgait_sim.mjcf import FOOT_SPHERES
from flexgait_sim.muscles import MODEL_CONST, MODEL_NONE, P_C0, P_PHIMAX, P_R0, P_RMAX, P_S, MuscleSet

N_PER_M_ARROW = 1000.0          # ground-reaction arrows: 1 m per 1000 N
ARROW_MIN_N = 5.0               # smaller forces (noise of a lifting foot) draw no arrow
ARROW_TOWARD_CAMERA_M = 0.35    # arrows are drawn this much nearer the camera (see Decorator.decorate)
CONTACT_TOL_M = 0.002           # a contact sphere this close to the floor counts as touching
SINGLE_JOINT_DEPTH = 0.4        # origin/insertion of a one-joint muscle: this fraction along its segment
MULTI_JOINT_DEPTH = 0.1         # a multi-joint muscle spans the middle segment, its ends lie near the joints
MUSCLE_SPREAD_M = 0.008         # side-by-side spacing of muscles that share a joint side (lateral)
_Z = np.array([0.0, 0.0, 1.0])

BLUE = np.array([0.15, 0.35, 1.0])
RED = np.array([1.0, 0.12, 0.08])


def activation_rgba(a: float) -> np.ndarray:
    """Blue at activation 0, red at 1 (linear in between), opaque."""
    a = min(max(float(a), 0.0), 1.0) if math.isfinite(a) else 0.0
    return np.append((1.0 - a) * BLUE + a * RED, 1.0).astype(np.float32)


@dataclass
class MusclePath:
    name: str
    bodies: np.ndarray      # (k,) body id of each path point
    local: np.ndarray       # (k, 3) point in its body's frame [m]
    radius: float           # drawn capsule radius [m]


def _segment_length(p, body: str) -> float:
    seg = p.section("segments")
    kind = body.rsplit("_", 1)[0]
    if kind == "trunk":
        return float(seg["trunk"]["box_size_m"][2]) / 2.0
    if kind == "foot":
        return float(seg["foot"]["ankle_height_m"])
    return float(seg[kind]["length_m"])


def _neutral_arm(ms: MuscleSet, i: int, k: int, phi: float) -> float:
    """Moment arm [m] of pair k of muscle i at internal angle phi (as in muscles.mtu_geometry)."""
    row = ms.PP[i, k]
    if ms.PM[i, k] == MODEL_CONST:
        return float(row[P_R0])
    d = phi - row[P_PHIMAX]
    return float(row[P_RMAX] - row[P_C0] * d * d)


def muscle_paths(p, model: mujoco.MjModel) -> list[MusclePath]:
    """Path points of every muscle (channel order) on the segments of ``model``."""
    from flexgait_common.layout import Layout

    ms = MuscleSet(p)
    layout = Layout.from_params(p)
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    mujoco.mj_kinematics(model, data)
    joints = {j.name: j for j in p.joints}
    fmax = float(ms.f_max.max())
    out = []
    for i, name in enumerate(layout.muscles):
        leg = name.rsplit("_", 1)[1]
        lateral = np.array([0.0, 1.0 if leg == "l" else -1.0, 0.0])
        k_in_leg = i % layout.muscles_per_leg
        spread = (k_in_leg - (layout.muscles_per_leg - 1) / 2.0) * MUSCLE_SPREAD_M
        pairs = []
        for k in range(2):
            if ms.PM[i, k] == MODEL_NONE:
                continue
            jtype = layout.joints[ms.PJ[i, k]].rsplit("_", 1)[0]
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{jtype}_{leg}")
            if jid < 0:      # a joint the model variant lacks (sagittal: no hip ab/adduction)
                continue
            axis = np.array(data.xaxis[jid])
            side = np.cross(_Z, axis)
            if np.linalg.norm(side) < 1e-9:
                continue
            j = joints[jtype]
            u = -ms.PP[i, k, P_S] * j.sign * side / np.linalg.norm(side)
            r = _neutral_arm(ms, i, k, j.offset)      # q = 0 means phi = offset
            body = int(model.jnt_bodyid[jid])
            off = r * u + spread * abs(axis[1]) * lateral   # side by side only across sagittal hinges
            pairs.append((np.array(data.xanchor[jid]), off, body, int(model.body_parentid[body])))
        if not pairs:
            continue
        depth = SINGLE_JOINT_DEPTH if len(pairs) == 1 else MULTI_JOINT_DEPTH
        anchor0, off0, _, prox = pairs[0]
        anchor1, off1, dist, _ = pairs[-1]
        pts = [(prox, anchor0 + off0 + depth * _segment_length(p, model.body(prox).name) * _Z)]
        for anchor, off, _, parent in pairs[1:]:
            pts.append((parent, anchor + off))    # crosses each further joint on its side
        pts.append((dist, anchor1 + off1 - depth * _segment_length(p, model.body(dist).name) * _Z))
        bodies = np.array([b for b, _ in pts], dtype=int)
        local = np.array([data.xmat[b].reshape(3, 3).T @ (w - data.xpos[b]) for b, w in pts])
        radius = 0.003 + 0.007 * math.sqrt(ms.f_max[i] / fmax)
        out.append(MusclePath(name=name, bodies=bodies, local=local, radius=radius))
    return out


class Decorator:
    """Adds muscles, contact highlights and ground-reaction arrows to a rendered scene."""

    def __init__(self, p, model: mujoco.MjModel):
        self.model = model
        self.paths = muscle_paths(p, model)
        from flexgait_common.layout import Layout
        self.muscle_index = {n: i for i, n in enumerate(Layout.from_params(p).muscles)}
        self.radius = float(p.section("contact")["sphere_radius_m"])
        self.spheres = []
        for leg in p.legs:
            self.spheres.append([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{nm}_{leg}")
                                 for nm in FOOT_SPHERES])

    def world_points(self, data: mujoco.MjData, path: MusclePath) -> np.ndarray:
        """World positions of a muscle's path points in the current pose."""
        R = data.xmat[path.bodies].reshape(-1, 3, 3)
        return data.xpos[path.bodies] + np.einsum("kij,kj->ki", R, path.local)

    def touching(self, data: mujoco.MjData, leg: int, in_contact: bool) -> list[int]:
        """Contact spheres of one foot drawn as touching: those at the floor while the foot's
        recorded contact flag is set (the lowest one if none is that close)."""
        if not in_contact:
            return []
        ids = self.spheres[leg]
        z = np.array([data.geom_xpos[g][2] - self.radius for g in ids])
        near = [g for g, h in zip(ids, z) if h <= CONTACT_TOL_M]
        return near or [ids[int(np.argmin(z))]]

    def decorate(self, scene: mujoco.MjvScene, data: mujoco.MjData, activation=None, grf=None,
                 contact=None) -> None:
        """Append the decoration geoms to ``scene`` (after ``update_scene``).

        A ground reaction force points along the stance leg, so its arrow would run inside the
        shank and its muscles. Each end of the arrow is therefore moved ARROW_TOWARD_CAMERA_M
        toward the camera along its own viewing ray: it lands on the same pixel, in front of
        the body (the picture is unchanged except for a slightly thicker arrow).
        """
        cam = (np.array(scene.camera[0].pos) + np.array(scene.camera[1].pos)) / 2
        if activation is not None and len(activation):
            for path in self.paths:
                a = activation[self.muscle_index[path.name]]
                pts = self.world_points(data, path)
                rgba = activation_rgba(a)
                for k in range(len(pts) - 1):
                    _connector(scene, mujoco.mjtGeom.mjGEOM_CAPSULE, path.radius, pts[k], pts[k + 1], rgba)
        for leg in range(2):
            on = bool(contact[leg]) if contact is not None else False
            touch = self.touching(data, leg, on)
            for g in touch:
                pos = np.array(data.geom_xpos[g])
                _add(scene, mujoco.mjtGeom.mjGEOM_SPHERE, np.array([0.018, 0.0, 0.0]), pos,
                     np.array([0.1, 0.85, 0.25, 0.9], np.float32))
            if grf is None:
                continue
            f = np.asarray(grf[3 * leg:3 * leg + 3], dtype=float)
            mag = float(np.linalg.norm(f))
            if not math.isfinite(mag) or mag < ARROW_MIN_N:
                continue
            ids = touch or self.spheres[leg]
            base = np.mean([data.geom_xpos[g] for g in ids], axis=0)
            base[2] = max(base[2] - self.radius, 0.0)    # from the sole, where the force acts
            _connector(scene, mujoco.mjtGeom.mjGEOM_ARROW, 0.012, _toward(cam, base),
                       _toward(cam, base + f / N_PER_M_ARROW), np.array([1.0, 0.75, 0.05, 1.0], np.float32))


def _toward(cam, p, d: float = ARROW_TOWARD_CAMERA_M) -> np.ndarray:
    """``p`` moved by d along the ray to the camera (at most half-way): same pixel, nearer."""
    ray = cam - p
    n = float(np.linalg.norm(ray))
    return p + ray / n * min(d, 0.5 * n) if n > 0 else p


def _add(scene, gtype, size, pos, rgba, mat=None):
    if scene.ngeom >= scene.maxgeom:
        return None
    g = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(g, gtype, np.asarray(size, float), np.asarray(pos, float),
                        np.eye(3).ravel() if mat is None else mat, rgba)
    scene.ngeom += 1
    return g


def _connector(scene, gtype, width, p0, p1, rgba):
    if np.linalg.norm(np.asarray(p1) - np.asarray(p0)) < 1e-6:
        return
    g = _add(scene, gtype, np.zeros(3), np.zeros(3), rgba)
    if g is not None:
        mujoco.mjv_connector(g, gtype, float(width), np.asarray(p0, float), np.asarray(p1, float))
        if gtype == mujoco.mjtGeom.mjGEOM_ARROW:
            # MuJoCo draws an arrow (shaft and head) over half of size[2]; double it so that the
            # drawn arrow ends at p1 (checked against the projection of p1 in a test render)
            g.size[2] *= 2.0
