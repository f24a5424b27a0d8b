"""Benchmark: steps per second of `simulate` (RK4, 1 ms) on rotary_pendulum, against peers measured
in the same run on the same machine:

  bare-pinocchio : the least a Python RK4 loop over Pinocchio can do per step (4 x pin.aba with the
                   damping torque, pin.integrate; no inputs, no work integrals, no recording).
The ratio says what the library's bookkeeping (input schedule, friction, work integrals, manifold
chart, recording) costs on top of Pinocchio itself.

Prints each rate and the ratios; best of --repeat runs (the minimum time is the least perturbed).
    python scripts/benchmark_simulate.py [--repeat 5] [--t-final 2]
"""
import argparse
import time

import numpy as np
import pinocchio as pin

import lagrangian_zoo as lz
from lagrangian_zoo.simulate import simulate


def best_time(fn, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def bare_pinocchio(mech, n, dt):
    model, data = mech.model, mech.model.createData()
    b = model.damping
    q, v = mech.to_model([0, 0, 0], [0, 0, 0])
    tau_in = np.array([0.15, 0.0, 0.0])

    def f(q, v):
        return pin.aba(model, data, q, v, tau_in - b * v)

    for _ in range(n):
        k1v, k1a = v, f(q, v)
        k2v = v + 0.5 * dt * k1a
        k2a = f(pin.integrate(model, q, 0.5 * dt * k1v), k2v)
        k3v = v + 0.5 * dt * k2a
        k3a = f(pin.integrate(model, q, 0.5 * dt * k2v), k3v)
        k4v = v + dt * k3a
        k4a = f(pin.integrate(model, q, dt * k3v), k4v)
        q = pin.integrate(model, q, dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v))
        v = v + dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--t-final", type=float, default=2.0)
    args = ap.parse_args()
    dt = 1e-3
    n = int(round(args.t_final / dt))
    mech = lz.load("rotary_pendulum")
    sc = mech.spec.scenario("paper_torque_test", mech)
    plant = mech.plant()
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    ours = best_time(lambda: simulate(plant, q0, v0, args.t_final, inputs=sc.inputs, dt=dt), args.repeat)
    bare = best_time(lambda: bare_pinocchio(mech, n, dt), args.repeat)
    rate = lambda t: n / t  # noqa: E731
    print(f"rotary_pendulum, RK4, dt = {dt} s, {n} steps, best of {args.repeat}")
    print(f"{'lagrangian-zoo simulate':28s} {rate(ours):10.0f} steps/s")
    print(f"{'bare Pinocchio RK4 loop':28s} {rate(bare):10.0f} steps/s   ratio ours/bare = {bare / ours:.2f}")


if __name__ == "__main__":
    main()
