"""Sweeps (lagrangian_zoo.sweep): run_many's fan-out, the sweep on each backend (batch, processes,
Dask), reproducibility, the CLI's table and plot, and bad input.

Independent values: each sweep row is checked against ``run_scenario`` of the same parameters and
initial state (the single-trajectory path); backends must give the same floating-point results
(the same batch engine runs each chunk: chunking changes which rows share a batch, and rows are
independent, so results are bit-identical)."""
import socket
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.cli import main
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.sweep import run_many, sweep


def final_energy_drift(tilt):
    """Passive rotary pendulum released at q3 = tilt for 0.2 s: (tilt, q3(T), relative energy drift)."""
    mech = lz.load("rotary_pendulum")
    sc = mech.spec.scenario("passive", mech)
    sc.p0 = [0.0, 0.4, tilt]
    traj = lz.run_scenario(mech, sc, t_final=0.2)
    return tilt, float(traj.p[-1, 2]), float(abs(traj.energy[-1] - traj.energy[0]) / abs(traj.energy[0]))


def test_processes_equal_serial():
    tilts = [0.1, 0.5, 1.0, 2.0]
    serial = run_many(final_energy_drift, tilts)
    parallel = run_many(final_energy_drift, tilts, workers=2)
    assert [r[0] for r in parallel] == tilts                  # order kept
    assert parallel == serial                                 # same floating-point results
    assert all(r[2] < 1e-6 for r in serial)                   # and they are physical (energy kept)
    assert len({r[1] for r in serial}) == len(tilts)          # distinct runs, not one result copied


def test_any_executor_is_accepted():
    with ThreadPoolExecutor(2) as ex:  # stands in for a Dask client's executor
        assert run_many(np.square, [1, 2, 3], executor=ex) == [1, 4, 9]


def test_bad_worker_count():
    with pytest.raises(ZooError, match=r"workers = 0 is not allowed; use a whole number >= 1"):
        run_many(abs, [1], workers=0)


SMALL = dict(vary=["m3=0.035:0.045:2", "p0.q3=0.1:0.3:2"], t_final=0.1,
             metrics=["final", "max_abs", "energy_balance"], progress=False)


@pytest.fixture(scope="module")
def local_sweep():
    return sweep("rotary_pendulum", "passive", backend="batch", **SMALL)


def test_sweep_rows_equal_single_runs(local_sweep):
    assert [r["run"] for r in local_sweep.rows] == [0, 1, 2, 3]
    assert {(r["m3"], r["p0.q3"]) for r in local_sweep.rows} == {(0.035, 0.1), (0.035, 0.3), (0.045, 0.1),
                                                                  (0.045, 0.3)}
    for r in local_sweep.rows:
        mech = lz.load("rotary_pendulum", m3=r["m3"])
        sc = mech.spec.scenario("passive", mech)
        sc.p0 = [sc.p0[0], sc.p0[1], r["p0.q3"]]
        traj = lz.run_scenario(mech, sc, t_final=0.1)
        for k, name in enumerate(traj.coordinate_names):
            assert r[f"final_{name}"] == pytest.approx(traj.p[-1, k], abs=1e-10)
            assert r[f"max_abs_{name}"] == pytest.approx(np.abs(traj.p[:, k]).max(), abs=1e-10)
        assert r["energy_balance_error"] == pytest.approx(traj.energy_balance_error(), abs=1e-10)
        assert r["energy_balance_error"] < 1e-8          # passive: energy conserved


def test_processes_backend_equals_batch(local_sweep):
    res = sweep("rotary_pendulum", "passive", backend="processes", threads=2, **SMALL)
    assert res.info["chunks"] == 4 and res.rows == local_sweep.rows


@pytest.mark.slow
def test_dask_local_cluster_equals_batch(local_sweep):
    import distributed
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        res = sweep("rotary_pendulum", "passive", backend="dask", scheduler=cl.scheduler_address, chunk_size=2,
                    **SMALL)
    assert res.info["chunks"] == 2 and res.rows == local_sweep.rows


