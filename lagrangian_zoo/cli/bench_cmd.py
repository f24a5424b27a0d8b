"""lagrangian-zoo bench [--json] [--quick]: this project against MuJoCo on the same URDF."""
import json
import sys

from ..errors import ZooError


def add_parser(sub):
    p = sub.add_parser("bench", help="benchmark against MuJoCo on the same URDF (single, batch, work-precision)",
                       description="Time simulate and the batch engine against MuJoCo (mj_step loop, mujoco.rollout) "
                                   "on rotary_pendulum and the largest comparable mechanism; check that both engines' "
                                   "trajectories agree (the command fails when they do not).")
    p.add_argument("--json", action="store_true", help="print the results as JSON (after the table, on stdout)")
    p.add_argument("--quick", action="store_true", help="small sizes (seconds, for tests); timings not meaningful")
    p.set_defaults(run=run)


def run(args):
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
