"""The command line, run in-process through lagrangian_zoo.cli.main (and once as a subprocess)."""
import json
import subprocess
import sys

import numpy as np
import pytest

from lagrangian_zoo.cli import main
from lagrangian_zoo.trajectory import Trajectory


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_list(capsys):
    code, out, _ = run(capsys, "list")
    assert code == 0 and "rotary_pendulum" in out and "paper_torque_test" in out


def test_urdf_with_overrides(capsys, tmp_path):
    code, out, _ = run(capsys, "urdf", "rotary_pendulum", "--set", "m3=0.05")
    assert code == 0 and '<mass value="0.05"/>' in out
    code, _, err = run(capsys, "urdf", "rotary_pendulum", "-o", str(tmp_path / "sub" / "p.urdf"))
    assert code == 0 and (tmp_path / "sub" / "p.urdf").read_text().startswith("<?xml")


def test_simulate_then_replay(capsys, tmp_path):
    npz, html = tmp_path / "t.npz", tmp_path / "t.html"
    code, out, _ = run(capsys, "simulate", "rotary_pendulum", "--scenario", "paper_torque_test",
                       "--t-final", "0.5", "--dt", "0.002", "--set", "m3=0.05", "-o", str(npz))
    assert code == 0 and "0.5 s simulated (rk4, 251 samples every 0.002 s)" in out
    traj = Trajectory.load(npz)
    assert traj.t[-1] == pytest.approx(0.5) and np.diff(traj.t).max() == pytest.approx(0.002)
    assert traj.params["m3"] == 0.05
    code, out, _ = run(capsys, "replay", str(npz), "-o", str(html))
    assert code == 0 and html.stat().st_size < 3e6


@pytest.mark.parametrize("argv,pattern", [
    (["urdf", "furuta"], "unknown mechanism 'furuta'"),
    (["urdf", "rotary_pendulum", "--set", "mass=1"], "unknown parameter of rotary_pendulum 'mass'"),
    (["urdf", "rotary_pendulum", "--set", "m3"], "expected KEY=VALUE"),
    (["urdf", "rotary_pendulum", "--set", "m3=heavy"], "'m3': 'heavy' is not a number"),
    (["urdf", "rotary_pendulum", "--set", "L1=-0.1"], "'L1' = '-0.1' m is not physical"),
    (["simulate", "rotary_pendulum", "--scenario", "nope", "-o", "x.npz"], "unknown scenario"),
])
def test_errors_are_one_clear_line(capsys, tmp_path, monkeypatch, argv, pattern):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert pattern in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_replay_missing_and_corrupt_files(capsys, tmp_path):
    code, _, err = run(capsys, "replay", str(tmp_path / "none.npz"), "-o", str(tmp_path / "x.html"))
    assert code == 2 and "trajectory file not found" in err
    bad = tmp_path / "bad.npz"
    bad.write_text("garbage")
    code, _, err = run(capsys, "replay", str(bad), "-o", str(tmp_path / "x.html"))
    assert code == 2 and "not a readable .npz" in err


def test_output_folder_that_cannot_be_created(capsys, tmp_path):
    blocker = tmp_path / "afile"
    blocker.write_text("")
    code, _, err = run(capsys, "simulate", "rotary_pendulum", "-o", str(blocker / "t.npz"))
    assert code == 2 and "afile is a file, not a folder" in err
    code, _, err = run(capsys, "demo", "--out", str(blocker / "demo"))
    assert code == 2 and "cannot use output folder" in err and "afile is a file, not a folder" in err


