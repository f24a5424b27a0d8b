import os
from pathlib import Path

import pytest

import lagrangian_zoo as lz


@pytest.fixture(scope="session", autouse=True)
def compiled_kernel():
    """Build the compiled RK4 kernel (once per machine and pin installation) before any test runs. A
    first use inside a test's subprocess would put the 1-2 min build under that test's timing: the
    interrupt tests signal a run after a second and failed in a fresh clone while it compiled."""
    from lagrangian_zoo import kernel
    return kernel.library()


@pytest.fixture(scope="session")
def rotary():
    return lz.load("rotary_pendulum")


@pytest.fixture(scope="session")
def torque_test(rotary):
    return lz.run_scenario(rotary, "paper_torque_test")


@pytest.fixture(scope="session")
def executed_notebook(tmp_path_factory):
    """``execute(path, dest=None) -> executed notebook file``: each notebook is executed once per session
    (scripts/build_docs.py's ``execute_notebook``: nbclient, a fresh kernel, ZOO_NOTEBOOK_OUT in a
    folder of its own) and the result shared by the conformance suite (test_zoo_conformance.py, which
    asserts that it executes) and the docs build (test_docs.py, which renders its outputs). Each of the
    two used to execute all the notebooks itself (100 s of the suite). A failed execution is kept and
    raised again to every caller. The key is the notebook's path and its text: an edited notebook runs again."""
    import shutil

    from scripts.build_docs import execute_notebook
    done = {}

    def execute(path, dest=None, workdir=None):
        path = Path(path).resolve()
        key = (str(path), path.read_text(), os.environ.get("LAGRANGIAN_ZOO_REPO"))
        if key not in done:
            folder = tmp_path_factory.mktemp(f"nb_{path.stem}")
            out = folder / "executed" / path.name
            out.parent.mkdir()
            try:
                execute_notebook(path, out, folder)
                done[key] = out
            except Exception as e:  # noqa: BLE001 - kept to be raised again to the next caller
                done[key] = e
        result = done[key]
        if isinstance(result, Exception):
            raise result
        if dest is not None:
            shutil.copy(result, dest)
        return result

    return execute


@pytest.fixture(scope="session")
def scenario_run():
    """``run(mech, scenario, t_final=None) -> Trajectory``: ``lz.run_scenario`` with its defaults (RK4,
    the scenario's step), memoised for the session. The demo scenarios' full runs are what the demo
    command (test_cli.py), the model cards' results (test_zoo_conformance.py) and the replay pages
    (test_browser.py, up to 2 s: the whole of most demo scenarios) all need: 1-2 min of simulation
    for rail_vehicle and walking_leg, made once. The key is the model (name, variant, URDF text, every
    parameter), the scenario's name and the horizon it resolves to (None: the scenario's own), so a
    hit is the same computation; each call returns a copy, so no test sees another's edits."""
    import copy

    from lagrangian_zoo.mechanism import Mechanism
    from lagrangian_zoo.run import run_scenario
    done = {}

    def run(mech, scenario, t_final=None):
        if isinstance(mech, str):
            mech = lz.load(mech)
        assert isinstance(mech, Mechanism) and isinstance(scenario, str), (mech, scenario)
        resolved = mech.spec.scenario(scenario, mech).t_final if t_final is None else float(t_final)
        key = (mech.name, mech.variant, mech.urdf, repr(sorted(mech.params.items())), scenario, resolved)
        if key not in done:
            done[key] = run_scenario(mech, scenario, t_final=t_final)
        return copy.deepcopy(done[key])

    return run


@pytest.fixture(scope="session")
def memoised_run_scenario(scenario_run):
    """``run_scenario`` with a call of the defaults (a mechanism, a scenario name and at most a horizon)
    served by ``scenario_run``; any other call goes to the real function."""
    import lagrangian_zoo.run
    from lagrangian_zoo.mechanism import Mechanism
    real = lagrangian_zoo.run.run_scenario

    def run_scenario(mech, scenario=None, t_final=None, **kwargs):
        if kwargs or not isinstance(mech, Mechanism) or not isinstance(scenario, str):
            return real(mech, scenario, t_final=t_final, **kwargs)
        return scenario_run(mech, scenario, t_final)

    return run_scenario


def share_scenario_runs(mp, memoised):
    """Patch (MonkeyPatch ``mp``) run_scenario where the library and its scripts look it up: the package,
    lagrangian_zoo.run (the model cards' results), the demo command."""
    import lagrangian_zoo.cli.demo
    import lagrangian_zoo.run
    for module in (lz, lagrangian_zoo.run, lagrangian_zoo.cli.demo):
        mp.setattr(module, "run_scenario", memoised)


@pytest.fixture
def shared_scenario_runs(memoised_run_scenario, monkeypatch):
    """For one test: run_scenario of the defaults memoised for the session (``share_scenario_runs``)."""
    share_scenario_runs(monkeypatch, memoised_run_scenario)
    return memoised_run_scenario


@pytest.fixture(scope="session")
def share_runs():
    """``share_scenario_runs`` for a fixture of a wider scope (with its own pytest.MonkeyPatch)."""
    return share_scenario_runs
