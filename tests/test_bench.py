"""``lagrangian-zoo bench``: structure of the results, the agreement check and the step search
(never timings: speed is asserted only as the ratios the benchmark prints).

The agreement is an independent cross-check of the whole stack: MuJoCo integrates the same URDF
with its own dynamics code (its URDF importer, CRB/RNE, its RK4); the two engines' trajectories
must agree within bench.AGREEMENT_TOL (1e-8 rad, rad/s; measured ~1e-13 on rotary_pendulum).
"""
import json

import numpy as np
import pytest

import lagrangian_zoo.bench as bench
from lagrangian_zoo.cli import main
from lagrangian_zoo.inputs import Constant, PiecewiseConstant
from lagrangian_zoo.mechanism import list_mechanisms, load

KEYS = (("single", "ratio_vs_mujoco"), ("single", "ratio_vs_mujoco_rollout"), ("single", "ratio_vs_mj_step_loop"),
        ("batch", "threads_1", "ratio_vs_mujoco"), ("batch", "threads_2", "ratio_vs_mujoco"))


def _get(d, path):
    for k in path:
        d = d[k]
    return d


@pytest.fixture(autouse=True)
def _in_process(monkeypatch):
    """With OMP_WAIT_POLICY set, bench runs in this process (else it re-runs itself with it set)."""
    monkeypatch.setenv("OMP_WAIT_POLICY", "PASSIVE")


@pytest.mark.slow
def test_bench_quick_json_structure_and_agreement(capsys):
    assert main(["bench", "--quick", "--json"]) == 0
    captured = capsys.readouterr()
    res = json.loads(captured.out)
    for r in (res, res["largest"]):
        for path in KEYS:
            value = _get(r, path)
            assert isinstance(value, float) and value > 0, (r["mechanism"], path)
    assert res["agreement"]["ok"] and res["agreement"]["max_diff"] <= bench.AGREEMENT_TOL
    wp = res["work_precision"]
    assert wp["ours"]["error"] <= wp["target_error"] and wp["mujoco"]["error"] <= wp["target_error"]
    assert wp["speedup_vs_mujoco"] > 0 and wp["what"].startswith("integrator-order comparison")
    assert wp["mujoco"]["n"] % wp["step_unit"] == 0 and wp["step_unit"] == 2   # the switch at 1 s of 2 s
    assert res["floor"]["threads_1"]["us_per_state"] > 0
    assert res["mechanism"] == "rotary_pendulum" and res["config"]["quick"] is True
    # the largest row is the real model: rail_vehicle's plant has force elements, the kernel says so
    assert res["largest"]["mechanism"] == "rail_vehicle" and "real model" in res["largest"]["model"]
    assert res["largest"]["agreement"]["applicable"] is False
    assert "force elements" in res["largest"]["single"]["engine"] or "compiled" in res["largest"]["single"]["engine"]
    # every mechanism: a passive and a controlled scenario, each timed with the path it took
    assert set(res["scenarios"]) == set(list_mechanisms())
    for name, entry in res["scenarios"].items():
        assert entry["passive"]["scenario"] == "passive"
        for role in ("passive", "controlled"):
            e = entry[role]
            assert isinstance(e["ratio_vs_mujoco"], float) and e["ratio_vs_mujoco"] > 0, (name, role)
            assert e["path"].startswith(("compiled", "python")) and 0 < e["steps"] <= e["scenario_steps"]
    assert res["scenarios"]["twip"]["controlled"]["scenario"] == "balance"
    rate = res["controller_rate"]
    assert rate["rate_hz"] == 250.0 and set(rate["mechanisms"]) == set(list_mechanisms())
    for name, r in rate["mechanisms"].items():   # both runs on the kernel: the overhead is the controller's
        assert r["passive_steps_per_s"] > 0 and r["controlled_steps_per_s"] > 0, name
        assert r["path_passive"].startswith("compiled") and r["path_controlled"].startswith("compiled"), name
    assert res["scenarios"]["rotary_pendulum"]["controlled"]["scenario"] == "swing_up_and_balance"
    # progress: one line per item on stderr, none on stdout (which is the JSON alone)
    lines = captured.err.strip().splitlines()
    assert len(lines) >= 10 and all(line.startswith("[") for line in lines)


TINY = dict(single_t=0.05, batch_B=3, batch_steps=20, wp_B=2, wp_T=0.05, repeats=1, real_B=1, real_budget=0.01,
            scenario_budget=0.01, python_budget=0.01, wp_budget=0.01, rate_t=0.01, rate_repeats=1)


def _tiny(monkeypatch):
    monkeypatch.setattr(bench, "QUICK", TINY)
    monkeypatch.setattr(bench, "largest_mechanism", lambda: None)
    monkeypatch.setattr(bench, "scenario_mechanisms", lambda: [])


def test_bench_fails_when_the_engines_disagree(monkeypatch, capsys):
    """MuJoCo's pendulum 1 % heavier than the URDF says: the check must catch it and fail the command."""
    _tiny(monkeypatch)
    original = bench.Pair.__init__

    def heavier(self, mech):
        original(self, mech)
        self.m.body_mass[-1] *= 1.01
    monkeypatch.setattr(bench.Pair, "__init__", heavier)
    assert main(["bench", "--quick"]) == 2
    err = capsys.readouterr().err
    assert "the two engines disagree" in err and "the timings are void" in err


