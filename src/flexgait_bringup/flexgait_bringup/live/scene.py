"""The 3D scene for Foxglove: the plant's /markers (segments, muscles coloured by activation,
feet), the ground reaction of each foot as an arrow at that foot, and the trunk frame
(``world`` -> ``trunk``) from /body_state. No rclpy: messages in, foxglove.messages out.
"""
from __future__ import annotations

import math

from foxglove.messages import (ArrowPrimitive, Color, FrameTransform, FrameTransforms, LinePrimitive,
                               LinePrimitiveLineType, Point3, Pose, Quaternion, SceneEntity, SceneUpdate,
                               SpherePrimitive, Timestamp, Vector3)

WORLD, TRUNK = "world", "trunk"
ARROW_M_PER_N = 1.0 / 1000.0     # ground reaction arrows: 1 m per 1000 N (about 0.8 m at body weight)
MIN_ARROW_N = 5.0                # below this a foot is taken as unloaded: no arrow
FORCE_COLOR = Color(r=0.1, g=0.75, b=0.25, a=0.9)
# the plant's marker namespaces (plant_messages.PlantMessages._markers)
LINE_NAMESPACES = ("segments", "muscles")
FEET_NAMESPACE = "feet"


def timestamp(ns: int) -> Timestamp:
    return Timestamp(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)


def _color(c) -> Color:
    return Color(r=float(c.r), g=float(c.g), b=float(c.b), a=float(c.a))


def _p3(p) -> Point3:
    return Point3(x=float(p.x), y=float(p.y), z=float(p.z))


def rotation_x_to(v) -> tuple:
    """The shortest rotation (x, y, z, w) that turns +x onto the direction of ``v`` (x, y, z)."""
    n = math.sqrt(sum(c * c for c in v))
    x, y, z = (c / n for c in v)
    # q = (w, xyz) = (1 + x, (+x) cross v) = (1 + x, 0, -z, y), normalized: the half-way rotation
    w, qy, qz = 1.0 + x, -z, y
    if w < 1e-9:                   # v points along -x: half a turn about z
        return (0.0, 0.0, 1.0, 0.0)
    s = math.sqrt(w * w + qy * qy + qz * qz)
    return (0.0, qy / s, qz / s, w / s)


def foot_points(markers) -> list:
    """(x, y, z) of each foot (the middle of its heel and ball), left then right, from the
    plant's 'feet' marker (heel_l, ball_l, heel_r, ball_r)."""
    for m in markers.markers:
        if m.ns == FEET_NAMESPACE and len(m.points) == 4:
            p = m.points
            return [((p[i].x + p[i + 1].x) / 2, (p[i].y + p[i + 1].y) / 2, (p[i].z + p[i + 1].z) / 2) for i in (0, 2)]
    return []


def arrows(markers, forces) -> list:
    """[(position, rotation (x, y, z, w), length [m])]: one per foot whose force is at least
    MIN_ARROW_N; ``forces`` = [(fx, fy, fz) left, right] in N."""
    out = []
    for at, f in zip(foot_points(markers), forces):
        mag = math.sqrt(sum(c * c for c in f))
        if math.isfinite(mag) and mag >= MIN_ARROW_N:
            out.append((at, rotation_x_to(f), mag * ARROW_M_PER_N))
    return out


def scene_update(markers, forces=(), stamp_ns: int = 0) -> SceneUpdate:
    """One SceneUpdate: an entity 'body' (lines and spheres from ``markers``) and an entity
    'ground_reaction' (the :func:`arrows`)."""
    ts = timestamp(stamp_ns)
    lines, spheres = [], []
    for m in markers.markers:
        if m.ns in LINE_NAMESPACES:
            lines.append(LinePrimitive(type=LinePrimitiveLineType.LineList, thickness=float(m.scale.x),
                                       points=[_p3(p) for p in m.points], color=_color(m.color),
                                       colors=[_color(c) for c in m.colors] or None))
        elif m.ns == FEET_NAMESPACE:
            d = float(m.scale.x)
            for p, c in zip(m.points, m.colors or [m.color] * len(m.points)):
                spheres.append(SpherePrimitive(pose=Pose(position=Vector3(x=p.x, y=p.y, z=p.z)),
                                               size=Vector3(x=d, y=d, z=d), color=_color(c)))
    grf = [ArrowPrimitive(pose=Pose(position=Vector3(x=at[0], y=at[1], z=at[2]),
                                    orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3])),
                          shaft_length=0.8 * length, shaft_diameter=0.02, head_length=0.2 * length,
                          head_diameter=0.05, color=FORCE_COLOR) for at, q, length in arrows(markers, forces)]
    return SceneUpdate(entities=[
        SceneEntity(timestamp=ts, frame_id=WORLD, id="body", lines=lines, spheres=spheres),
        SceneEntity(timestamp=ts, frame_id=WORLD, id="ground_reaction", arrows=grf)])


def trunk_pose(qpos) -> tuple:
    """((x, y, z), (qx, qy, qz, qw)) of the trunk from the free joint's qpos (MuJoCo's order:
    x, y, z, qw, qx, qy, qz)."""
    x, y, z, qw, qx, qy, qz = (float(v) for v in qpos[:7])
    return (x, y, z), (qx, qy, qz, qw)


def trunk_transform(qpos, stamp_ns: int) -> FrameTransforms:
    """world -> trunk (:func:`trunk_pose`)."""
    (x, y, z), (qx, qy, qz, qw) = trunk_pose(qpos)
    return FrameTransforms(transforms=[FrameTransform(
        timestamp=timestamp(stamp_ns), parent_frame_id=WORLD, child_frame_id=TRUNK,
        translation=Vector3(x=x, y=y, z=z), rotation=Quaternion(x=qx, y=qy, z=qz, w=qw))])