def test_demo_writes_every_output(capsys, tmp_path, shared_scenario_runs):
    # the demo's runs, run_scenario(mech, scenario) with the defaults, are shared with the model cards'
    # results check and the browser test (conftest.scenario_run: the same computation, made once); the
    # command, its outputs and their energy balance are what is tested here
    code, out, _ = run(capsys, "demo", "--out", str(tmp_path / "d"), "--no-progress")
    assert code == 0
    rows = json.loads((tmp_path / "d" / "summary.json").read_text())
    from lagrangian_zoo import list_mechanisms
    assert {r["mechanism"] for r in rows} == set(list_mechanisms())
    for r in rows:
        folder = tmp_path / "d" / r["mechanism"]
        for suffix in (".npz", ".png", ".html"):
            assert (folder / f"{r['scenario']}{suffix}").stat().st_size > 0
        assert (folder / f"{r['mechanism']}.urdf").is_file()
        # 1e-5 J, or 1e-9 of the run's largest |E| for a heavy mechanism (a 45 t rail vehicle's energy is
        # ~1e6 J, a 41 g pendulum's ~0.2 J: the integrators' balance error scales with the energy)
        energy = Trajectory.load(folder / f"{r['scenario']}.npz").energy
        assert r["energy_balance_error_J"] < max(1e-5, 1e-9 * float(np.abs(energy).max()))


def test_console_script_help(capsys):
    # the entry point as a fresh interpreter runs it, once; each subcommand's --help in-process, through the
    # same main() and parser (an interpreter per subcommand, 5 more imports of the package, cost 7 s)
    res = subprocess.run([sys.executable, "-m", "lagrangian_zoo", "--help"], capture_output=True, text=True)
    assert res.returncode == 0 and "usage: lagrangian-zoo" in res.stdout
    for cmd in (["simulate"], ["replay"], ["demo"], ["urdf"], ["list"]):
        with pytest.raises(SystemExit) as exit_:
            main([*cmd, "--help"])
        assert exit_.value.code == 0 and f"usage: lagrangian-zoo {cmd[0]}" in capsys.readouterr().out


def test_simulate_scenario_options(capsys, tmp_path):
    npz = tmp_path / "s.npz"
    code, out, err = run(capsys, "simulate", "rotary_pendulum", "--scenario", "swing_up_and_balance",
                         "--option", "torque_limits=0.2,0.2", "--option", "t_final=0.3", "-o", str(npz))
    assert code == 0, err
    traj = Trajectory.load(npz)
    assert traj.t[-1] == pytest.approx(0.3)
    assert np.abs(traj.u).max() <= 0.2 + 1e-12 and np.abs(traj.u).max() > 0.13  # the new limit is used
    code, _, err = run(capsys, "simulate", "rotary_pendulum", "--scenario", "swing_up_and_balance",
                       "--option", "limit=1", "-o", str(npz))
    assert code == 2 and "unknown option of scenario swing_up_and_balance 'limit'; allowed:" in err
    code, _, err = run(capsys, "simulate", "rotary_pendulum", "--scenario", "swing_up_and_balance",
                       "--option", "torque_limits=0,0.2", "-o", str(npz))
    assert code == 2 and "limit" in err and "> 0" in err


@pytest.mark.parametrize("argv", [
    ["urdf", "rotary_pendulum", "-o", "/dev/full"],
    ["check", "rotary_pendulum", "--states", "5", "--json"],   # stdout is /dev/full below
])
def test_failed_writes_are_one_line(argv):
    with open("/dev/full", "w") as full:
        res = subprocess.run([sys.executable, "-m", "lagrangian_zoo", *argv], stdout=full, stderr=subprocess.PIPE,
                             text=True)
    assert res.returncode == 2
    assert "No space left on device" in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_output_below_a_regular_file(capsys, tmp_path):
    (tmp_path / "regfile").write_text("")
    code, _, err = run(capsys, "urdf", "rotary_pendulum", "-o", str(tmp_path / "regfile" / "x.urdf"))
    assert code == 2 and "regfile is a file, not a folder" in err


def test_list_describes_a_mechanism(capsys):
    code, out, _ = run(capsys, "list", "rotary_pendulum")
    assert code == 0
    assert "J3" in out and "kg m^2" in out and "paper Table 1" in out
    assert "torque_limits=(0.15, 0.13)" in out and "equilibria: upright, hanging" in out
