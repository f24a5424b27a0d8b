"""lagrangian-zoo check NAME [--json] [--states N] [--seed S]"""
import argparse

from .common import add_set_option, parse_overrides


def add_parser(sub):
    p = sub.add_parser(
        "check", help="cross-check the paper's printed terms against its energies and the URDF",
        description="Evaluate every printed term of the mechanism's paper, the Euler-Lagrange terms of the "
                    "paper's (typo-corrected) energies and Pinocchio on the URDF at seeded random and special "
                    "states; classify each term (agrees, paper typo, modelling assumption, unreadable, unexplained). "
                    "Exit status 0 only if no term is unexplained.")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--states", type=int, default=200, help="number of random states (default 200, >= 1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random states (default 0, >= 0)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="each stage on stderr with the elapsed time (default: when stderr is a terminal)")
    add_set_option(p, variant=False)
    p.set_defaults(run=run)


def _stderr_progress(name: str):
    """Each stage of the check on its own stderr line with the elapsed time (stdout stays the report)."""
    import sys
    import time
    start = time.perf_counter()

    def show(stage: str):
        print(f"check {name}: {time.perf_counter() - start:5.1f} s  {stage} ...", file=sys.stderr, flush=True)
    return show


def run(args):
    from ..crosscheck import run_check
    import sys
    show = sys.stderr.isatty() if args.progress is None else args.progress  # a pipe gets the report alone
    report = run_check(args.name, n_states=args.states, seed=args.seed,
                       progress=_stderr_progress(args.name) if show else None,
                       **parse_overrides(args.overrides))
    print(report.to_json() if args.json else report.to_table())
    if not args.json:
        print(f"checked in {report.elapsed_s:.2f} s")
    return 1 if report.totals["unexplained"] else 0
