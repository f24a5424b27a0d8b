"""Peak memory of a large batch: B trajectories x N RK4 steps of rotary_pendulum (README figure).

    python scripts/batch_memory.py [--B 10000] [--steps 2000] [--record-every 100|none]

Prints the peak resident set size of the process (ru_maxrss: everything, Python, Pinocchio, numpy and
the initial states included) before and after the run, and what recording every sample would hold.
Run it once per setting (the peak of a process never goes down)."""
import argparse
import resource
import time

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--B", type=int, default=10_000)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--record-every", default="none", help="k (every k-th sample) or none (final state only)")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    import lagrangian_zoo as lz
    from lagrangian_zoo.batch import simulate_batch
    mech = lz.load("rotary_pendulum")
    plant = mech.plant()
    rng = np.random.default_rng(0)
    states = [mech.to_model(rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.5, 0.5, 3)) for _ in range(args.B)]
    Q, V = np.array([s[0] for s in states]), np.array([s[1] for s in states])
    every = None if args.record_every == "none" else int(args.record_every)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    start = time.perf_counter()
    res = simulate_batch(plant, Q, V, args.steps * 1e-3, dt=1e-3, record_every=every, energy=False,
                         threads=args.threads)
    wall = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    full = args.B * (args.steps + 1) * (plant.nq + plant.nv + plant.nu + 3) * 8 / 1e9
    print(f"B = {args.B}, {args.steps} steps, record_every = {args.record_every}: {len(res.t)} samples kept; "
          f"peak RSS {before:.0f} MB before, {peak:.0f} MB after; {wall:.1f} s ({res.info['paths']}); "
          f"every sample would hold {full:.1f} GB")


if __name__ == "__main__":
    main()