@pytest.mark.slow
def test_unreachable_scheduler_fails_fast():
    with socket.socket() as s:            # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    start = time.perf_counter()
    with pytest.raises(ZooError, match=r"cannot reach a Dask scheduler at 'tcp://127.0.0.1:\d+' within 5 s"):
        sweep("rotary_pendulum", "passive", backend="dask", scheduler=f"tcp://127.0.0.1:{port}", **SMALL)
    assert time.perf_counter() - start < 10


def test_random_samples_are_reproducible():
    kw = dict(vary=["p0.q3=0.1:0.5", "pd0.q1=-1:1"], samples=3, t_final=0.05, metrics=["final"], progress=False)
    a = sweep("rotary_pendulum", "passive", seed=3, **kw)
    b = sweep("rotary_pendulum", "passive", seed=3, **kw)
    c = sweep("rotary_pendulum", "passive", seed=4, **kw)
    assert a.rows == b.rows and a.rows != c.rows
    assert all(0.1 <= r["p0.q3"] <= 0.5 and -1 <= r["pd0.q1"] <= 1 for r in a.rows)


def test_cli_writes_table_and_heat_map(tmp_path, capsys):
    out = tmp_path / "res" / "results.csv"
    assert main(["sweep", "rotary_pendulum", "--scenario", "passive", "--vary", "p0.q3=0.1:0.3:2",
                 "--vary", "pd0.q1=0:1:2", "--metric", "final", "--metric", "settle_time", "--t-final", "0.05",
                 "--no-progress", "-o", str(out)]) == 0
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    assert header[:3] == ["run", "p0.q3", "pd0.q1"] and "final_q3" in header and "settle_time" in header
    assert len(lines) == 5
    assert (tmp_path / "res" / "results.png").stat().st_size > 1000
    assert "4 runs (batch" in capsys.readouterr().out


def test_custom_metric_function_and_line_plot(tmp_path):
    f = tmp_path / "mymetric.py"
    f.write_text("def peak_rate(traj):\n    return float(abs(traj.pd[:, 2]).max())\n")
    res = sweep("rotary_pendulum", "passive", vary=["p0.q3=0.1:0.3:3"], metrics=[f"{f}:peak_rate"], t_final=0.05,
                progress=False)
    assert all(r["peak_rate"] > 0 for r in res.rows)
    assert res.plot(tmp_path / "line.png").stat().st_size > 1000


@pytest.mark.parametrize("args,message", [
    (["--vary", "nope=0:1:3"], "unknown --vary key 'nope' for rotary_pendulum/passive; allowed: parameters"),
    (["--vary", "m3=0.04:0.04:3"], "the range 0.04:0.04 is empty"),
    (["--vary", "m3=0.03:0.05:0"], "NUM = 0 is not allowed; it must be >= 1"),
    (["--vary", "m3=0.03:0.05:-2"], "NUM = -2 is not allowed"),
    (["--vary", "m3=0.03:0.05:2.5"], "NUM '2.5' is not a whole number"),
    (["--vary", "m3=0.03:0.05"], "NUM is missing"),
    (["--vary", "m3=-1:0.05:2"], "parameter 'm3' = -1.0 kg is not physical"),
    (["--vary", "m3=0.03:0.05:2", "--threads", "0"], "threads = 0 is not allowed; use a whole number >= 1"),
    (["--vary", "m3=0.03:0.05:2", "--threads", "-3"], "threads = -3 is not allowed"),
    (["--vary", "m3=0.03:0.05:2", "--scheduler", "tcp://x:1"], "--scheduler is for --backend dask"),
    (["--vary", "m3=0.03:0.05:2", "--metric", "bogus"], "unknown metric 'bogus'"),
])
def test_bad_sweep_input(args, message, tmp_path, capsys):
    code = main(["sweep", "rotary_pendulum", "--scenario", "passive", *args, "--no-progress",
                 "-o", str(tmp_path / "r.csv")])
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


# ------------------------------------------------------------------------------ issue 21: labels, caps, zeros
READBACK = '''def ran(traj):
    """What the run itself used: its parameters and its first recorded state (paper coordinates)."""
    out = {f"p0.{n}": float(x) for n, x in zip(traj.coordinate_names, traj.p[0])}
    out.update({f"param.{k}": float(v) for k, v in traj.params.items()})
    return out
'''


