"""Benchmark: steps per second of `simulate` (RK4, 1 ms) on rotary_pendulum, against peers measured
in the same run on the same machine:

  bare-pinocchio : the least a Python RK4 loop over Pinocchio can do per step (4 x pin.aba with the
                   damping torque, pin.integrate; no inputs, no work integrals, no recording).
  closed-form    : the paper's own equations (typo-corrected, derived by sympy and lambdified:
                   crosscheck.paper_equations) in a plain numpy RK4 loop, what a user would code
                   from the paper; it models the paper's assumptions, so the final states are
                   compared with the URDF variant paper_assumptions run by lagrangian-zoo.
The ratios say what the library's bookkeeping (input schedule, friction, work integrals, manifold
chart, recording) costs on top of Pinocchio itself, and how Pinocchio compares with closed form.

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


def closed_form(mech, n, dt):
    from lagrangian_zoo.crosscheck import paper_equations

    f = paper_equations(mech)
    x = np.zeros(6)
    for i in range(n):
        u = [0.15, 0.0] if i * dt < 1.0 else [0.0, 0.13]
        g = lambda y: np.concatenate([y[3:], f(y[:3], y[3:], u)])  # noqa: E731
        k1 = g(x)
        k2 = g(x + dt / 2 * k1)
        k3 = g(x + dt / 2 * k2)
        k4 = g(x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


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
    paper = lz.load("rotary_pendulum", variant="paper_assumptions")
    closed = best_time(lambda: closed_form(paper, n, dt), args.repeat)
    x_closed = closed_form(paper, n, dt)
    x_zoo = lz.run_scenario(paper, "paper_torque_test", t_final=args.t_final, dt=dt)
    rate = lambda t: n / t  # noqa: E731
    print(f"rotary_pendulum, RK4, dt = {dt} s, {n} steps, best of {args.repeat}")
    print(f"{'lagrangian-zoo simulate':28s} {rate(ours):10.0f} steps/s")
    print(f"{'bare Pinocchio RK4 loop':28s} {rate(bare):10.0f} steps/s   ratio ours/bare = {bare / ours:.2f}")
    print(f"{'closed-form paper equations':28s} {rate(closed):10.0f} steps/s   ratio ours/closed = {closed / ours:.2f}")
    print(f"closed form vs lagrangian-zoo (variant paper_assumptions), final state: max |dp| = "
          f"{np.abs(x_zoo.p[-1] - x_closed[:3]).max():.2e} rad")


if __name__ == "__main__":
    main()
