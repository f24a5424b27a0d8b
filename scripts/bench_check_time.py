"""CPU and wall time of the issue-18 timing goals: ``lagrangian-zoo check NAME`` per mechanism
(goal < 2 s), and with ``--studies`` the twip_extender damping study on 2 workers and one
critical-speed search of rail_vehicle (goals < 10 s each).

Each run is a fresh process (imports included, as a user's command pays them); the figures are the
medians of ``--repeat`` runs of CPU time (user + sys of the child and its workers: a loaded machine
inflates wall time much more than CPU time) and of wall time. ``--stages`` also prints the CPU time
at each stage of one check.

    python scripts/bench_check_time.py [NAME ...] [--repeat 3] [--stages] [--studies]
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time

NAMES = ("rotary_pendulum", "twip", "twip_extender", "walking_leg", "rail_vehicle")

# the child: time its stages with the CPU clock of its own process
CHILD = r"""
import json, sys, time
t0 = time.process_time()
marks = []
from lagrangian_zoo.cli import main
import lagrangian_zoo.crosscheck as cc
marks.append(("imports (cli)", time.process_time() - t0))
report = cc.run_check(sys.argv[1], progress=lambda s: marks.append((s, time.process_time() - t0)))
marks.append(("done", time.process_time() - t0))
print(json.dumps(marks))
"""


STUDY = r"""
from lagrangian_zoo.mechanisms.twip_extender.studies import damping_study
damping_study(workers=2)
"""
STUDIES = {"twip_extender damping study (2 workers)": [sys.executable, "-c", STUDY],
           "rail_vehicle critical speed (conicity 0.2)": [sys.executable, "-m", "lagrangian_zoo", "critical-speed",
                                                          "rail_vehicle", "--conicity", "0.2", "--json"]}


def timed(cmd):
    """(cpu_s, wall_s, completed process) of ``cmd`` in a fresh process (its workers' CPU included)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, env=os.environ)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall, out


def one_run(name: str, stages: bool):
    """(cpu_s, wall_s, stage marks or None) of one fresh ``lagrangian-zoo check NAME --json``."""
    cmd = [sys.executable, "-c", CHILD, name] if stages else \
        [sys.executable, "-m", "lagrangian_zoo", "check", name, "--json"]
    cpu, wall, out = timed(cmd)
    if out.returncode not in (0, 1):
        raise SystemExit(f"check {name} failed:\n{out.stderr}")
    return cpu, wall, (json.loads(out.stdout.strip().splitlines()[-1]) if stages else None)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", default=list(NAMES))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--stages", action="store_true", help="also print one run's CPU time per stage")
    ap.add_argument("--studies", action="store_true", help="also time the damping study and a critical-speed search")
    args = ap.parse_args(argv)
    print(f"{'mechanism':<16} {'CPU s (median)':>14} {'wall s (median)':>15}  runs (CPU)")
    for name in args.names:
        runs = [one_run(name, False) for _ in range(args.repeat)]
        cpu, wall = statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)
        print(f"{name:<16} {cpu:14.2f} {wall:15.2f}  {' '.join(f'{r[0]:.2f}' for r in runs)}", flush=True)
        if args.stages:
            marks = one_run(name, True)[2]
            prev = 0.0
            for stage, t in marks:
                print(f"    {t:6.2f} s CPU (+{t - prev:5.2f})  {stage}")
                prev = t
    for label, cmd in (STUDIES.items() if args.studies else ()):
        runs = [timed(cmd) for _ in range(args.repeat)]
        if any(r[2].returncode for r in runs):
            raise SystemExit(f"{label} failed:\n{runs[0][2].stderr}")
        cpu, wall = statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)
        print(f"{label}: CPU {cpu:.2f} s, wall {wall:.2f} s (medians of {args.repeat})", flush=True)


if __name__ == "__main__":
    main()
