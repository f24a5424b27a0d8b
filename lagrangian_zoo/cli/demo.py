"""lagrangian-zoo demo [--out DIR]: every mechanism, its demo scenarios, all outputs."""
import json

from .common import writable_dir


def add_parser(sub):
    p = sub.add_parser("demo", help="run every mechanism's demo scenarios; write URDF, .npz, PNG, HTML",
                       description="For every mechanism: write its URDF, run its demo scenarios, save the "
                                   "trajectories, a plot and a replay page each, and print a summary table.")
    p.add_argument("--out", default="demo_out", help="output folder (default: demo_out)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run_scenario(*args, **kwargs):
    """lagrangian_zoo.run.run_scenario, imported when the demo runs (the parser imports this module
    for --help); a module attribute, so that the tests can share runs through it."""
    from .. import run as run_module
    return run_module.run_scenario(*args, **kwargs)


def run(args):
    from .. import kernel
    from tqdm import tqdm
    from ..atomic import write_text
    from ..mechanism import list_mechanisms, load
    from ..mechanisms import get
    from ..plotting import plot_trajectory
    from ..replay import write_replay
    out = writable_dir(args.out)
    jobs = [(name, sc) for name in list_mechanisms()
            for sc in (get(name).demo_scenarios or (get(name).default_scenario,))]
    rows = []
    mechs = {}
    kernel.library()   # a first-use build happens here, announced on its own lines, before the bar and timings
    for name, scenario in tqdm(jobs, desc="demo", unit="run", disable=args.no_progress):
        if name not in mechs:
            mechs[name] = load(name)
            write_text(writable_dir(out / name) / f"{name}.urdf", mechs[name].urdf)
        mech, folder = mechs[name], out / name
        with kernel.stopwatch() as clock:   # a kernel build or wait is never a run's time
            traj = run_scenario(mech, scenario)
        elapsed = clock.seconds
        traj.save(folder / f"{scenario}.npz")
        plot_trajectory(traj, folder / f"{scenario}.png", mech=mech)
        write_replay(traj, folder / f"{scenario}.html")
        balance = traj.energy_balance_error()
        rows.append({"mechanism": name, "scenario": scenario, "t_final": float(traj.t[-1]),
                     "steps": len(traj) - 1, "seconds": elapsed, "final": traj.final(),
                     "energy_balance_error_J": balance})
    write_text(out / "summary.json", json.dumps(rows, indent=2))
    print(f"{'mechanism':18s} {'scenario':24s} {'t [s]':>6s} {'steps':>7s} {'wall [s]':>8s} "
          f"{'max|dE-W| [J]':>13s}  final state (paper coordinates)")
    for r in rows:
        final = ", ".join(f"{k}={v:.4g}" for k, v in r["final"].items())
        print(f"{r['mechanism']:18s} {r['scenario']:24s} {r['t_final']:6.2f} {r['steps']:7d} "
              f"{r['seconds']:8.2f} {r['energy_balance_error_J']:13.2e}  {final}")
    print("max|dE-W|: largest mismatch over the run between the energy change and the work of the inputs, "
          "friction and external forces (a check of the integration)")
    print(f"outputs in {out}/<mechanism>/ (URDF, .npz, .png, .html); summary in {out / 'summary.json'}")
    return 0
