"""``lagrangian-zoo bench``: structure of the results and the agreement check (never timings).

The agreement is an independent cross-check of the whole stack: MuJoCo integrates the same URDF
with its own dynamics code (its URDF importer, CRB/RNE, its RK4); the two engines' trajectories
must agree within bench.AGREEMENT_TOL (1e-8 rad, rad/s; measured ~1e-13 on rotary_pendulum).
"""
import json

import pytest

import lagrangian_zoo.bench as bench
from lagrangian_zoo.cli import main

KEYS = (("single", "ratio_vs_mujoco"), ("batch", "threads_1", "ratio_vs_mujoco"),
        ("batch", "threads_2", "ratio_vs_mujoco"), ("work_precision", "speedup_vs_mujoco"),
        ("floor", "batch_fraction_of_floor"))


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
    res = json.loads(capsys.readouterr().out)
    for r in [res] + ([res["largest"]] if res["largest"] else []):
        for path in KEYS:
            value = _get(r, path)
            assert isinstance(value, float) and value > 0, path
        assert r["agreement"]["ok"] and r["agreement"]["max_diff"] <= bench.AGREEMENT_TOL
        wp = r["work_precision"]
        assert wp["ours"]["error"] <= wp["target_error"] and wp["mujoco"]["error"] <= wp["target_error"]
        assert r["floor"]["threads_1"]["us_per_state"] > 0
    assert res["mechanism"] == "rotary_pendulum" and res["config"]["quick"] is True


TINY = dict(single_t=0.05, batch_B=3, batch_steps=20, wp_B=2, wp_T=0.05, repeats=1)


def test_bench_fails_when_the_engines_disagree(monkeypatch, capsys):
    """MuJoCo's pendulum 1 % heavier than the URDF says: the check must catch it and fail the command."""
    monkeypatch.setattr(bench, "QUICK", TINY)
    monkeypatch.setattr(bench, "largest_mechanism", lambda: None)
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


def test_bench_table_prints_every_section(monkeypatch, capsys):
    monkeypatch.setattr(bench, "QUICK", TINY)
    monkeypatch.setattr(bench, "largest_mechanism", lambda: None)
    assert main(["bench", "--quick"]) == 0
    out = capsys.readouterr().out
    for section in ("single", "batch", "work-precision", "floor", "agreement"):
        assert section in out
    assert "ok" in out.splitlines()[-1]
