"""lagrangian-zoo critical-speed NAME [--conicity L] [--speeds LO:HI:N] [--plot FILE.png] [--json]"""
import json

from ..errors import ZooError
from .common import add_set_option, parse_overrides, plot_output


def add_parser(sub):
    p = sub.add_parser("critical-speed", help="linear critical speed: where the least-damped eigenvalue crosses "
                                              "the imaginary axis",
                       description="Sweep the mechanism's speed parameter (SPEC.extras['critical_speed']), "
                                   "linearise about the static equilibrium at each speed and find where the "
                                   "largest real part of the eigenvalues turns positive (bisection).")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--conicity", type=float, help="equivalent conicity (in (0, 1))")
    p.add_argument("--speeds", metavar="LO:HI:N",
                   help=f"speed grid [m/s]: 0 <= LO < HI, 2 <= N <= {MAX_SPEEDS} (default: the mechanism's "
                        f"range, 30 points)")
    p.add_argument("--plot", metavar="FILE.png", help="plot the least damping ratio against speed")
    p.add_argument("--json", action="store_true", help="print JSON")
    add_set_option(p)
    p.set_defaults(run=run)


MAX_SPEEDS = 1000   # linearisations per sweep (~0.05 s each on rail_vehicle): beyond, a run of hours


def _grid(text, default):
    import numpy as np
    if text is None:
        lo, hi, n = default[0], default[1], 30
    else:
        try:
            lo, hi, n = text.split(":")
            lo, hi, n = float(lo), float(hi), int(n)
        except ValueError:
            raise ZooError(f"--speeds {text!r}: expected LO:HI:N, e.g. 5:150:30") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi and 2 <= n <= MAX_SPEEDS):
        raise ZooError(f"--speeds {lo:g}:{hi:g}:{n}: need 0 <= LO < HI (finite, m/s) and 2 <= N <= {MAX_SPEEDS}")
    return np.linspace(lo, hi, n)


def run(args):
    from ..mechanism import load
    from ..modes import critical_value
    overrides = parse_overrides(args.overrides)
    mech = load(args.name, variant=args.variant, **overrides)
    info = mech.spec.extras.get("critical_speed")
    if info is None:
        raise ZooError(f"{mech.name} declares no speed parameter (SPEC.extras['critical_speed'])")
    if args.conicity is not None:
        mech = load(args.name, variant=args.variant, **{**overrides, info["conicity"]: args.conicity})
    speeds = _grid(args.speeds, info["range"])
    path = plot_output(args.plot) if args.plot else None   # refused before the sweep, not after it
    vc, sweep = critical_value(mech, info["speed"], speeds)
    lam = mech.params.get(info.get("conicity"))
    result = {"mechanism": mech.name, "conicity": lam, "critical_speed": vc,
              "critical_speed_kmh": None if vc is None else vc * 3.6,
              "sweep": [{"speed": r["value"], "max_real": r["max_real"], "min_damping_ratio": r["min_damping_ratio"]}
                        for r in sweep]}
    if path is not None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot([r["value"] for r in sweep], [r["min_damping_ratio"] for r in sweep], "o-")
        ax.axhline(0, color="k", lw=0.8)
        if vc is not None:
            ax.axvline(vc, color="r", ls="--", label=f"critical {vc:.1f} m/s")
            ax.legend()
        ax.set_xlabel("speed [m/s]")
        ax.set_ylabel("least damping ratio")
        ax.set_title(f"{mech.name}, conicity {lam:g}")
        ax.grid(True)
        fig.tight_layout()
        from ..atomic import atomic_output
        with atomic_output(path) as fh:  # whole or not at all
            fig.savefig(fh, dpi=100, format=path.suffix.lstrip(".") or "png")
        plt.close(fig)
    if args.json:
        print(json.dumps(result, indent=1))
        return 0
    if vc is None:
        print(f"{mech.name} (conicity {lam:g}): no crossing between {speeds[0]:g} and {speeds[-1]:g} m/s "
              f"(largest real part {sweep[0]['max_real']:.3g} .. {sweep[-1]['max_real']:.3g} 1/s)")
    else:
        print(f"{mech.name} (conicity {lam:g}): linear critical speed {vc:.2f} m/s = {vc * 3.6:.1f} km/h")
    return 0
