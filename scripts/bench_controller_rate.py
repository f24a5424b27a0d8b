"""Print what a zero-order-hold controller costs over a passive run (``lagrangian_zoo.bench.controller_rate``).

    python scripts/bench_controller_rate.py [NAME ...] [--rate HZ] [--t-final S] [--repeats N]
                                            [--clock wall|cpu] [--json]
"""
from __future__ import annotations

import argparse
import json
import sys

from lagrangian_zoo.bench.controller_rate import controller_rate_section, format_section
from lagrangian_zoo.bench.scenarios import CLOCKS, use_clock
from lagrangian_zoo.mechanism import list_mechanisms


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("names", nargs="*", help="mechanisms (default: every registered one)")
    ap.add_argument("--rate", type=float, default=250.0, help="control rate [Hz] (default 250)")
    ap.add_argument("--t-final", type=float, default=2.0, help="simulated time per run [s] (default 2)")
    ap.add_argument("--repeats", type=int, default=5, help="timed runs per figure, the shortest counts (default 5)")
    ap.add_argument("--clock", choices=tuple(CLOCKS), default="cpu",
                    help="this thread's CPU time (default: leaves out a loaded machine's other work) or wall clock")
    ap.add_argument("--json", action="store_true", help="print the section as JSON")
    args = ap.parse_args(argv)
    use_clock(args.clock)
    section = controller_rate_section(args.names or list_mechanisms(), args.rate, args.t_final, args.repeats,
                                      log=lambda s: print(s, file=sys.stderr, flush=True))
    if args.json:
        print(json.dumps(section, indent=1))
        return 0
    print(format_section(section))
    return 0


if __name__ == "__main__":
    sys.exit(main())