@pytest.mark.parametrize("vary", [["cv=0:1:2", "param.cv=0:1:2"], ["tilt=0:0.1:2", "p0.theta1=0:0.1:2"],
                                  ["Q=0.05:0.1:2", "p0.Q=0.05:0.1:2"]])
def test_one_quantity_under_two_names_is_refused(vary):
    """Run 2 of `--vary cv=0:1:2 --vary param.cv=0:1:2` was labelled cv=1.0 and ran with cv=0 (the
    second spelling won); the option tilt sets p0.theta1, and p0.theta1 won. Both are refused by the
    quantity they set."""
    with pytest.raises(ZooError, match=r"--vary \S+ and --vary \S+ both set (param\.cv|p0\.theta1|p0\.Q); vary it"):
        sweep("twip_extender", "balance_recovery", vary=vary, t_final=0.002, progress=False)


def test_every_rows_labels_are_the_values_its_run_used(tmp_path):
    """Each row's labels read back from its own run: the option tilt (the scenario's initial theta1),
    the parameter cv and the initial Q, through a custom metric that sees only the Trajectory."""
    f = tmp_path / "readback.py"
    f.write_text(READBACK)
    res = sweep("twip_extender", "balance_recovery", vary=["tilt=0.01:0.05:2", "cv=0:0.002:2", "p0.Q=0.05:0.1:2"],
                metrics=[f"{f}:ran"], t_final=0.002, progress=False)
    assert len(res.rows) == 8
    for r in res.rows:
        assert r["ran.p0.theta1"] == pytest.approx(r["tilt"], abs=1e-12)
        assert r["ran.param.cv"] == pytest.approx(r["cv"], abs=1e-15)
        assert r["ran.p0.Q"] == pytest.approx(r["p0.Q"], abs=1e-12)
    assert {(r["tilt"], r["cv"], r["p0.Q"]) for r in res.rows} == {
        (a, b, c) for a in (0.01, 0.05) for b in (0.0, 0.002) for c in (0.05, 0.1)}


def test_a_label_the_scenario_overrides_is_refused():
    """lateral_kick_above sets its own speed V = 90.8 m/s: `--vary V=...` would label rows with speeds
    that never ran. The run's own parameters are read back and the mismatch named."""
    with pytest.raises(ZooError, match=r"--vary V: run 0 is labelled V=10 but ran with 90.8"):
        sweep("rail_vehicle", "lateral_kick_above", vary=["V=10:20:2"], t_final=0.002, dt=0.001, progress=False)


@pytest.mark.parametrize("args,message", [
    (["--t-final", "0"], "t_final = 0.0 s is not allowed; it must be > 0"),
    (["--dt", "0"], "dt = 0.0 s is not allowed; it must be > 0"),
    (["--settle-tol", "-1"], "--settle-tol -1.0 is not allowed; it must be a band > 0"),
    (["--samples", "100000000"], "--samples 100000000 is not allowed; use a whole number from 1 to 1,000,000"),
    (["--samples", "2", "--seed", "-1"], "--seed -1 is not allowed; use a whole number >= 0"),
    (["--metric", "os:system"], "metric 'os:system' failed on the run m3=0.03: TypeError"),
    (["--plot", "p.txt"], "'txt' is not an image format"),
])
def test_sweep_refuses_what_simulate_refuses(args, message, tmp_path, capsys):
    """--t-final 0 and --dt 0 were replaced by the defaults (`x or default`), --settle-tol -1 filled its
    column with NaN, --samples had no cap (1e8 ran out of memory), --seed -1, a raising metric and a
    .txt plot were tracebacks (the plot one after the whole sweep)."""
    vary = "m3=0.03:0.05" if "--samples" in args else "m3=0.03:0.05:2"
    code = main(["sweep", "rotary_pendulum", "--scenario", "passive", "--vary", vary, "--t-final", "0.01", *args,
                 "--no-progress", "-o", str(tmp_path / "r.csv")])
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "r.csv").exists()


def test_the_caps_are_stated_in_help(capsys):
    for argv, text in ((["sweep", "--help"], "1 to 1,000,000"), (["critical-speed", "--help"], "2 <= N <= 1000")):
        with pytest.raises(SystemExit):
            main(argv)
        assert text in " ".join(capsys.readouterr().out.split())
