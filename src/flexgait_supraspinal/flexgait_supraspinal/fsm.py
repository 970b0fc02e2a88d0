"""The gait state machine (MODEL_REFERENCE 5.1; the original's Stateflow chart).

States (the swinging leg and its sub-phase; the other leg is the stance leg):
  S0 early swing right -> (time in state >= 0.6 T_sw) -> S1 late swing right
  S1 late swing right  -> (right foot in contact)     -> S2 early swing left
  S2 early swing left  -> (time in state >= 0.6 T_sw) -> S3 late swing left
  S3 late swing left   -> (left foot in contact)      -> S0
The run starts in S0. Late-swing exits test the contact *level*: a swing foot already down when
late swing begins starts stance at once. ``T_sw`` is read live, so a parameter change acts
within the current state. Switches happen at the tick their condition is met.
"""
from __future__ import annotations

from dataclasses import dataclass

from flexgait_common.compiled import kernel
from flexgait_common.layout import LEFT, RIGHT
from flexgait_common.signals import DescendingLayout

S0, S1, S2, S3 = 0, 1, 2, 3
STATE_NAMES = ("early swing right", "late swing right", "early swing left", "late swing left")
EARLY_FRACTION = 0.6


@kernel
def next_state(state: int, entered_s: float, t_s: float, contact_left: bool, contact_right: bool,
               swing_duration_s: float) -> int:
    """The state after applying the current state's exit condition at ``t_s`` (``state`` itself if
    the condition does not hold). Compiled, so that the fused in-process loop runs this very code."""
    if state == S0 or state == S2:
        # timed: 0.6 T_sw after entering early swing (1e-9 absorbs float round-off of tick times)
        if t_s - entered_s >= EARLY_FRACTION * swing_duration_s - 1e-9:
            return state + 1
        return state
    swing_contact = contact_right if state == S1 else contact_left
    if swing_contact:
        return (state + 1) % 4
    return state


@dataclass
class GaitStateMachine:
    state: int = S0
    entered_s: float = 0.0          # simulated time the current state began
    swing_started_s: float = 0.0    # simulated time the current swing began (early swing entry)
    transitions: int = 0

    def reset(self, t_s: float = 0.0) -> None:
        self.state, self.entered_s, self.swing_started_s, self.transitions = S0, t_s, t_s, 0

    @property
    def swing_leg(self) -> int:
        return RIGHT if self.state in (S0, S1) else LEFT

    @property
    def stance_leg(self) -> int:
        return 1 - self.swing_leg

    @property
    def early(self) -> bool:
        return self.state in (S0, S2)

    def time_in_state(self, t_s: float) -> float:
        return t_s - self.entered_s

    def late_time(self, t_s: float) -> float:
        """Time since late swing began (0 during early swing)."""
        return 0.0 if self.early else t_s - self.entered_s

    def update(self, t_s: float, contact_left: bool, contact_right: bool, swing_duration_s: float) -> bool:
        """Apply the exit condition of the current state at time ``t_s``; True if it switched."""
        st = self.state
        nxt = next_state(st, self.entered_s, t_s, bool(contact_left), bool(contact_right), swing_duration_s)
        if nxt == st:
            return False
        self._enter(nxt, t_s)
        if st == S1 or st == S3:      # a foot strike ends late swing: the other leg's swing begins
            self.swing_started_s = t_s
        return True

    def _enter(self, state: int, t_s: float) -> None:
        self.state = state
        self.entered_s = t_s
        self.transitions += 1

    def leg_phases(self) -> tuple[int, int]:
        """Per leg (left, right): DescendingLayout.PHASE_* of the current state."""
        sw = DescendingLayout.PHASE_EARLY_SWING if self.early else DescendingLayout.PHASE_LATE_SWING
        if self.swing_leg == RIGHT:
            return DescendingLayout.PHASE_STANCE, sw
        return sw, DescendingLayout.PHASE_STANCE
