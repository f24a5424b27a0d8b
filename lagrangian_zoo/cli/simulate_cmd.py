"""lagrangian-zoo simulate NAME --scenario S [...] -o FILE.npz"""
import sys

from .common import add_set_option, parse_options, parse_overrides, writable_output


def add_parser(sub):
    p = sub.add_parser("simulate", help="simulate a scenario and save the trajectory (.npz)",
                       description="Simulate one of a mechanism's scenarios; save t, q, v, tau, energy, ... as .npz.")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--scenario", help="scenario name (default: the mechanism's default)")
    p.add_argument("--t-final", type=float, help="horizon [s] (default: the scenario's)")
    p.add_argument("--dt", type=float, help="RK4 step and recording interval [s] (default: the scenario's)")
    p.add_argument("--integrator", choices=("rk4", "adaptive"), default="rk4")
    p.add_argument("--option", dest="options", action="append", default=[], metavar="KEY=VALUE",
                   help="scenario option, repeatable, e.g. --option torque_limits=0.1,0.1 --option rate=250")
    add_set_option(p)
    p.add_argument("--keep-partial", action="store_true",
                   help="if the integration diverges, save the trajectory up to the last good sample (exit 1)")
    p.add_argument("-o", "--output", required=True, help="trajectory file to write (.npz)")
    p.set_defaults(run=run)


def run(args):
    from .. import kernel
    from ..mechanism import load
    from ..run import run_scenario
    path = writable_output(args.output, "trajectory")
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    with kernel.stopwatch() as clock:   # without a first-use kernel build
        traj = run_scenario(mech, args.scenario, t_final=args.t_final, dt=args.dt, integrator=args.integrator,
                            options=parse_options(args.options), keep_partial=args.keep_partial)
    elapsed = max(clock.seconds, 1e-9)
    traj.save(path)
    if traj.diverged:
        print(f"lagrangian-zoo simulate: error: {traj.diverged}; kept {len(traj)} samples up to "
              f"t = {traj.t[-1]:g} s in {path}", file=sys.stderr)
        return 1
    final = ", ".join(f"{k} = {v:.6g}" for k, v in traj.final().items())
    print(f"{mech.name}/{traj.scenario}: {traj.t[-1]:g} s simulated ({traj.integrator}, {len(traj)} samples "
          f"every {traj.dt:g} s) in {elapsed:.3f} s wall ({traj.t[-1] / elapsed:.1f}x real time); "
          f"final {final}; wrote {path}")
    return 0
