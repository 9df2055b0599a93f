"""The controller's fail-safe state machine, without ROS (docs/nodes.md, docs/reliability.md).

running → (an input not refreshed for ``ticks`` watchdog ticks) → safe: the safe effort of
``core.safety.SafeEffort`` from the last effort sent → (both inputs fresh at a sample) →
running, the law's effort blended in from the safe one over ``safety.blend_time``.
A tick that comes more than ``STALL_TICKS`` tick periods after the previous one means this
process itself was not running (a collector pause, the scheduler): its inputs may be queued
unread, so the stall is counted (``stalls``) and the inputs' ages restart instead of sending
the safe effort.
The node feeds it inputs and ticks and sends what it returns; time since going safe comes
from an injected clock (s, monotonic), so tests drive it with a fake one.
"""

from __future__ import annotations

from collections.abc import Callable

from .mat2 import Vec2
from .safety import SafeEffort, SafetyParams, Watchdog

INPUTS = ("joint_states", "wrench")
LOCKSTEP_TICK_S = 0.1  # s per watchdog tick in lockstep (model time runs at machine speed)
LOCKSTEP_TIMEOUT_S = 3.0  # s of wall time without samples before a lockstep controller goes safe
STALL_TICKS = 5  # a tick this many tick periods late: the process stalled, not its inputs


def watchdog_timing(params: SafetyParams, period: float, realtime: bool) -> tuple[float, int]:
    """(tick in s, ticks to stale). Realtime ticks every period. In lockstep samples come as
    fast as the machine allows and model time stops whenever the plant does, so the watchdog
    counts 0.1 s ticks and waits at least LOCKSTEP_TIMEOUT_S: a slow machine is no fault."""
    if realtime:
        return period, params.timeout_periods
    return LOCKSTEP_TICK_S, max(params.timeout_periods, round(LOCKSTEP_TIMEOUT_S / LOCKSTEP_TICK_S))


class FailSafe:
    """Watchdog, safe effort (hold then decay, or zero) and the blended return to the law."""

    def __init__(self, params: SafetyParams, period: float, realtime: bool,
                 clock: Callable[[], float]) -> None:
        self.clock = clock
        self.period = period
        self.realtime = realtime
        self.dogs = {name: Watchdog(1) for name in INPUTS}
        self.set_params(params)
        self.last_tau: Vec2 = (0.0, 0.0)  # the last effort sent, by the law or by us
        self.safe_since: float | None = None  # clock() when we went safe
        self.safe_from: Vec2 = (0.0, 0.0)
        self.safe_events = 0
        self.stalls = 0  # ticks that came late: this process was not running
        self._last_tick: float | None = None
        self.why = ""  # why we are safe ('' while running)
        self._resume_left = 0.0  # s of blend left
        self._resume_from: Vec2 = (0.0, 0.0)

    def set_params(self, params: SafetyParams) -> None:
        """New safety settings (live); watchdog ages are kept."""
        self.params = params
        self.tick_s, ticks = watchdog_timing(params, self.period, self.realtime)
        for dog in self.dogs.values():
            dog.timeout = ticks
        self.safe_effort = SafeEffort(params)

    @property
    def safe(self) -> bool:
        return self.safe_since is not None

    def fresh(self, name: str) -> None:
        """Input ``name`` (one of INPUTS) arrived valid."""
        self.dogs[name].fresh()

    def sent(self, tau: Vec2) -> None:
        """What went to the actuators (the safe effort holds from here)."""
        self.last_tau = tau

    def tick(self) -> tuple[Vec2 | None, bool]:
        """One watchdog tick: (safe effort to send or None while running, True if we went
        safe at this tick: the node logs ``why`` and publishes diagnostics)."""
        now = self.clock()
        late = (self._last_tick is not None
                and now - self._last_tick > STALL_TICKS * self.tick_s)
        self._last_tick = now
        if late and not self.safe:
            self.stalls += 1
            for dog in self.dogs.values():
                if dog.ever:
                    dog.fresh()
            return None, False
        for dog in self.dogs.values():
            dog.tick()
        stale = [name for name, dog in self.dogs.items() if dog.stale]
        if not stale:
            return None, False
        entered = self.safe_since is None
        if entered:
            self.safe_since = now
            self.safe_from = self.last_tau
            self.safe_events += 1
            ticks = self.dogs[INPUTS[0]].timeout
            self.why = (f"no fresh {' and '.join(stale)} for {ticks} watchdog ticks of "
                        f"{self.tick_s * 1e3:g} ms")
        return self.safe_effort(self.safe_from, now - self.safe_since), entered

    def resume(self) -> str:
        """A complete sample arrived while safe: back to the law, blended from the last
        effort sent. Returns why we had been safe."""
        why = self.why
        self.safe_since = None
        self.why = ""
        self._resume_from = self.last_tau
        self._resume_left = self.params.blend_time
        return why

    def blend(self, tau: Vec2) -> Vec2:
        """The law's effort, blended from the safe one over blend_time after a return."""
        if self._resume_left <= 0.0:
            return tau
        B = self.params.blend_time
        self._resume_left = max(0.0, self._resume_left - self.period)
        w = 1.0 - self._resume_left / B if B > 0 else 1.0
        a = self._resume_from
        return (a[0] + w * (tau[0] - a[0]), a[1] + w * (tau[1] - a[1]))
