"""Exit codes shared by every `sliding-force` command (README, "Exit codes").

0 the command completed and every claim it checked was met (or there were none); 1 an
error (a node died, a write failed, an unexpected exception); 2 bad input (a flag, a file,
a bag, an output it refuses to replace), refused before anything was written; 3 the run
diverged, a stated claim was not met, or the data were incomplete so the claims could not
be checked; 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

from typing import Any

OK, ERROR, BAD_INPUT, NOT_MET, INTERRUPTED = 0, 1, 2, 3, 130
DOCUMENTED = frozenset((OK, ERROR, BAD_INPUT, NOT_MET, INTERRUPTED))


class UsageError(Exception):
    """Bad input found by a command (a path, an output it will not replace): one line,
    exit 2."""


def verdict(summary: dict[str, Any], claims: dict[str, Any]) -> int:
    """OK if the run completed and met every claim it could check, else NOT_MET."""
    from sliding_force.analysis.report import check_claims, claims_met

    return OK if claims_met(summary, check_claims(summary, claims)) else NOT_MET
