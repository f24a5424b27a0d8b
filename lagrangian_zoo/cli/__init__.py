"""The ``lagrangian-zoo`` command line. Each subcommand lives in its own module of this package
and registers itself with ``add_parser(subparsers)``; its ``run(args)`` returns the exit status."""
from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import ZooError

# subcommand modules, in the order --help lists them
COMMANDS = ("list_cmd", "urdf", "simulate_cmd", "replay_cmd", "demo", "check", "linearize", "controllability", "ik")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="lagrangian-zoo",
        description="Classical underactuated mechanisms: URDF generation, Pinocchio simulation, "
                    "cross-checks against their papers, offline replays.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").add_parser(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except ZooError as exc:
        print(f"lagrangian-zoo {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # output piped into `head` and closed early: not an error of ours
        _silence_stdout()
        return 0
    except OSError as exc:  # a write the folder checks could not foresee (full disk, /proc, ...)
        where = f" {exc.filename}" if exc.filename else ""
        print(f"lagrangian-zoo {args.command}: error: cannot write{where}: {exc.strerror or exc}", file=sys.stderr)
        _silence_stdout()
        return 2


def _silence_stdout():
    """After a failed write to stdout, Python would fail again flushing it at exit."""
    import os
    try:
        sys.stdout.flush()
    except OSError:
        pass
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


if __name__ == "__main__":
    sys.exit(main())
