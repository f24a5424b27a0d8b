"""Run a mechanism's scenario and package the result as a Trajectory."""
from __future__ import annotations

import copy
from contextlib import contextmanager

from .errors import ZooError
from .mechanism import Mechanism, load
from .simulate import simulate
from .spec import Scenario
from .trajectory import Trajectory


def trajectory_from_result(mech: Mechanism, result: dict, scenario: str, integrator: str, dt: float) -> Trajectory:
    p, pd = mech.coordinates.from_trajectory(mech.model, result["q"], result["v"], result["t"])
    return Trajectory(
        t=result["t"], q=result["q"], v=result["v"], u=result["u"], tau=result["tau"],
        energy=result["energy"], work_input=result["work_input"], work_friction=result["work_friction"],
        work_external=result["work_external"],
        p=p, pd=pd, joint_names=mech.joint_names, coordinate_names=list(mech.coordinates.names),
        input_names=list(mech.spec.actuated), mechanism=mech.name, variant=mech.variant,
        scenario=scenario, integrator=integrator, dt=dt, params=dict(mech.params),
        diverged=result.get("diverged", ""))


def scenario_setup(mech: Mechanism, sc: Scenario):
    """(mechanism, plant, q0, v0) of a built scenario: its variant, the plant with the scenario's
    elements on top of the mechanism's and its plant options (Coulomb model, v_eps), the initial
    state. run_scenario and the batch sweeps both use it, so a scenario means the same on every path."""
    if sc.params:  # the scenario's own parameter values on top of the caller's overrides
        overrides = {**{k: mech.params[k] for k in mech._overrides}, **sc.params}
        mech = load(mech.spec, variant=sc.variant or mech.variant, **overrides)
    elif sc.variant and sc.variant != mech.variant:
        mech = mech.with_variant(sc.variant)
    # the scenario's elements on top of the mechanism's; its plant options (Coulomb model, v_eps)
    plant = mech.plant(friction=sc.friction, elements=sc.elements, **getattr(sc, "plant_options", {}),
                       **({"prescribed": sc.prescribed} if sc.prescribed is not None else {}))
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    return mech, plant, q0, v0


def run_scenario(mech: Mechanism | str, scenario: "str | Scenario | None" = None, t_final: float | None = None,
                 dt: float | None = None, integrator: str = "rk4", options: dict | None = None,
                 **sim_kwargs) -> Trajectory:
    """Simulate a scenario of a loaded mechanism (or a mechanism name).

    scenario: a name (default: the mechanism's default), with ``options`` for its factory (e.g.
    ``{"torque_limits": [0.1, 0.1]}``), or a ``Scenario`` built by the caller.
    t_final: duration [s] (default: the scenario's); dt: RK4 step and recording interval [s]
    (default: the scenario's); integrator: "rk4" or "adaptive"; sim_kwargs go to ``simulate``
    (e.g. ``keep_partial=True``: a diverged run returns the trajectory up to the last good sample,
    with ``traj.diverged`` saying why, instead of raising ``DivergenceError``).
    """
    if isinstance(mech, str):
        mech = load(mech)
    if isinstance(scenario, Scenario):
        sc = scenario
    else:
        name = scenario or mech.spec.default_scenario
        with _naming_options(name, options):
            return _run(mech, mech.spec.scenario(name, mech, **(options or {})), t_final, dt, integrator, sim_kwargs)
    return _run(mech, sc, t_final, dt, integrator, sim_kwargs)


@contextmanager
def _naming_options(scenario: str, options: dict | None):
    """A ZooError raised while a scenario built with ``options`` is made or run (a controller
    refusing a limit, a state of the wrong size) names the options, which its own message, from
    deep in the library, cannot."""
    try:
        yield
    except ZooError as exc:
        if not options or any(str(k) in str(exc) for k in options):
            raise
        shown = ", ".join(f"{k if str(k).isprintable() else repr(k)}={v!r}" for k, v in options.items())
        named = copy.copy(exc)  # same class and details (a DivergenceError keeps its partial result)
        named.args = (f"scenario {scenario} with {shown}: {exc}",)
        raise named from None


def _run(mech, sc, t_final, dt, integrator, sim_kwargs):
    mech, plant, q0, v0 = scenario_setup(mech, sc)
    dt = sc.dt if dt is None else dt
    t_final = sc.t_final if t_final is None else t_final
    result = simulate(plant, q0, v0, t_final, inputs=sc.inputs, dt=dt, integrator=integrator, **sim_kwargs)
    return trajectory_from_result(mech, result, sc.name, integrator, dt)
