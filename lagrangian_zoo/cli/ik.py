"""lagrangian-zoo ik NAME --target X,Y,Z [--foot-angle N] [--branch B] [--set K=V ...] [--json]

Inverse kinematics of a mechanism that declares one (``spec.ik``: an object with
``solve(mech, target, **options) -> dict`` and the tuple ``options`` of the keyword options it takes;
``target_doc`` says what the target means). The CLI knows no mechanism: --foot-angle and --branch are
passed as the options foot_angle and branch when given, and refused if the mechanism's IK has no such
option.
"""
import json
import math

from ..errors import ZooError
from .common import add_set_option, parse_overrides


def add_parser(sub):
    p = sub.add_parser("ik", help="inverse kinematics: joint angles for a target (mechanisms that declare one)",
                       description="Joint angles that put a mechanism's end point at a target, from the "
                                   "mechanism's own IK (e.g. walking_leg: the paper's closed form, eq. 43), "
                                   "with the forward-kinematics error of the answer (Pinocchio).")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--target", required=True, metavar="X,Y,Z", help="target, comma-separated numbers [m]")
    p.add_argument("--foot-angle", type=float, default=None, metavar="N",
                   help="walking_leg: n_d3 = cos(q2+q3+q4) in [-1, 1] (default 1: foot along the body's vertical)")
    p.add_argument("--branch", default=None, metavar="B",
                   help="solution branch, e.g. shoulder=+,knee=-,foot=+ (walking_leg; default that one)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_set_option(p)
    p.set_defaults(run=run)


def parse_target(text: str) -> list:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise ZooError(f"--target {text!r}: expected comma-separated numbers, e.g. --target 0.05,0.2,0.3") from None
    return values


def _joint_units(mech) -> dict:
    """{joint name: "rad" or "m"} from the joint types of the model."""
    units = {}
    for name, joint in zip(mech.model.names, mech.model.joints):
        units[name] = "m" if joint.shortname().startswith("JointModelP") else "rad"  # PX, PY, PZ, PrismaticUnaligned
    return units


def _coordinate_units(mech) -> dict:
    return dict(zip(mech.coordinates.names, mech.coordinates.units))


_UNITS_OF = {"joints": _joint_units, "coordinates": _coordinate_units}


def _with_unit(name: str, value: float, unit: str) -> str:
    """``q1 = -1.10714871779 rad (-63.4349 deg)``, ``Q = 0.1 m``."""
    if unit == "rad":
        return f"{name} = {value:.12g} rad ({math.degrees(value):.6g} deg)"
    return f"{name} = {value:.12g} {unit}".rstrip()


def run(args):
    from ..mechanism import load
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    ik = mech.spec.ik
    if ik is None:
        from ..mechanisms import names
        having = [n for n in names() if load(n).spec.ik is not None]
        raise ZooError(f"mechanism {args.name!r} declares no inverse kinematics; these do: {', '.join(having)}")
    options = {}
    for key, value in (("foot_angle", args.foot_angle), ("branch", args.branch)):
        if value is None:
            continue
        if key not in ik.options:
            raise ZooError(f"the IK of {args.name} has no option --{key.replace('_', '-')}; it takes: "
                           f"{', '.join('--' + o.replace('_', '-') for o in ik.options) or '(none)'}")
        options[key] = value
    target = parse_target(args.target)
    try:
        result = ik.solve(mech, target, **options)
    except ArithmeticError as exc:   # 1e308 squared: beyond any reach, said as such
        raise ZooError(f"--target {args.target}: the IK of {mech.name} cannot use it ({type(exc).__name__}: "
                       f"{exc}); give a target of the mechanism's size [m]") from None
    result = {"mechanism": mech.name, **result}
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"{mech.name}: target {result['target']} ({ik.target_doc})")
    for key, value in result.items():
        if key in ("mechanism", "target"):
            continue
        if key in _UNITS_OF:
            units = _UNITS_OF[key](mech)
            print(f"  {key}: " + ", ".join(_with_unit(k, v, units.get(k, "")) for k, v in value.items()))
        elif isinstance(value, dict):
            print(f"  {key}: " + ", ".join(f"{k} = {v:.12g}" for k, v in value.items()))
        else:
            print(f"  {key}: {value}")
    return 0
