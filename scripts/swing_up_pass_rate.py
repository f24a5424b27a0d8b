"""Pass rate of `swing_up_and_balance` over many seeded random starts, and how the sweep scales.

Each trial: q1 ~ U(-pi, pi), q2 ~ U(-0.5, 0.5), q3 ~ U(-pi, pi), rates ~ U(-1, 1) rad/s, no push,
RK4 at 2 ms, 500 Hz control, 12 s; it passes if |q3| < 0.05 rad from some t <= 9 s to the end with
the torques within their limits (the criterion of tests/test_control.py).

    python scripts/swing_up_pass_rate.py --starts 100 --workers 2 [--compare-serial]

Trials are independent: lagrangian_zoo.sweep.run_many runs them on a process pool (one machine) or
on any executor (a Dask cluster beyond one). --compare-serial times the same trials serially in the
same run and prints the speed-up.
"""
import argparse
import time
from functools import lru_cache

import numpy as np

import lagrangian_zoo as lz
from lagrangian_zoo.control.metrics import settle_time
from lagrangian_zoo.mechanisms.rotary_pendulum.control import PAPER_TORQUES
from lagrangian_zoo.mechanisms.rotary_pendulum.scenarios import swing_up_and_balance_scenario
from lagrangian_zoo.simulate import simulate
from lagrangian_zoo.sweep import default_workers, run_many


@lru_cache(maxsize=1)
def _mechanism():
    """Loaded once per worker process (xacro and URDF parsing are not free)."""
    return lz.load("rotary_pendulum")


def trial(seed: int):
    mech = _mechanism()
    rng = np.random.default_rng(seed)
    p0 = [rng.uniform(-np.pi, np.pi), rng.uniform(-0.5, 0.5), rng.uniform(-np.pi, np.pi)]
    pd0 = list(rng.uniform(-1.0, 1.0, 3))
    sc = swing_up_and_balance_scenario(mech, p0=p0, pd0=pd0, push_torque=0.0, dt=2e-3, t_final=12.0)
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    res = simulate(mech.plant(), q0, v0, sc.t_final, sc.inputs, dt=sc.dt)
    angle = mech.coordinates.from_trajectory(mech.model, res["q"], res["v"])[0][:, 2]
    angle = np.angle(np.exp(1j * angle))
    t_s = settle_time(res["t"], angle, 0.05)
    within = bool(np.all(np.abs(res["u"]) <= np.array(PAPER_TORQUES) + 1e-15))
    return {"seed": seed, "settle": t_s, "passed": t_s is not None and t_s <= 9.0 and within,
            "peak": np.abs(res["u"]).max(axis=0).tolist()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=100)
    ap.add_argument("--workers", type=int, default=default_workers())
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--compare-serial", action="store_true")
    args = ap.parse_args()
    seeds = list(range(args.seed, args.seed + args.starts))
    start = time.perf_counter()
    results = run_many(trial, seeds, workers=args.workers)
    wall = time.perf_counter() - start
    passed = sum(r["passed"] for r in results)
    settles = np.array([r["settle"] for r in results if r["settle"] is not None])
    print(f"swing_up_and_balance: {passed}/{len(results)} random starts passed "
          f"({100 * passed / len(results):.1f} %), {args.workers} worker(s), {wall:.1f} s wall")
    if len(settles):
        print(f"settle time [s]: median {np.median(settles):.2f}, "
              f"90th percentile {np.percentile(settles, 90):.2f}, max {settles.max():.2f}")
    failed = [r["seed"] for r in results if not r["passed"]]
    if failed:
        print(f"failed seeds: {failed}")
    if args.compare_serial:
        start = time.perf_counter()
        run_many(trial, seeds, workers=1)
        serial = time.perf_counter() - start
        print(f"serial {serial:.1f} s; speed-up with {args.workers} workers: {serial / wall:.2f}x")


if __name__ == "__main__":
    main()
