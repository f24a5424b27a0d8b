"""lagrangian-zoo bench [--json] [--quick]: this project against MuJoCo on the same URDF."""
import json
import os
import subprocess
import sys
import time

from ..errors import ZooError


def add_parser(sub):
    p = sub.add_parser("bench", help="benchmark against MuJoCo (same URDF; scenarios on the MJCF export)",
                       description="Time simulate and the batch engine against MuJoCo (mujoco.rollout, an mj_step "
                                   "loop) on rotary_pendulum's URDF in both engines (the trajectories must agree: the "
                                   "command fails when they do not), the largest mechanism's real model against its "
                                   "MJCF export, and every mechanism's passive and main controlled scenario against "
                                   "its MJCF export. Progress goes to stderr, one line per item.")
    p.add_argument("--json", action="store_true", help="print the results as JSON (after the table, on stdout)")
    p.add_argument("--quick", action="store_true",
                   help="fewer trajectories and steps (under 30 s); ratios close to the full run's (within ~20 %%)")
    p.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                   help="time single-threaded runs by wall clock (default) or by thread CPU time (what a quiet "
                        "machine would take, on a loaded shared one); 2-thread runs always use the wall clock")
    p.epilog = ("Runs with OMP_WAIT_POLICY=PASSIVE unless you set OMP_WAIT_POLICY (spinning OpenMP threads slow "
                "the batch engine's many short parallel calls on a shared machine).")
    p.set_defaults(run=run)


def run(args):
    if "OMP_WAIT_POLICY" not in os.environ:
        # OpenMP threads that spin between abaInParallel calls (libgomp's default) steal the cores
        # from the Python thread and from other processes; measured on this shared 2-core machine,
        # 2-thread calls ran 5x slower than 1-thread ones. The policy is read when libgomp loads,
        # so the benchmark runs itself again with it set (set OMP_WAIT_POLICY yourself to choose).
        flags = [f for f, on in (("--json", args.json), ("--quick", args.quick)) if on]
        flags += ["--clock", args.clock] if args.clock != "wall" else []
        env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE")
        return subprocess.call([sys.executable, "-m", "lagrangian_zoo", "bench", *flags], env=env)
    from ..bench import format_table, run_bench
    res = run_bench(quick=args.quick, log=progress_printer(), clock_name=args.clock)
    if args.json:
        print(json.dumps(res, indent=1))
    else:
        print(format_table(res))
    if not res["agreement"]["all_ok"]:
        worst = res["agreement"]["max_diff"]
        raise ZooError(f"the two engines disagree (max |diff| {worst:.3g} > {res['agreement']['tolerance']:g}); "
                       f"the timings are void")
    return 0


def progress_printer(stream=None):
    """log(msg): one line on stderr per item, with the seconds since the bench started."""
    start = time.perf_counter()
    stream = stream or sys.stderr

    def log(msg):
        print(f"[{time.perf_counter() - start:6.1f} s] {msg}", file=stream, flush=True)
    return log
