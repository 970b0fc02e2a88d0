"""Channel order of muscles, joints and legs: declared once, by the model parameter file.

Every array indexed by muscle or joint, in the cores and in the messages, uses this order.
``layout_id`` (a short hash of the names) travels in every message so that a receiver can
refuse a sender whose order differs. ``Named`` gives readable access: ``afferent.force['SOL_r']``.
"""
from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass

import numpy as np

LEGS = ("l", "r")
LEFT, RIGHT = 0, 1


def _count_of(names: str) -> property:
    """A read-only property: how many entries the tuple field ``names`` holds."""
    return property(lambda self: len(getattr(self, names)))


@dataclass(frozen=True)
class Layout:
    muscles: tuple[str, ...]         # e.g. HAB_l ... TA_l, HAB_r ... TA_r
    joints: tuple[str, ...]          # e.g. hip_flex_l, hip_abd_l, knee_l, ankle_l, ..._r
    muscle_types: tuple[str, ...]    # HAB ... TA (one leg)
    joint_types: tuple[str, ...]     # hip_flex, hip_abd, knee, ankle

    @classmethod
    def from_params(cls, p) -> "Layout":
        """The layout a model parameter file declares (``p``: flexgait_sim.params.ModelParams; read
        by its names only, so that this shared package does not depend on the body's)."""
        return cls(muscles=tuple(p.muscle_names), joints=tuple(p.joint_names),
                   muscle_types=tuple(m.name for m in p.muscles), joint_types=tuple(j.name for j in p.joints))

    # the channel counts, of both legs and of one leg
    n_muscles = _count_of("muscles")
    n_joints = _count_of("joints")
    muscles_per_leg = _count_of("muscle_types")
    joints_per_leg = _count_of("joint_types")

    @functools.cached_property     # every message carries it: hash once (frozen, so it cannot go stale)
    def layout_id(self) -> str:
        blob = ",".join(self.muscles) + ";" + ",".join(self.joints)
        return "fg1-" + hashlib.sha256(blob.encode()).hexdigest()[:10]

    def muscle(self, name: str) -> int:
        """Channel index of a muscle, e.g. ``muscle('SOL_r')``."""
        try:
            return self.muscles.index(name)
        except ValueError:
            raise KeyError(f"unknown muscle '{name}'; known: {', '.join(self.muscles)}") from None

    def joint(self, name: str) -> int:
        """Channel index of a joint, e.g. ``joint('knee_l')``."""
        try:
            return self.joints.index(name)
        except ValueError:
            raise KeyError(f"unknown joint '{name}'; known: {', '.join(self.joints)}") from None

    def muscle_type_index(self, kind: str) -> int:
        """Index of a muscle type within one leg (``'VAS'`` -> 6)."""
        return self.muscle_types.index(kind)

    def joint_type_index(self, kind: str) -> int:
        return self.joint_types.index(kind)

    def leg_muscles(self, leg: int) -> slice:
        n = self.muscles_per_leg
        return slice(leg * n, (leg + 1) * n)

    def leg_joints(self, leg: int) -> slice:
        n = self.joints_per_leg
        return slice(leg * n, (leg + 1) * n)

    def check(self, layout_id: str, where: str = "message") -> None:
        """Raise if a received ``layout_id`` is not this layout."""
        if layout_id != self.layout_id:
            raise ValueError(f"{where}: channel layout '{layout_id}' differs from this model's "
                             f"'{self.layout_id}' (muscles {','.join(self.muscles)})")


class Named:
    """Read-only named view over a channel array: ``Named(layout.muscles, F)['SOL_r']``."""

    __slots__ = ("_names", "_values")

    def __init__(self, names, values):
        self._names = tuple(names)
        self._values = np.asarray(values)

    def __getitem__(self, name: str):
        try:
            return self._values[..., self._names.index(name)]
        except ValueError:
            raise KeyError(f"unknown channel '{name}'; known: {', '.join(self._names)}") from None

    def as_dict(self) -> dict:
        return {n: self._values[..., i] for i, n in enumerate(self._names)}

    def __repr__(self) -> str:
        return "Named(" + ", ".join(f"{n}={np.round(self._values[..., i], 4)}" for i, n in enumerate(self._names)) + ")"
