"""lagrangian-zoo linearize NAME [--at EQUILIBRIUM] [--set K=V ...] [--json]"""
import json

from ..errors import ZooError
from .common import add_set_option, parse_overrides

ZERO_TOL = 1e-9  # |Re p| below this counts as a zero pole (free rotations); round-off is ~1e-15


def add_parser(sub):
    p = sub.add_parser("linearize", help="(A, B) about an equilibrium: controllability, open- and closed-loop poles",
                       description="Linearise a mechanism about its equilibria (Pinocchio's analytical ABA "
                                   "derivatives, friction included; a plant with velocity constraints, such "
                                   "as rolling wheels, in its reduced state: paper coordinates and reduced "
                                   "velocities) and report the size of (A, B), the "
                                   "controllability rank, the open-loop poles and the closed-loop poles of "
                                   "LQR with the mechanism's default weights.")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--at", metavar="EQUILIBRIUM", help="equilibrium name (default: all of the mechanism's)")
    p.add_argument("--no-friction", action="store_true", help="linearise without the URDF's damping/friction")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_set_option(p)
    p.set_defaults(run=run)


def _poles(p):
    return [[float(z.real), float(z.imag)] for z in p]


def report(mech, at, friction=True) -> dict:
    import numpy as np
    from ..control import count_unstable, lqr
    from ..control.reduced_linearization import design_linearization
    from ..modes import velocity_names
    lin, Q, R = design_linearization(mech, at, friction=friction)
    design = lqr(lin, Q, R)
    ol, cl = lin.poles(), design.closed_loop_poles(lin)
    return {"mechanism": mech.name, "variant": mech.variant, "equilibrium": at, "friction": friction,
            "A_shape": list(lin.A.shape), "B_shape": list(lin.B.shape),
            "state": (list(getattr(lin, "state_names", ())) or
                      [f"dq_{n}" for n in velocity_names(mech.model)] + [f"v_{n}" for n in velocity_names(mech.model)]),
            "inputs": list(mech.spec.actuated), "A": lin.A.tolist(), "B": lin.B.tolist(),
            "controllability_rank": lin.controllability_rank(), "state_dimension": lin.nx,
            "open_loop_poles": _poles(ol), "unstable_poles": count_unstable(ol, ZERO_TOL),
            "zero_poles": int(np.sum(np.abs(ol.real) <= ZERO_TOL)),
            "lqr_Q_diag": np.diag(design.Q).tolist(), "lqr_R_diag": np.diag(design.R).tolist(),
            "lqr_closed_loop_poles": _poles(cl), "lqr_gain": design.K.tolist()}


def _fmt(poles):
    def one(re, im):
        re = 0.0 if abs(re) <= ZERO_TOL else re
        return f"{re:.4g}" if abs(im) <= ZERO_TOL else f"{re:.4g}{im:+.4g}j"
    return ", ".join(one(re, im) for re, im in poles)


MAX_PRINTED_STATE = 20  # larger A (rail_vehicle: 74 x 74) are left to --json


def _print_matrices(r):
    """A and B as rows labelled by the state (tangent displacements dq_<joint>, velocities v_<joint>)."""
    if len(r["state"]) > MAX_PRINTED_STATE:
        print(f"  A, B: {len(r['state'])} states, too many to print here; --json has them")
        return
    import numpy as np
    width = max(len(n) for n in r["state"])
    for label, M, cols in (("A", r["A"], r["state"]), ("B", r["B"], r["inputs"])):
        print(f"  {label} [{' '.join(cols)}]:")
        for name, row in zip(r["state"], np.asarray(M).reshape(len(r["state"]), -1)):
            print(f"    {name:>{width}s}  " + " ".join(f"{x + 0.0:10.4g}" for x in row))  # + 0.0: no "-0"


def run(args):
    import numpy as np
    from ..control import equilibrium_names
    from ..mechanism import load
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    names = [args.at] if args.at is not None else equilibrium_names(mech)
    if not names:
        raise ZooError(f"{mech.name} declares no equilibria (SPEC.equilibria)")
    reports = [report(mech, at, friction=not args.no_friction) for at in names]
    if args.json:
        print(json.dumps(reports if len(reports) > 1 else reports[0], indent=2))
        return 0
    for r in reports:
        print(f"{r['mechanism']} at {r['equilibrium']} ({r['variant']}, friction {'on' if r['friction'] else 'off'}): "
              f"A {r['A_shape'][0]}x{r['A_shape'][1]}, B {r['B_shape'][0]}x{r['B_shape'][1]}, state "
              f"({', '.join(r['state'])}); x' = A x + B (u - u_eq)")
        _print_matrices(r)
        print(f"  controllability rank {r['controllability_rank']} of {r['state_dimension']}"
              f" ({'controllable' if r['controllability_rank'] == r['state_dimension'] else 'NOT controllable'})")
        print(f"  open-loop poles [1/s]: {_fmt(r['open_loop_poles'])}")
        print(f"    {r['unstable_poles']} unstable, {r['zero_poles']} at zero")
        print(f"  LQR (Q diag {np.round(r['lqr_Q_diag'], 4).tolist()}, R diag {np.round(r['lqr_R_diag'], 4).tolist()})"
              f" closed-loop poles [1/s]: {_fmt(r['lqr_closed_loop_poles'])}")
    return 0
