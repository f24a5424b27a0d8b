"""lagrangian-zoo controllability NAME [--at EQUILIBRIUM] [--states N] [--depth K] [--json]"""
import json

from ..errors import ZooError
from .common import add_set_option, parse_overrides


def add_parser(sub):
    p = sub.add_parser("controllability", help="linear (Kalman) ranks and nonlinear accessibility (Lie brackets)",
                       description="Controllability of a mechanism: the Kalman rank of its linearisation at an "
                                   "equilibrium (full Pinocchio state, paper coordinates with reduced velocities, "
                                   "and the controller's coordinates) with the directions no input moves, and the "
                                   "rank of the accessibility distribution (iterated Lie brackets of the drift and "
                                   "input vector fields) at the equilibrium and at random states.")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--at", metavar="EQUILIBRIUM", help="equilibrium name (default: the control target)")
    p.add_argument("--states", type=int, default=3, help="number of random sample states (default 3)")
    p.add_argument("--depth", type=int, default=4, help="deepest bracket nesting (default 4, at most 5)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random states, >= 0 (default 0)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_set_option(p)
    p.set_defaults(run=run)


def run(args):
    from ..control.accessibility import controllability_report
    from ..mechanism import load
    if args.states < 0:
        raise ZooError(f"--states {args.states} is not allowed; it must be >= 0")
    if args.seed < 0:
        raise ZooError(f"--seed {args.seed} is not allowed; it must be a whole number >= 0")
    if not 1 <= args.depth <= 5:
        raise ZooError(f"--depth {args.depth} is not allowed; it must be 1 to 5")
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    rep = controllability_report(mech, args.at, n_states=args.states, seed=args.seed, max_depth=args.depth)
    if args.json:
        print(json.dumps(rep, indent=2))
        return 0
    print(f"{rep['mechanism']} ({rep['variant']}) at {rep['equilibrium']}")
    lin = rep["linear"]
    for key, what in (("full", "full state (dq, v)"), ("reduced", "paper coordinates + reduced velocities"),
                      ("controller", "controller coordinates")):
        if key not in lin:
            continue
        r = lin[key]
        print(f"  linear, {what}: rank {r['rank']} of {r['n']}" + ("" if key == "full" else f" {r['states']}"))
        for w in r.get("uncontrollable", []):
            print("    no input moves: " + " ".join(f"{c:+.6g} {n}" for n, c in w.items()))
    nl = rep["nonlinear"]
    print(f"  nonlinear accessibility over {nl['states']} ({nl['source']}; brackets to depth {nl['max_depth']}):")
    for s in nl["samples"]:
        print(f"    {s['state']}: rank {s['rank']} of {s['n']} (reached at depth {s['depth']})")
    return 0
