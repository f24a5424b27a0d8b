"""The ``lagrangian-zoo`` command line. Each subcommand lives in its own module of this package
and registers itself with ``add_parser(subparsers)``; its ``run(args)`` returns the exit status."""
from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import ZooError
from ..interrupts import EXIT_SIGTERM, Terminated, sigterm_raises
from .common import ZooArgumentParser

# subcommand modules, in the order --help lists them
COMMANDS = ("list_cmd", "urdf", "simulate_cmd", "replay_cmd", "demo", "check", "linearize", "controllability",
            "bench_cmd", "sweep_cmd", "modes", "critical_speed", "export", "ik", "kernel_cmd")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="lagrangian-zoo",
        description="Classical underactuated mechanisms: URDF generation, Pinocchio simulation, "
                    "cross-checks against their papers, offline replays.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ZooArgumentParser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").add_parser(sub)
    return parser


def _value_options(parser) -> set:
    """Option strings (of any subcommand) that take exactly one value."""
    out, flags = set(), set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                o, f = _split_options(sub)
                out |= o
                flags |= f
    return out - flags


def _split_options(sub):
    takes, flags = set(), set()
    for a in sub._actions:
        (takes if a.nargs is None and a.option_strings and not isinstance(
            a, (argparse._StoreConstAction, argparse._HelpAction)) else flags).update(a.option_strings)
    return takes, flags


def join_negative_values(parser, argv: list) -> list:
    """``--speeds -5:10:3`` -> ``--speeds=-5:10:3``: argparse takes a value that starts with '-' and is
    not a plain number for an option, and refuses it before our own check could name what is allowed."""
    takes = _value_options(parser)
    out = list(argv)
    for i in range(len(out) - 2, -1, -1):
        value = out[i + 1]
        if out[i] in takes and len(value) > 1 and value[0] == "-" and (value[1].isdigit() or value[1] == "."):
            out[i:i + 2] = [f"{out[i]}={value}"]
    return out


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_negative_values(parser, sys.argv[1:] if argv is None else argv))
    try:
        with sigterm_raises():  # SIGTERM unwinds like Ctrl-C: no partial file, no server left
            return int(args.run(args) or 0)
    except Terminated:
        return EXIT_SIGTERM
    except ZooError as exc:  # one line, whatever text the user gave (a CR or newline is shown escaped)
        msg = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(exc))
        print(f"lagrangian-zoo {args.command}: error: {msg}", file=sys.stderr)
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
    try:
        fd = sys.stdout.fileno()
    except (OSError, ValueError):      # a stream without a descriptor (captured, notebook): nothing to flush at exit
        return
    os.dup2(os.open(os.devnull, os.O_WRONLY), fd)


if __name__ == "__main__":
    sys.exit(main())
