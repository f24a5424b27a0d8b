"""lagrangian-zoo export NAME [--format urdf|mjcf] [--set KEY=VALUE ...] -o FILE"""
from ..errors import ZooError
from .common import add_set_option, parse_overrides, writable_output

FORMATS = ("urdf", "mjcf")
ROOTS = ("mechanism", "none", "planar", "free_flyer")


def _root(choice: str, own: str | None) -> str | None:
    if choice not in ROOTS:
        raise ZooError(f"unknown --root {choice!r}; allowed: {', '.join(ROOTS)}")
    return own if choice == "mechanism" else (None if choice == "none" else choice)


def _write_urdf(mech, path, root) -> int:
    """The URDF with ``root`` written in (or none), and what pin.buildModelFromUrdf makes of it."""
    from ..atomic import write_text
    from ..mechanism import build_model
    from ..urdf_build import armature_note, with_root_joint
    model = build_model(mech.urdf, root, mech.name)
    armature = _armature(mech.model)
    text = with_root_joint(mech.urdf, root, model.nq, model.nv, mech.spec.root_joint, armature)
    write_text(path, text)
    if root is None:
        how = "no root joint: pin.buildModelFromUrdf(file) fixes the root link to the world"
        if not mech.spec.root_joint:
            how += ", a fixed base as in lagrangian-zoo's model"
        else:
            how += f" (lagrangian-zoo's model has a {mech.spec.root_joint} root; --root {mech.spec.root_joint})"
    else:
        how = f"root joint {root} written in: pin.buildModelFromUrdf(file) loads it as it is"
    print(f"wrote {path} (URDF, {how}; nq = {model.nq}, nv = {model.nv})" + armature_note(armature))
    return 0


def _armature(model) -> dict:
    """{joint name: armature} of the model's one-velocity joints with a non-zero armature."""
    return {model.names[j]: float(model.armature[model.joints[j].idx_v]) for j in range(1, model.njoints)
            if model.joints[j].nv == 1 and model.armature[model.joints[j].idx_v] != 0.0}


def add_parser(sub):
    p = sub.add_parser("export", help="write a mechanism as URDF or MJCF (MuJoCo: actuators, floor, gravity)",
                       description="Write a mechanism's model file with your parameters. MJCF carries the joints' "
                                   "damping and friction, a motor per actuated joint with the spec's limits, a "
                                   "floor where the mechanism stands on one and the gravity; what MJCF cannot say "
                                   "is listed at the top of the file and printed here.")
    p.add_argument("name", help="mechanism name (see `lagrangian-zoo list`)")
    # no argparse `choices`: an unknown format gets the zoo's one-line error (exit 2) like other bad values
    p.add_argument("--format", "-f", default="urdf", metavar="{urdf,mjcf}", help="file format (default: urdf)")
    p.add_argument("--root", default="mechanism", metavar="{mechanism,none,planar,free_flyer}",
                   help="URDF only: the root joint written into the file, so that pin.buildModelFromUrdf(file) "
                        "gives the model's nq, nv (default: the mechanism's own, e.g. planar for twip; none: the "
                        "root link fixed to the world)")
    add_set_option(p)
    p.add_argument("-o", "--output", required=True, help="file to write (.urdf / .xml)")
    p.set_defaults(run=run)


def run(args):
    from ..mechanism import load
    from ..atomic import write_text
    if args.format not in FORMATS:
        raise ZooError(f"unknown export format {args.format!r}; allowed: {', '.join(FORMATS)}")
    path = writable_output(args.output, f"{args.format.upper()} file")
    other = {"urdf": (".mjcf",), "mjcf": (".urdf",)}[args.format]
    if path.suffix.lower() in other:   # the other format's name: a user would load it with the wrong parser
        raise ZooError(f"{args.format.upper()} file {path}: the suffix {path.suffix} names the other format; "
                       f"write {args.format.upper()} to {'.urdf' if args.format == 'urdf' else '.xml'} "
                       f"(or give --format {'mjcf' if args.format == 'urdf' else 'urdf'})")
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    root = _root(args.root, mech.spec.root_joint)
    if args.format == "urdf":
        return _write_urdf(mech, path, root)
    if args.root != "mechanism":
        raise ZooError(f"--root {args.root} applies to --format urdf; the MJCF always has the mechanism's root "
                       f"joint ({mech.spec.root_joint or 'none: fixed base'})")
    exp = mech.mjcf()
    write_text(path, exp.xml)
    from ..backends import BACKENDS
    from ..errors import BackendError
    try:
        from ..mjcf import compile_mjcf
        model, warnings = compile_mjcf(exp.xml, mech.name)
        checked = (f"MuJoCo compiles it: nq = {model.nq}, nv = {model.nv}, nu = {model.nu}"
                   + (f"; warnings: {'; '.join(warnings)}" if warnings else ", no warnings"))
    except BackendError:
        checked = f"not compiled: MuJoCo is not installed ({BACKENDS['mujoco'][1]})"
    print(f"wrote {path} (MJCF; {checked})")
    if exp.omitted:
        print("left out (MJCF cannot say it):")
        for s in exp.omitted:
            print(f"  - {s}")
    if exp.approximated:
        print("said differently from lagrangian-zoo's model:")
        for s in exp.approximated:
            print(f"  - {s}")
    if exp.exact:
        print("nothing left out: MuJoCo integrates the same equations of motion")
    return 0
