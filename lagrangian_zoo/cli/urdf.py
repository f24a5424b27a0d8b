"""lagrangian-zoo urdf NAME [--set KEY=VALUE ...] [-o FILE]"""
import sys

from .common import add_set_option, parse_overrides, writable_output


def add_parser(sub):
    p = sub.add_parser("urdf", help="generate a mechanism's URDF with your parameters",
                       description="Generate a validated URDF from the mechanism's xacro.")
    p.add_argument("name", help="mechanism name (see `lagrangian-zoo list`)")
    add_set_option(p)
    p.add_argument("-o", "--output", help="URDF file to write (default: standard output)")
    p.set_defaults(run=run)


def run(args):
    from ..atomic import write_text
    from ..mechanism import load
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    if args.output:
        path = writable_output(args.output, "URDF")
        write_text(path, mech.urdf)
        print(f"wrote {path} (nq = {mech.model.nq}, nv = {mech.model.nv})", file=sys.stderr)
    else:
        sys.stdout.write(mech.urdf)
    return 0
