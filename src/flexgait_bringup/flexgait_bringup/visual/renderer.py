"""Offscreen frames of the plant: replay a state into the rendering model, decorate, render.

The rendering model is generated from the run's own parameter file (with the floor texture,
skybox and tracking cameras of ``mjcf.build_model(p, visual_extras=True)``). Body segments are
drawn translucent so that the muscle lines inside them stay visible.
"""
from __future__ import annotations

import math

import numpy as np

from ..closing import ClosedOnExit
from .errors import VisualError
from .gl import open_renderer

CAMERAS = ("follow", "side", "front")
FOLLOW_DISTANCE_M = 3.0          # 'follow': free camera this far from the trunk, from the side
FOLLOW_ELEVATION_DEG = -8.0      # slightly from above, so that the feet and the floor show
FOLLOW_LOOKAT_Z_M = 0.85         # fixed height: the vertical bob of walking would shake the view
BODY_ALPHA = 0.55                # translucent segments (muscles inside them stay visible)
BODY_GROUPS = (1, 2)             # geom groups of the body: contact spheres, segment shapes (mjcf.py)
QUALITIES = ("high", "fast")     # high: 4x multisampling and shadows; fast: neither (about 4x faster in Mesa's software GL)


class StateSampler:
    """Body state at arbitrary times from a :class:`run.BodyTimeline`.

    Rule: linear interpolation between the two samples that bracket t (quaternions of free and
    ball joints by normalized linear interpolation, sign-aligned); the contact flags are those of
    the sample at or before t (a contact holds until the next sample says otherwise). Times
    outside the recording take the first or last sample.
    """

    def __init__(self, body, model):
        import mujoco

        self.body = body
        quat = []
        for j in range(model.njnt):
            adr = int(model.jnt_qposadr[j])
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                quat.append(adr + 3)
            elif model.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL:
                quat.append(adr)
        self.quat = quat

    def index(self, t: float) -> tuple[int, int, float]:
        """(i0, i1, w): the state at t is (1 - w) sample i0 + w sample i1."""
        ts = self.body.t
        if t <= ts[0]:
            return 0, 0, 0.0
        if t >= ts[-1]:
            n = len(ts) - 1
            return n, n, 0.0
        i1 = int(np.searchsorted(ts, t, side="right"))
        i0 = i1 - 1
        span = ts[i1] - ts[i0]
        return i0, i1, float((t - ts[i0]) / span) if span > 0 else 0.0

    def at(self, t: float) -> dict:
        """qpos, activation, grf, contact at time t (see the class docstring for the rule)."""
        b = self.body
        i0, i1, w = self.index(t)

        def lerp(x):
            return x[i0] if w == 0.0 else (1.0 - w) * x[i0] + w * x[i1]

        qpos = np.array(lerp(b.qpos))
        for a in self.quat:
            q0, q1 = b.qpos[i0, a:a + 4], b.qpos[i1, a:a + 4]
            if np.dot(q0, q1) < 0:       # q and -q are the same rotation: take the short way
                q1 = -q1
            q = (1.0 - w) * q0 + w * q1
            n = np.linalg.norm(q)
            qpos[a:a + 4] = q / n if n > 0 else (1.0, 0.0, 0.0, 0.0)
        return {"t": float(t), "qpos": qpos, "activation": lerp(b.activation) if b.activation.size else None,
                "grf": lerp(b.grf), "contact": b.contact[i0]}