def test_bench_reruns_itself_with_a_passive_omp_policy(monkeypatch, capfd):
    """Without OMP_WAIT_POLICY the command runs itself in a subprocess with PASSIVE and returns its
    exit status (subprocess.call replaced here: its command line and policy are checked)."""
    import subprocess
    import sys
    calls = []

    def fake_call(cmd, env):
        calls.append((cmd, env["OMP_WAIT_POLICY"]))
        return 0
    monkeypatch.delenv("OMP_WAIT_POLICY")
    monkeypatch.setattr(subprocess, "call", fake_call)
    assert main(["bench", "--quick", "--json"]) == 0
    assert calls == [([sys.executable, "-m", "lagrangian_zoo", "bench", "--json", "--quick"], "PASSIVE")]


def test_bench_table_prints_every_section_and_progress_on_stderr(monkeypatch, capsys):
    _tiny(monkeypatch)
    assert main(["bench", "--quick"]) == 0
    captured = capsys.readouterr()
    for section in ("single", "vs rollout", "vs mj_step loop", "batch", "integrator order", "floor", "agreement"):
        assert section in captured.out
    assert "ok" in captured.out.splitlines()[-1]
    assert "[" not in captured.out.splitlines()[0]          # the table alone on stdout
    assert "rotary_pendulum single" in captured.err          # progress on stderr, one line per item
    assert all(line.startswith("[") for line in captured.err.strip().splitlines())


# ---- the step search ------------------------------------------------------------------------------

def test_grid_unit_puts_every_breakpoint_on_the_step_grid():
    two = PiecewiseConstant([(0.0, 1.0, [1.0]), (1.0, 2.0, [2.0])])
    assert bench.grid_unit(two, 2.0) == 2                     # n even: t = 1 s on the grid
    assert bench.grid_unit(two, 3.0) == 3                     # 1 s of 3 s: n a multiple of 3
    quarter = PiecewiseConstant([(0.5, 1.0, [1.0])])
    assert bench.grid_unit(quarter, 2.0) == 4                 # 0.5 s and 1 s of 2 s
    assert bench.grid_unit(Constant(np.ones(1)), 2.0) == 1


@pytest.mark.parametrize("unit", [1, 2, 3])
def test_fewest_steps_finds_the_smallest_grid_step_count(unit):
    """A model error: C (T/n)^4 (1 + (400/n)^2) on the grid (n a multiple of unit: fourth order, the
    second factor bending it off a pure power law so that the predicted n is off and the search has
    to bisect), plus a first-order jump where n is off the grid (the input switch inside a step). The
    answer: the smallest multiple of unit meeting the target, found here by scanning every multiple."""
    T, target = 2.0, bench.TARGET_ERROR
    for C in np.geomspace(1e-3, 1e5, 13):
        calls = []

        def error(n):
            calls.append(n)
            return C * (T / n) ** 4 * (1 + (400 / n) ** 2) + (0.0 if n % unit == 0 else 1e-3 / n)
        expected = next(k for k in range(unit, 10 ** 6, unit) if error(k) <= target)
        calls.clear()
        n, err = bench.fewest_steps(error, T, unit)
        assert n == expected and err <= target, C
        assert all(k % unit == 0 for k in calls)              # never an off-grid step count
        assert len(set(calls)) <= 25                          # a search, not a scan


def test_mujoco_step_search_meets_the_target_and_one_fewer_step_does_not():
    """rotary_pendulum's work-precision runs (the switch at 1 s of 2 s): MuJoCo's RK4 at the found n
    meets the target against the tightly integrated reference, at n - 2 (the next grid count) and
    at n - 1 (off the grid: the switch inside a step) it does not."""
    mech = load("rotary_pendulum")
    pair = bench.Pair(mech)
    inputs = bench._open_loop_inputs(mech)
    T, B = 2.0, 2
    Q, V = bench._random_states(pair, B, seed=3)
    ref = bench.simulate_batch(pair.plant, Q, V, T, inputs=inputs, dt=T / 10, integrator="adaptive", rtol=1e-13,
                               atol=1e-15, record_every=None, energy=False)
    th_ref, om_ref = pair.angles(ref.q_final, ref.v_final)
    unit = bench.grid_unit(inputs, T)
    assert unit == 2
    with bench._Rollout(0) as ro:
        runs = bench.MujocoRuns(pair, inputs, Q, V, T, ro)
        n, err = bench.fewest_steps(lambda k: runs.error(k, th_ref, om_ref), T, unit)
        assert n is not None and err <= bench.TARGET_ERROR
        assert runs.error(n, th_ref, om_ref) <= bench.TARGET_ERROR
        assert runs.error(n - unit, th_ref, om_ref) > bench.TARGET_ERROR
        assert runs.error(n - 1, th_ref, om_ref) > bench.TARGET_ERROR
        assert runs.error(n + 1, th_ref, om_ref) > bench.TARGET_ERROR     # odd: the switch is missed
