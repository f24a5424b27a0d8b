"""Run a mechanism's scenario and package the result as a Trajectory."""
from __future__ import annotations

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
        scenario=scenario, integrator=integrator, dt=dt, params=dict(mech.params))


def run_scenario(mech: Mechanism | str, scenario: "str | Scenario | None" = None, t_final: float | None = None,
                 dt: float | None = None, integrator: str = "rk4", options: dict | None = None,
                 **sim_kwargs) -> Trajectory:
    """Simulate a scenario of a loaded mechanism (or a mechanism name).

    scenario: a name (default: the mechanism's default), with ``options`` for its factory (e.g.
    ``{"torque_limits": [0.1, 0.1]}``), or a ``Scenario`` built by the caller.
    t_final: duration [s] (default: the scenario's); dt: RK4 step and recording interval [s]
    (default: the scenario's); integrator: "rk4" or "adaptive"; sim_kwargs go to ``simulate``.
    """
    if isinstance(mech, str):
        mech = load(mech)
    if isinstance(scenario, Scenario):
        sc = scenario
    else:
        sc = mech.spec.scenario(scenario or mech.spec.default_scenario, mech, **(options or {}))
    if sc.variant and sc.variant != mech.variant:
        mech = mech.with_variant(sc.variant)
    if sc.params:  # the scenario's own parameter values (e.g. zero gravity) on top of the user's
        mech = load(mech.spec, variant=mech.variant,
                    **{**{k: mech.params[k] for k in mech._overrides}, **sc.params})
    dt = sc.dt if dt is None else dt
    t_final = sc.t_final if t_final is None else t_final
    # the scenario's elements on top of the mechanism's; its plant options (Coulomb model, v_eps)
    plant = mech.plant(friction=sc.friction, elements=sc.elements, **getattr(sc, "plant_options", {}),
                       **({"prescribed": sc.prescribed} if sc.prescribed is not None else {}))
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    result = simulate(plant, q0, v0, t_final, inputs=sc.inputs, dt=dt, integrator=integrator, **sim_kwargs)
    return trajectory_from_result(mech, result, sc.name, integrator, dt)