class FrameRenderer(ClosedOnExit):
    """Renders plant states of one model: ``render(qpos, activation, grf, contact) -> (H, W, 3) uint8``."""

    def __init__(self, params, width: int = 640, height: int = 480, camera: str = "follow", *,
                 quality: str = "high"):
        import mujoco

        from flexgait_sim import mjcf

        from .scene import Decorator

        if camera not in CAMERAS:
            raise VisualError(f"camera {camera!r} is not one of {', '.join(CAMERAS)}")
        if quality not in QUALITIES:
            raise VisualError(f"quality {quality!r} is not one of {', '.join(QUALITIES)}")
        for what, v in (("width", width), ("height", height)):
            if not isinstance(v, (int, np.integer)) or not 16 <= v <= 8192:
                raise VisualError(f"{what} {v!r} is not allowed: a whole number of pixels from 16 to 8192")
        self.params = params
        self.width, self.height = int(width), int(height)
        self.camera_name = camera
        self.model = mjcf.build_model(params, visual_extras=True)
        for g in range(self.model.ngeom):
            if self.model.geom_group[g] == 2:
                self.model.geom_rgba[g, 3] = BODY_ALPHA
        self.data = mujoco.MjData(self.model)
        self.trunk = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self.decorator = Decorator(params, self.model)
        self._shadows = quality == "high"
        if quality == "fast":
            self.model.vis.quality.offsamples = 0     # read when the GL context is made
        self.renderer = open_renderer(self.model, self.height, self.width)
        self.scene = self.renderer.scene
        self._opt_body = mujoco.MjvOption()
        self._opt_empty = mujoco.MjvOption()
        for g in BODY_GROUPS:
            self._opt_empty.geomgroup[g] = 0
        if camera == "follow":
            cam = mujoco.MjvCamera()
            cam.type = mujoco.mjtCamera.mjCAMERA_FREE
            cam.distance = FOLLOW_DISTANCE_M
            cam.azimuth = 90.0            # from -y looking along +y (the walker's right side), x to the right
            cam.elevation = FOLLOW_ELEVATION_DEG
            self._cam = cam
        else:
            self._cam = camera

    def set_state(self, qpos) -> None:
        """Pose the model (positions only; the velocities do not change a picture)."""
        import mujoco

        qpos = np.asarray(qpos, dtype=float)
        if qpos.shape != (self.model.nq,):
            raise VisualError(f"qpos has {qpos.size} values, the model has nq = {self.model.nq}")
        self.data.qpos[:] = qpos
        self.data.qvel[:] = 0.0
        mujoco.mj_forward(self.model, self.data)   # kinematics, and the COM the tracking cameras follow
        if self.camera_name == "follow":
            x, y, _ = self.data.xpos[self.trunk]
            self._cam.lookat[:] = (x, y, FOLLOW_LOOKAT_Z_M)

    def render(self, qpos, activation=None, grf=None, contact=None, *, body: bool = True,
               decorations: bool = True) -> np.ndarray:
        """One frame. ``body=False`` leaves the body out (the empty scene), ``decorations=False``
        the muscles, contacts and force arrows."""
        import mujoco

        self.set_state(qpos)
        self.renderer.update_scene(self.data, camera=self._cam, scene_option=self._opt_body if body else self._opt_empty)
        # the floor's reflection renders the scene a second time for a faint mirror image
        self.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        self.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = int(self._shadows)
        if body and decorations:
            self.decorator.decorate(self.scene, self.data, activation, grf, contact)
        return self.renderer.render()

    def project(self, points) -> np.ndarray:
        """Pixel coordinates (u right, v down, float) of world points in the last rendered frame.

        Uses the scene's own OpenGL camera: the mean of its two eye cameras (what a mono render
        draws), a perspective frustum from its near plane, with the half width set from the image
        aspect ratio when the frustum leaves it 0 (as ``mjr_render`` does).
        """
        cams = self.scene.camera
        pos = (np.array(cams[0].pos) + np.array(cams[1].pos)) / 2
        fwd = (np.array(cams[0].forward) + np.array(cams[1].forward)) / 2
        up = (np.array(cams[0].up) + np.array(cams[1].up)) / 2
        fwd /= np.linalg.norm(fwd)
        up -= fwd * (up @ fwd)
        up /= np.linalg.norm(up)
        right = np.cross(fwd, up)
        c = cams[0]
        near, bottom, top, center = c.frustum_near, c.frustum_bottom, c.frustum_top, c.frustum_center
        half = c.frustum_width if c.frustum_width > 0 else 0.5 * self.width / self.height * (top - bottom)
        pts = np.atleast_2d(np.asarray(points, dtype=float)) - pos
        xc, yc, zc = pts @ right, pts @ up, pts @ fwd
        if c.orthographic:
            xn, yn = xc, yc
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                xn, yn = near * xc / zc, near * yc / zc
        u = (xn - (center - half)) / (2 * half) * self.width
        v = (top - yn) / (top - bottom) * self.height
        return np.stack([u, v], axis=-1)

    def close(self) -> None:
        self.renderer.close()


def frame_times(t_from: float, t_to: float, fps: float) -> np.ndarray:
    """Frame times t_from + i / fps for every i with that time before t_to (half-open interval)."""
    # ceil: i / fps < t_to - t_from; the tolerance keeps an exact multiple (2 s at 30 fps: 60) exact
    n = int(math.ceil((t_to - t_from) * fps - 1e-6))
    return t_from + np.arange(max(n, 0)) / fps
