"""run_many gives the same results serially and on a process pool, in item order."""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.sweep import run_many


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
