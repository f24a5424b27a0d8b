"""lagrangian-zoo sweep NAME --scenario S --vary KEY=START:STOP:NUM ... -o results.csv"""
from pathlib import Path

from .common import add_set_option, parse_options, parse_overrides, plot_output, writable_output


def add_parser(sub):
    from ..sweep import BACKENDS, BUILTIN_METRICS, MAX_RUNS
    p = sub.add_parser("sweep", help="run a grid or random samples over parameters, options or initial states",
                       description="Sweep a scenario over parameters (m3), scenario options (push_torque) or initial "
                                   "states (p0.q3, pd0.q1) with the batch engine; write one row per run (every varied "
                                   "value and metric) as CSV (and Parquet when pyarrow is installed) and a plot.")
    p.add_argument("name", help="mechanism name")
    p.add_argument("--scenario", help="scenario name (default: the mechanism's default)")
    p.add_argument("--vary", action="append", default=[], required=True, metavar="KEY=START:STOP:NUM",
                   help="a varied key and its values, repeatable (a grid over all); KEY: a parameter, a scenario "
                        "option, p0.COORD or pd0.COORD")
    p.add_argument("--samples", type=int,
                   help=f"N random points in the --vary box instead of the grid (1 to {MAX_RUNS:,}; a grid is "
                        f"capped at {MAX_RUNS:,} runs too)")
    p.add_argument("--seed", type=int, default=0, help="seed of --samples, >= 0 (default 0)")
    p.add_argument("--metric", action="append", default=[], metavar="M",
                   help=f"metric per run, repeatable: {', '.join(BUILTIN_METRICS)}, or MODULE:FUNCTION / "
                        f"FILE.py:FUNCTION of a Trajectory (default: final, max_abs)")
    p.add_argument("--backend", choices=BACKENDS, default="batch")
    p.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address (--backend dask; default: a "
                                                          "LocalCluster)")
    p.add_argument("--threads", type=int, default=1,
                   help="ABA threads (batch), worker processes (processes), local Dask workers (dask)")
    p.add_argument("--t-final", type=float, help="horizon [s] (default: the scenario's)")
    p.add_argument("--dt", type=float, help="RK4 step and recording interval [s] (default: the scenario's)")
    p.add_argument("--integrator", choices=("rk4", "adaptive"), default="rk4")
    p.add_argument("--record-every", type=int, default=1, help="keep every k-th sample for the metrics (memory)")
    p.add_argument("--chunk-size", type=int, help="runs per batch (default: all, or an even split over workers)")
    p.add_argument("--settle-tol", type=float, default=0.01, help="band of settle_time [rad or m], > 0 (default 0.01)")
    p.add_argument("--option", dest="options", action="append", default=[], metavar="KEY=VALUE",
                   help="fixed scenario option, repeatable")
    p.add_argument("--plot", help="plot file (default: the output's name with .png)")
    p.add_argument("--plot-metric", help="column shown in the plot (default: the first metric)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_set_option(p)
    p.add_argument("-o", "--output", required=True, help="results table (.csv)")
    p.set_defaults(run=run)


def run(args):
    from ..errors import ZooError
    from .. import kernel
    from ..sweep import sweep
    path = writable_output(args.output, "results table")
    if path.suffix.lower() != ".csv":
        raise ZooError(f"results table {path} must end in .csv (a .parquet twin is written when pyarrow is installed)")
    plot_path = plot_output(Path(args.plot) if args.plot else path.with_suffix(".png"))
    with kernel.stopwatch() as clock:   # without a first-use kernel build
        res = sweep(args.name, args.scenario, vary=args.vary, samples=args.samples, seed=args.seed, metrics=args.metric,
                    backend=args.backend, scheduler=args.scheduler, threads=args.threads, t_final=args.t_final,
                    dt=args.dt, integrator=args.integrator, record_every=args.record_every,
                    chunk_size=args.chunk_size, settle_tol=args.settle_tol,
                    overrides=parse_overrides(args.overrides), options=parse_options(args.options),
                    variant=args.variant, progress=not args.no_progress)
    elapsed = clock.seconds
    res.to_csv(path)
    written = [str(path)]
    try:
        import pyarrow  # noqa: F401
        written.append(str(res.to_parquet(path.with_suffix(".parquet"))))
    except ImportError:
        pass
    plot = res.plot(plot_path, args.plot_metric)
    if plot:
        written.append(str(plot))
    print(f"{args.name}/{res.scenario}: {len(res.rows)} runs ({res.info['backend']}, {res.info['threads']} "
          f"thread(s), {res.info['chunks']} chunk(s)) in {elapsed:.2f} s; wrote {', '.join(written)}")
    return 0
