"""lagrangian-zoo export NAME [--format urdf|mjcf] [--set KEY=VALUE ...] -o FILE"""
from ..errors import ZooError
from ..mechanism import load
from .common import add_set_option, parse_overrides, writable_output
from ..atomic import write_text

FORMATS = ("urdf", "mjcf")


def add_parser(sub):
    p = sub.add_parser("export", help="write a mechanism as URDF or MJCF (MuJoCo: actuators, floor, gravity)",
                       description="Write a mechanism's model file with your parameters. MJCF carries the joints' "
                                   "damping and friction, a motor per actuated joint with the spec's limits, a "
                                   "floor where the mechanism stands on one and the gravity; what MJCF cannot say "
                                   "is listed at the top of the file and printed here.")
    p.add_argument("name", help="mechanism name (see `lagrangian-zoo list`)")
    # no argparse `choices`: an unknown format gets the zoo's one-line error (exit 2) like other bad values
    p.add_argument("--format", "-f", default="urdf", metavar="{urdf,mjcf}", help="file format (default: urdf)")
    add_set_option(p)
    p.add_argument("-o", "--output", required=True, help="file to write (.urdf / .xml)")
    p.set_defaults(run=run)


def run(args):
    if args.format not in FORMATS:
        raise ZooError(f"unknown export format {args.format!r}; allowed: {', '.join(FORMATS)}")
    path = writable_output(args.output, f"{args.format.upper()} file")
    other = {"urdf": (".mjcf",), "mjcf": (".urdf",)}[args.format]
    if path.suffix.lower() in other:   # the other format's name: a user would load it with the wrong parser
        raise ZooError(f"{args.format.upper()} file {path}: the suffix {path.suffix} names the other format; "
                       f"write {args.format.upper()} to {'.urdf' if args.format == 'urdf' else '.xml'} "
                       f"(or give --format {'mjcf' if args.format == 'urdf' else 'urdf'})")
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    if args.format == "urdf":
        write_text(path, mech.urdf)
        print(f"wrote {path} (URDF, nq = {mech.model.nq}, nv = {mech.model.nv}"
              + (f"; add the root joint {mech.spec.root_joint} when you load it)" if mech.spec.root_joint else ")"))
        return 0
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
