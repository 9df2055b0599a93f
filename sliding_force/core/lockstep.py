"""Which effort answers which sample in lockstep: the plant's handshake, without ROS.

The plant publishes sample k and records the reply count at that moment; the sample is
answered once a reply (valid or rejected) arrived after it that names it or names no sample
(this package's controller names the stamp it answers; an effort naming another one, e.g. a
safe effort sent while no sample came, does not answer), and the plant integrates the
next period (at once when the sample reached no sensor topic: nothing will answer it). A
sample not answered within ``stall_s`` of an injected clock (s, monotonic), once the loop has
closed, is given up. (Realtime deadlines are ``nodes.stats.Deadlines``.)
"""

from __future__ import annotations

from collections.abc import Callable

STALL_S = 5.0  # s of wall time without an answer before lockstep goes on with the held effort


class Handshake:
    """Reply counting for one plant; ``clock`` gives seconds (monotonic)."""

    def __init__(self, clock: Callable[[], float], stall_s: float = STALL_S) -> None:
        self.clock = clock
        self.stall_s = stall_s
        self.efforts = 0  # valid effort messages received
        self.replies = 0  # effort messages received, valid or rejected
        self.expect_answer = False  # the last sample reached the sensor topics
        self.stalls = 0  # samples given up after stall_s
        self._replies_at = 0  # replies when the current sample was published
        self._stamp: int | None = None  # the current sample's stamp (model sample index)
        self.t_sample = 0.0  # clock() when the current sample was published

    def published(self, expects_answer: bool, stamp: int | None = None) -> None:
        """A sample went out; ``expects_answer``: it reached the sensor topics, stamped as
        model sample ``stamp``."""
        self.expect_answer = expects_answer
        if expects_answer:
            self._replies_at = self.replies
            self._stamp = stamp
            self.t_sample = self.clock()

    def reply(self, valid: bool, stamp: int | None = None) -> None:
        """An effort message arrived, answering the sample stamped ``stamp`` (None: not
        said); a rejected one answers its sample too, one naming another sample does not."""
        self.efforts += valid
        if stamp is None or self._stamp is None or stamp == self._stamp:
            self.replies += 1

    @property
    def answered(self) -> bool:
        """The current sample expected an answer and got one."""
        return self.expect_answer and self.replies > self._replies_at

    @property
    def ready(self) -> bool:
        """The next period may be integrated: answered, or nothing to wait for."""
        return not self.expect_answer or self.replies > self._replies_at

    def stalled(self) -> bool:
        """The loop had closed (an effort came once) and the current sample has waited longer
        than ``stall_s``; counts it (the caller goes on with the held effort)."""
        if self.ready or not self.efforts or self.clock() - self.t_sample <= self.stall_s:
            return False
        self.stalls += 1
        return True
