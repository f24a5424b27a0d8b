"""Pass rate of the twip's LQR balance from seeded tilts: python scripts/twip_balance_pass_rate.py [N] [LIMIT]

Each run starts at rest, tilted by alpha0 drawn uniformly in [-LIMIT, LIMIT] rad (numpy
default_rng(seed)), runs the `balance` scenario (4 ms sampled LQR, torques saturated at 0.379 N m)
for t_final seconds, and passes if it ends upright (|alpha| < 1e-3 rad, |alpha'| < 1e-2 rad/s)
without the body passing the horizontal. Prints the pass rate of each variant.
"""
import sys

import numpy as np

from lagrangian_zoo import load, run_scenario


def balanced(tr) -> bool:
    alpha, rate = tr.p[:, 5], tr.pd[:, 5]
    return bool(abs(alpha[-1]) < 1e-3 and abs(rate[-1]) < 1e-2 and np.abs(alpha).max() < np.pi / 2)


def pass_rate(mech, n: int = 20, limit: float = 0.3, seed: int = 0, t_final: float = 3.0):
    """(fraction passed, [(alpha0, passed, final alpha)])."""
    rng = np.random.default_rng(seed)
    results = []
    for alpha0 in rng.uniform(-limit, limit, n):
        tr = run_scenario(mech, "balance", t_final=t_final, dt=0.004, options={"alpha0": float(alpha0)})
        results.append((float(alpha0), balanced(tr), float(tr.p[-1, 5])))
    return sum(ok for _, ok, _ in results) / n, results


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    n = int(argv[0]) if argv else 20
    from lagrangian_zoo.mechanisms.twip.control import BALANCE_LIMIT
    limit = float(argv[1]) if len(argv) > 1 else BALANCE_LIMIT
    for variant in ("slides", "body_motors"):
        rate, results = pass_rate(load("twip", variant=variant), n, limit)
        worst = max(abs(a) for a, _, _ in results)
        print(f"twip {variant}: {rate * 100:.0f} % of {n} tilts in +-{limit} rad recovered (largest |alpha0| "
              f"{worst:.3f} rad)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
