"""lagrangian-zoo modes NAME [--at EQUILIBRIUM] [--json] [--animate N -o mode.html] [--set K=V ...]"""
import json

from ..errors import ZooError
from .common import add_set_option, parse_overrides, writable_output


def add_parser(sub):
    p = sub.add_parser("modes", help="natural frequencies, damping ratios and mode shapes about the static equilibrium",
                       description="Find the static equilibrium under gravity (Newton from the named equilibrium, "
                                   "or the model's neutral configuration), linearise about it to M, C, K (gravity "
                                   "preload and force elements included) and print the modes: frequency [Hz], "
                                   "damping ratio, dominant body and direction. Any mechanism.")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--at", metavar="EQUILIBRIUM", help="start Newton from this equilibrium of the mechanism")
    p.add_argument("--step", type=float,
                   help="finite-difference step [m or rad] (default: lagrangian_zoo.modes.FD_STEP, 1e-6)")
    p.add_argument("--json", action="store_true", help="print JSON: {'modes': [{frequency_hz, damping_ratio, "
                                                       "body, direction, shape}, ...]}")
    p.add_argument("--animate", type=int, metavar="N", help="write a replay page animating mode N (1 = first row)")
    p.add_argument("-o", "--output", help="replay page for --animate (.html)")
    p.add_argument("--amplitude", type=float, default=0.05, help="animation amplitude of the largest entry "
                                                                 "(m or rad, > 0 and <= 10, default 0.05)")
    add_set_option(p)
    p.set_defaults(run=run)


MAX_AMPLITUDE = 10.0   # [m or rad] beyond, the animated linear mode means nothing (and 1e300 overflows)


def run(args):
    import numpy as np
    from ..mechanism import load
    from ..modes import FD_STEP, modal_analysis, mode_trajectory, velocity_names
    mech = load(args.name, variant=args.variant, **parse_overrides(args.overrides))
    if args.animate is not None and not args.output:
        raise ZooError("--animate needs -o FILE.html")
    if not (np.isfinite(args.amplitude) and 0 < args.amplitude <= MAX_AMPLITUDE):
        raise ZooError(f"--amplitude {args.amplitude!r} is not allowed; it must be > 0 and at most "
                       f"{MAX_AMPLITUDE:g} (m or rad: a linear mode is a small motion)")
    system, modes = modal_analysis(mech, at=args.at, h=FD_STEP if args.step is None else args.step)
    names = velocity_names(mech.model)
    if args.animate is not None:
        if not 1 <= args.animate <= len(modes):
            raise ZooError(f"--animate {args.animate}: there are modes 1 to {len(modes)}")
        from ..replay import write_replay
        path = writable_output(args.output, "replay page")
        mode = modes[args.animate - 1]
        info = write_replay(mode_trajectory(mech, system, mode, amplitude=args.amplitude), path, mech=mech)
        if not args.json:
            print(f"wrote {path}: mode {args.animate} ({mode.frequency_hz:.4g} Hz, {mode.body} {mode.direction}), "
                  f"{info['frames']} frames")
    if args.json:
        print(json.dumps({"mechanism": mech.name, "modes": [m.as_dict(names) for m in modes]}, indent=1))
        return 0
    print(f"{mech.name}: {len(modes)} modes about the static equilibrium (M, C, K {system.M.shape[0]}x"
          f"{system.M.shape[0]})")
    print(f"{'#':>3} {'frequency [Hz]':>14} {'damping ratio':>13}  body / direction")
    for k, m in enumerate(modes, 1):
        print(f"{k:>3} {m.frequency_hz:14.4f} {m.damping_ratio:13.4f}  {m.body} {m.direction}")
    return 0
