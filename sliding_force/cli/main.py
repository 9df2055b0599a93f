"""`sliding-force`: the project's command line (what `ros2 run/param/bag` would do).

Each subcommand lives in its own module exposing ``add_parser(subparsers)`` and
``main(args) -> int``. Exit codes are those
of :mod:`sliding_force.cli.exits`; a bad flag, an expected error (bad scenario, sweep spec,
bag, refused output) and an unexpected exception each end in one line on stderr (the last
with a pointer to ``--debug``, which shows its traceback).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from typing import NoReturn

from sliding_force.cli.exits import BAD_INPUT, ERROR, INTERRUPTED, OK, UsageError

COMMANDS = ("simulate", "demo", "run", "param", "release", "record", "bag", "replay", "plot",
            "compare", "sweep", "tune")


class Parser(argparse.ArgumentParser):
    """An argument error is one line (and exit 2), not the usage block."""

    def error(self, message: str) -> NoReturn:
        self.exit(BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Every command's parser, or only ``only``'s (its module alone is imported: a process
    that runs `param` or `record` does not load matplotlib, scipy, numba or dask)."""
    parser = Parser(
        prog="sliding-force",
        description="Sliding-mode force control with adaptive estimation: simulate, run the "
        "ROS 2 nodes, tune, record and plot. Exit codes: 0 done and claims met, 1 error, "
        "2 bad input, 3 diverged, claim not met or incomplete data.",
    )
    parser.add_argument("--debug", action="store_true", help="show the traceback of an "
                        "unexpected error")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS if only is None else (only,):
        module = importlib.import_module(f"sliding_force.cli.{name}_cmd")
        p = module.add_parser(sub)
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show the traceback of an unexpected error")
        p.set_defaults(_main=module.main)
    return parser


def _command(argv: list[str]) -> str | None:
    """The command named by ``argv`` (after the global ``--debug``), or None (help, a bad
    command: then every parser is built, so the usage lists them all)."""
    rest = [a for a in argv if a != "--debug"]
    return rest[0] if rest and rest[0] in COMMANDS else None


def _expected() -> tuple[type[BaseException], ...]:
    """Errors that are the user's input: one line, exit 2."""
    from sliding_force.bag.errors import BagError
    from sliding_force.core.scenario import ScenarioError

    kinds: list[type[BaseException]] = [UsageError, ScenarioError, BagError]
    try:
        from sliding_force.sweep.spec import SweepSpecError

        kinds.append(SweepSpecError)
    except ImportError:  # pragma: no cover
        pass
    return tuple(kinds)


def _one_line(text: object) -> str:
    return "; ".join(ln.strip() for ln in str(text).splitlines() if ln.strip())


_SHOW_WARNING = warnings.showwarning


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A user-facing warning (a truncated bag, a numerical one) as one line, without the
    source line; developer warnings (deprecations) as Python shows them."""
    if issubclass(category, UserWarning | RuntimeWarning):
        print(f"warning: {_one_line(message)}", file=sys.stderr)
    else:
        _SHOW_WARNING(message, category, filename, lineno, file, line)


def main(argv: list[str] | None = None) -> int:
    """The command's exit code; Ctrl-C at any moment (its modules importing too) is one line
    and 130, never a traceback."""
    try:
        return _main(argv)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return INTERRUPTED


def _main(argv: list[str] | None) -> int:
    # ROS wheels in a venv: ament_index finds share/ only through AMENT_PREFIX_PATH.
    if not os.environ.get("AMENT_PREFIX_PATH"):
        os.environ["AMENT_PREFIX_PATH"] = sys.prefix
    parser = build_parser(_command(sys.argv[1:] if argv is None else argv))
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a bad flag (already reported on one line)
        return exc.code if isinstance(exc.code, int) else BAD_INPUT
    if not getattr(args, "_main", None):
        parser.print_help()
        return BAD_INPUT
    debug = bool(getattr(args, "debug", False))
    previous = warnings.showwarning
    if not debug:
        warnings.showwarning = _show_warning
    try:
        return int(args._main(args) or OK)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return INTERRUPTED
    except BrokenPipeError:  # output piped into head & co.
        sys.stderr.close()
        return OK
    except _expected() as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return BAD_INPUT
    except OSError as exc:
        if debug:
            raise
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or _one_line(exc)}", file=sys.stderr)
        return ERROR
    except Exception as exc:
        if debug:
            raise
        print(f"error: unexpected {type(exc).__name__}: {_one_line(exc)} (run again with "
              "--debug for the traceback)", file=sys.stderr)
        return ERROR
    finally:
        warnings.showwarning = previous


if __name__ == "__main__":
    sys.exit(main())
