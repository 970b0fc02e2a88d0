"""Python access to the original model's own generated code, built by build.sh (diagnostics).

    om = OriginalModel()                      # .original_model/original_model.so
    om.set_parameters(propulsion=0.44, ...)   # the model's tunable parameters (rtP), by name
    om.start(simscape_state(plant))           # the Simscape state from a flexgait plant's state
    while om.step(1e-5) == 0: ...

Frames: the Simscape world is x forward, y up, z right; MuJoCo's x forward, y left, z up.
Joint readings of the original: hip pitch, roll (left leg), knee as the internal angles; the
ankle and the right roll with the opposite sign (MODEL_REFERENCE of the project, section 2.3).
"""
from __future__ import annotations

import ctypes
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_BUILD = ROOT / ".original_model"
R_SM = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])      # MuJoCo world -> Simscape world
JOINT_Q = [13, 14, 17, 19, 21, 22, 25, 27]                  # Simscape state: joint angles, in flexgait's
JOINT_V = [15, 16, 18, 20, 23, 24, 26, 28]                  # channel order (hip, roll, knee, ankle; l, r)
JOINT_SIGN = np.array([1, 1, 1, -1, 1, -1, 1, -1.0])        # Simscape reading = sign * internal angle


class OriginalModel:
    def __init__(self, build_dir: pathlib.Path | str = DEFAULT_BUILD):
        build_dir = pathlib.Path(build_dir)
        so = build_dir / "original_model.so"
        if not so.exists():
            raise FileNotFoundError(f"{so}: build it with tools/original_model/build.sh AUTHORS_REPO")
        self.lib = ctypes.CDLL(str(so))
        P = ctypes.POINTER(ctypes.c_double)
        for f in ("om_x", "om_b", "om_p", "om_outputs"):
            getattr(self.lib, f).restype = P
        self.lib.om_step.argtypes = [ctypes.c_double]
        self.lib.om_time.restype = ctypes.c_double
        self.lib.om_error.restype = ctypes.c_char_p
        self.fields = {}
        for line in (build_dir / "names.txt").read_text().split("\n"):
            if line:
                st, name, off, size = line.split()
                self.fields[(st, name)] = (int(off) // 8, int(size) // 8)
        self.nx, self.nb = self.lib.om_nx(), self.lib.om_nb()

    def _array(self, fn, n):
        return np.ctypeslib.as_array(fn(), (n,))

    def parameter(self, name: str) -> np.ndarray:
        o, n = self.fields[("P", name)]
        return self._array(self.lib.om_p, o + n)[o:o + n]

    def set_parameters(self, **values) -> None:
        """Tunable parameters by their rtP names (Target02, Target13, theta0, propulsion, stepDur, v_init, ...)."""
        for name, v in values.items():
            self.parameter(name)[:] = np.atleast_1d(np.asarray(v, float))

    def start(self, simscape_state29: np.ndarray) -> None:
        s = np.ascontiguousarray(simscape_state29, float)
        if self.lib.om_init(s.ctypes.data_as(ctypes.POINTER(ctypes.c_double))):
            raise RuntimeError(f"original model: {self.lib.om_error()}")

    def step(self, dt: float) -> int:
        """One RK4 step; 0, 1 on an error, 2 when the model stops itself (a joint beyond its range)."""
        return self.lib.om_step(dt)

    @property
    def time(self) -> float:
        return self.lib.om_time()

    @property
    def state(self) -> np.ndarray:
        return self._array(self.lib.om_x, self.nx)

    def refresh(self) -> None:
        """Recompute the block outputs at the current state (after :meth:`step` they are those of
        the step's last RK4 stage, 1e-8 apart)."""
        self.lib.om_refresh()

    def signal(self, name: str) -> np.ndarray:
        """A block output (rtB field) or a state (rtX field) by its generated name."""
        if ("B", name) in self.fields:
            o, n = self.fields[("B", name)]
            return self._array(self.lib.om_b, self.nb)[o:o + n].copy()
        o, n = self.fields[("X", name)]
        return self.state[o:o + n].copy()

    def simscape(self) -> np.ndarray:
        return self.state[:29].copy()


def simscape_state(plant) -> np.ndarray:
    """The original's 29 Simscape states for a flexgait plant's current state (3-D model):
    trunk position, quaternion, linear velocity (world), angular velocity (trunk frame), then the
    joints' angles and rates in the original's joint readings."""
    import mujoco

    d = plant.data
    s = np.zeros(29)
    s[0:3] = R_SM @ d.qpos[:3]
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, d.qpos[3:7])
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, (R_SM @ R.reshape(3, 3) @ R_SM.T).flatten())
    s[3:7] = q
    s[7:10] = R_SM @ d.qvel[:3]
    s[10:13] = R_SM @ d.qvel[3:6]
    phi = plant.angles.phi_from_q(d.qpos[plant.JQ])
    phidot = plant.angles.phidot_from_qdot(d.qvel[plant.JD])
    s[JOINT_Q] = JOINT_SIGN * phi
    s[JOINT_V] = JOINT_SIGN * phidot
    return s


def internal_angles(simscape29: np.ndarray) -> np.ndarray:
    return JOINT_SIGN * np.asarray(simscape29)[JOINT_Q]


def mujoco_state(plant, simscape29: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(qpos, qvel) of a flexgait plant (3-D model) for the original's 29 Simscape states: the
    inverse of :func:`simscape_state`."""
    import mujoco

    s = np.asarray(simscape29, float)
    qpos = plant.data.qpos.copy()
    qvel = plant.data.qvel.copy()
    qpos[:3] = R_SM.T @ s[0:3]
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, s[3:7])
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, (R_SM.T @ R.reshape(3, 3) @ R_SM).flatten())
    qpos[3:7] = q
    qvel[:3] = R_SM.T @ s[7:10]
    qvel[3:6] = R_SM.T @ s[10:13]
    phi = JOINT_SIGN * s[JOINT_Q]
    phidot = JOINT_SIGN * s[JOINT_V]
    qpos[plant.JQ] = plant.angles.q_from_phi(phi)
    qvel[plant.JD] = plant.angles.qdot_from_phidot(phidot)
    return qpos, qvel
