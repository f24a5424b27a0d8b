"""Controllers at their own rate (issue 18): a zero-order-hold controller is evaluated in Python once
per sample and each hold interval runs in the compiled kernel (``simulate.rk4.CompiledSegments``,
``kernel.HeldSegments``), never the Python right-hand side.

The independent reference is tests/reference_step.py (a plainly written RK4 on the Python plant,
the controller re-evaluated at multiples of its period). Tolerance: KERNEL_TOL of test_kernel.py
(1e-9: two summation orders of the same step over 200 steps; a lost input or a sample written to the
wrong row shows at 1e-4 or more)."""
import numpy as np
import pytest

import lagrangian_zoo as lz
from reference_step import rk4_run
from lagrangian_zoo import kernel
from lagrangian_zoo.bench.controller_rate import controller_rate_section
from lagrangian_zoo.inputs import ZeroOrderHold
from lagrangian_zoo.kernel import model as kernel_model
from lagrangian_zoo.run import scenario_setup
from lagrangian_zoo.simulate import simulate

KERNEL_TOL = 1e-9
PERIOD = 0.004      # [s] 250 Hz
DT = 1e-3           # [s] four steps per sample
T_FINAL = 0.2       # [s] 50 samples


@pytest.fixture(autouse=True)
def require_kernel(monkeypatch):
    monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "require")


class Feedback:
    """u = -gain B^T v, counting its calls (one per control sample)."""

    def __init__(self, plant, gain):
        self.Bt, self.gain, self.calls = plant.B.T, gain, 0

    def __call__(self, t, q, v):
        self.calls += 1
        return -self.gain * (self.Bt @ v)


def test_zoh_controller_runs_one_kernel_call_per_hold_interval(monkeypatch):
    """twip (rolling constraints): 50 samples, 50 controller calls, 50 kernel calls, and the
    trajectory of the independent reference with the controller held over each period."""
    mech = lz.load("twip")
    _, plant, q0, v0 = scenario_setup(mech, mech.spec.scenario("passive", mech))
    calls = []
    call = kernel_model.HeldSegments._call       # every lz_rk4 call of a held segment goes through it

    def counted(self, *args, **kwargs):
        calls.append(args[:2])          # (k, k1): the steps of this call
        return call(self, *args, **kwargs)

    monkeypatch.setattr(kernel_model.HeldSegments, "_call", counted)
    law = Feedback(plant, 0.05)
    res = simulate(plant, q0, v0, T_FINAL, inputs=ZeroOrderHold(law, PERIOD), dt=DT)
    n_samples = round(T_FINAL / PERIOD)
    assert res["path"] == "compiled RK4 kernel"
    assert law.calls == n_samples and len(calls) == n_samples
    assert all(k1 - k == round(PERIOD / DT) for k, k1 in calls)
    ref = rk4_run(plant, q0, v0, T_FINAL, DT, u_of=Feedback(plant, 0.05), hold=PERIOD)
    assert np.abs(res["u"]).max() > 1e-4            # the controller acts: a lost input would show
    np.testing.assert_allclose(res["q"], ref["q"], rtol=0, atol=KERNEL_TOL)
    np.testing.assert_allclose(res["v"], ref["v"], rtol=0, atol=KERNEL_TOL)
    # the held input at every sample before t_final (at t_final simulate records the value held over
    # the last period; the reference samples the controller there once more)
    np.testing.assert_allclose(res["u"][:-1], ref["u"][:-1], rtol=0, atol=KERNEL_TOL)
    work = np.stack([res["work_input"], res["work_friction"], res["work_external"]], axis=1)
    np.testing.assert_allclose(work, ref["W"], rtol=0, atol=KERNEL_TOL)
    # the energies the kernel wrote into the record, against the Python plant's on the reference
    E_ref = np.array([plant.energy(q, v) for q, v in zip(ref["q"], ref["v"])])
    np.testing.assert_allclose(res["energy"], E_ref, rtol=0, atol=KERNEL_TOL * max(1.0, np.abs(E_ref).max()))


def test_controller_rate_section_times_both_runs_on_the_kernel():
    """The bench section (lagrangian_zoo.bench.controller_rate) on a short horizon: both runs on the compiled
    kernel, the step counts of the horizon and the rate, figures that are rates."""
    section = controller_rate_section(("rotary_pendulum",), rate=250.0, t_final=0.1, repeats=1)
    r = section["mechanisms"]["rotary_pendulum"]
    assert r["path_passive"] == r["path_controlled"] == "compiled RK4 kernel", kernel.status()
    assert r["steps"] == round(0.1 / r["dt"]) and r["steps_per_sample"] == pytest.approx(1 / (250.0 * r["dt"]))
    assert r["passive_steps_per_s"] > 0 and r["controlled_steps_per_s"] > 0
    assert np.isfinite(r["overhead_percent"]) and r["meets_limit"] == (r["overhead_percent"] <= 20.0)


def test_hold_intervals_off_the_recording_grid(monkeypatch):
    """A 3.5 ms period on a 1 ms grid: the steps split at each sample (steps that start between
    grid samples are not recorded). The compiled segments against the Python RK4 loop (the
    reference of tests/test_kernel.py, LAGRANGIAN_ZOO_KERNEL=off) to KERNEL_TOL."""
    mech = lz.load("twip")
    _, plant, q0, v0 = scenario_setup(mech, mech.spec.scenario("passive", mech))

    def run():
        return simulate(plant, q0, v0, T_FINAL, inputs=ZeroOrderHold(Feedback(plant, 0.05), 0.0035), dt=DT)

    compiled = run()
    monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "off")
    python = run()
    assert compiled["path"] == "compiled RK4 kernel" and python["path"].startswith("Python RK4")
    assert len(compiled["t"]) == round(T_FINAL / DT) + 1
    for key in ("t", "q", "v", "u", "energy", "work_input", "work_friction", "work_external"):
        np.testing.assert_allclose(compiled[key], python[key], rtol=0, atol=KERNEL_TOL, err_msg=key)
