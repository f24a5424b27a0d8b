"""The twip_extender damping study (Goher and Tokhi's abstract: "the impact of the joints damping on
the stability"): dominant eigenvalue of the upright equilibrium against c_v, open loop and under
the paper's five PID loops, and the PID settling time of a balance recovery against c_v and c_c.

    python scripts/twip_extender_damping.py --out study/ [--workers 2] [--linear-only]

Writes study/damping_study.md (tables) and study/damping_study.png into the folder given (only
there). Runs with lagrangian_zoo.sweep.run_many (processes); ~6 min on one loaded core.
"""
import argparse
import sys
from pathlib import Path

from lagrangian_zoo.atomic import write_text
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.mechanisms.twip_extender import studies


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="folder for damping_study.md and .png")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--linear-only", action="store_true", help="no simulations (seconds)")
    args = parser.parse_args(argv)
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"error: cannot create {out}: {exc.strerror}", file=sys.stderr)
        return 2
    try:
        study = studies.damping_study(simulate=not args.linear_only, workers=args.workers)
    except ZooError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    write_text(out / "damping_study.md", studies.damping_table(study))
    studies.plot_damping_study(study, out / "damping_study.png")
    print(studies.damping_table(study))
    return 0


if __name__ == "__main__":
    sys.exit(main())
