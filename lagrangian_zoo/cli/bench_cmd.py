"""lagrangian-zoo bench [--json] [--quick]: this project against MuJoCo on the same URDF."""
import json
import os
import subprocess
import sys

from ..errors import ZooError


def add_parser(sub):
    p = sub.add_parser("bench", help="benchmark against MuJoCo on the same URDF (single, batch, work-precision)",
                       description="Time simulate and the batch engine against MuJoCo (mj_step loop, mujoco.rollout) "
                                   "on rotary_pendulum and the largest comparable mechanism; check that both engines' "
                                   "trajectories agree (the command fails when they do not).")
    p.add_argument("--json", action="store_true", help="print the results as JSON (after the table, on stdout)")
    p.add_argument("--quick", action="store_true", help="small sizes (seconds, for tests); timings not meaningful")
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
        env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE")
        return subprocess.call([sys.executable, "-m", "lagrangian_zoo", "bench", *flags], env=env)
    from ..bench import format_table, run_bench
    log = (lambda msg: print(msg, file=sys.stderr)) if args.json else print
    res = run_bench(quick=args.quick, log=log)
    if args.json:
        print(json.dumps(res, indent=1))
    else:
        print(format_table(res))
    if not res["agreement"]["all_ok"]:
        worst = res["agreement"]["max_diff"]
        raise ZooError(f"the two engines disagree (max |diff| {worst:.3g} > {res['agreement']['tolerance']:g}); "
                       f"the timings are void")
    return 0
