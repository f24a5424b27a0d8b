"""Property-based tests (hypothesis) across the public API and the CLI, for every registered mechanism.

Each outcome is either a result that passes the physical invariants (finite; energy balance
E(t) - E(0) = W(t); velocity constraints kept) or a ``ZooError`` whose one-line message names the
bad value or its name; never another exception, never NaN or inf in a success.

Profiles: ``ci`` (default) is derandomised (the same examples every run) and small, with the
example count per (property, mechanism) shrinking as mechanisms are added so that the whole file
stays within ~30 s; ``LAGRANGIAN_ZOO_HYPOTHESIS=long`` runs 400 random examples per case. Run with
``--hypothesis-show-statistics`` to see the counts.
"""
import inspect
import math
import os
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, note, settings
from hypothesis import strategies as st

import lagrangian_zoo as lz
from lagrangian_zoo.cli import main
from lagrangian_zoo.errors import DivergenceError, ZooError
from lagrangian_zoo.mechanisms import get
from lagrangian_zoo.simulate import simulate
from lagrangian_zoo.trajectory import Trajectory

MECHANISMS = lz.list_mechanisms()
# sympy (imported by the cross-check on first load) raises the recursion limit: not ours to reset
pytestmark = pytest.mark.filterwarnings("ignore:The recursion limit will not be reset")
PROFILE = os.environ.get("LAGRANGIAN_ZOO_HYPOTHESIS", "ci")
_common = dict(deadline=None, database=None, print_blob=True,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                      HealthCheck.filter_too_much, HealthCheck.data_too_large])
settings.register_profile("ci", derandomize=True, **_common)
settings.register_profile("long", **_common)
settings.load_profile(PROFILE)


def examples(ci_total: int) -> int:
    """Examples per mechanism: ``ci_total`` shared by the registered mechanisms (at least 4 each)."""
    return 400 if PROFILE == "long" else max(4, ci_total // len(MECHANISMS))


@lru_cache(maxsize=None)
def mechanism(name):
    return lz.load(name)


@lru_cache(maxsize=None)
def plant(name):
    return mechanism(name).plant()


# ------------------------------------------------------------------------------ strategies
BAD_NUMBERS = st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e308, -1e308, 5e-324, 1e-300, 1e300])
WEIRD = st.one_of(st.text(max_size=6), st.booleans(), st.none(), st.lists(st.floats(-1, 1), max_size=3),
                  st.just({"a": 1}), st.just(1j), st.just(object()))


def near(x):
    """A value inside a physical range: the default scaled by 0.5 to 2 (or a small number near 0)."""
    if x == 0:
        return st.floats(-1.0, 1.0)
    return st.floats(0.5, 2.0).map(lambda f: f * x)


def value_like(default):
    """Values of the kind of a scenario option's default, inside and outside its range, and of other kinds."""
    if isinstance(default, bool):
        return st.one_of(st.booleans(), WEIRD)
    if isinstance(default, (int, float)):
        return st.one_of(near(float(default)), BAD_NUMBERS, WEIRD)
    if isinstance(default, (tuple, list)) and all(isinstance(x, (int, float)) for x in default):
        n = len(default)
        same = st.tuples(*[near(float(x)) for x in default]).map(list) if n else st.just([])
        return st.one_of(same, st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=n + 2),
                         same.map(lambda v: v[:-1] if v else [math.nan]), WEIRD)
    if default is None:
        return st.one_of(st.none(), st.dictionaries(st.text(max_size=4), st.floats(), max_size=2), WEIRD)
    return WEIRD


# ------------------------------------------------------------------------------ invariants
def energy_scale(energy, works) -> float:
    """What the balance is measured against [J]: the largest energy change or work over the run."""
    e = np.asarray(energy)
    return float(max(np.abs(e - e[0]).max(), *(np.abs(w).max() for w in works), 1e-12))


def check_result(res, plant_=None, rtol=1e-6):
    """A success: every array finite, E(t) - E(0) = W(t) to ``rtol`` of the energy scale (rtol None:
    the caller checks the balance otherwise, see ``rk4_balance_converges``), and the velocity
    constraints held (|A v| stays at its start value, 0 up to round-off)."""
    for k in ("t", "q", "v", "u", "energy", "work_input", "work_friction", "work_external"):
        a = np.asarray(res[k] if isinstance(res, dict) else getattr(res, k))
        assert np.all(np.isfinite(a)), f"{k} has NaN/inf in a successful result"
    get_ = (lambda k: res[k]) if isinstance(res, dict) else (lambda k: getattr(res, k))
    works = [get_("work_input"), get_("work_friction"), get_("work_external")]
    balance = np.abs(get_("energy") - get_("energy")[0] - sum(works)).max()
    # floor: round-off and the drift of a passive run, ~1e-8 of the energy itself (walking_leg at rest:
    # 4e-9 J of 0.3 J, with no change to measure it against)
    floor = 1e-8 * (1.0 + np.abs(get_("energy")).max())
    if rtol is not None:
        assert balance <= rtol * energy_scale(get_("energy"), works) + floor, (balance,
                                                                               energy_scale(get_("energy"), works))
    if plant_ is not None and plant_.constraints:
        for q, v in zip(get_("q"), get_("v")):
            assert np.abs(plant_.constraint_matrix(q) @ v).max() < 1e-6


def check_error(exc, *names, kind=ZooError):
    """A refusal: a ``kind`` (a ZooError subclass) of one line that names at least one of ``names``:
    the inputs that were bad (their keys or values), never just any name."""
    assert isinstance(exc, kind), f"not a {kind.__name__}: {type(exc).__name__}: {exc}"
    msg = str(exc)
    assert "\n" not in msg.strip(), msg
    shown = [n for n in names if n is not None and str(n) in msg]
    assert shown, f"message names none of {names}: {msg}"


def rk4_balance_converges(run, dt, plant_):
    """RK4's energy balance E - E0 - W is its own truncation error: halving dt must shrink it by at
    least 8 (4th order gives 16..32; 8 leaves room for the pre-asymptotic stiff mechanisms), unless
    it is at round-off already (the floor of ``check_result``). A wrong stage weight (first order) or a
    work integral on other stages than the state's gives a ratio near 2 or none. Where a force law
    changes branch during the run (an end stop or contact engaging: a kink in the right-hand side,
    seen as a sign change of ``Plant.switching``) RK4 is first order across the kink: then the ratio
    must exceed 2 (measured 5.7 for twip_extender's payload hitting its stop). Returns the finer run."""
    def imbalance(res):
        get_ = (lambda k: res[k]) if isinstance(res, dict) else (lambda k: getattr(res, k))
        works = [get_("work_input"), get_("work_friction"), get_("work_external")]
        err = np.abs(get_("energy") - get_("energy")[0] - sum(works)).max()
        return err, 1e-8 * (1.0 + np.abs(get_("energy")).max())
    coarse, fine = run(dt), run(dt / 2)
    (e1, floor), (e2, _) = imbalance(coarse), imbalance(fine)
    get_ = (lambda k: fine[k]) if isinstance(fine, dict) else (lambda k: getattr(fine, k))
    sides = np.sign([plant_.switching(q, v) for q, v in zip(get_("q"), get_("v"))]).reshape(len(get_("q")), -1)
    kink = sides.size > 0 and bool(np.any(sides != sides[0]))
    need = 2 if kink else 8
    assert e2 <= floor or e2 <= e1 / need, (f"RK4 balance error {e1:.3g} at dt, {e2:.3g} at dt/2: converges "
                                            f"slower than {'1st order across a kink' if kink else '3rd order'}")
    return fine


def _reprs(value):
    out = [repr(value), str(value)]
    if isinstance(value, float):
        out += [f"{value:g}", repr(float(value))]
    return out


# ------------------------------------------------------------------------------ parameters
@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(40))
@given(data=st.data())
def test_parameter_overrides(name, data):
    spec = get(name)
    defaults = spec.resolve({})
    keys = [p.name for p in spec.parameters]
    chosen = data.draw(st.lists(st.sampled_from(keys + ["not_a_parameter"]), min_size=1, max_size=3, unique=True))
    overrides = {k: data.draw(st.one_of(near(defaults.get(k, 1.0)), BAD_NUMBERS, WEIRD), label=k) for k in chosen}
    try:
        mech = lz.load(name, **overrides)
    except ZooError as exc:
        # the message names one of the overridden parameters or its value (a relation between
        # parameters names the overridden one among the related ones), not just any parameter
        names = list(chosen) + [r for v in overrides.values() for r in _reprs(v)]
        check_error(exc, *names)
        return
    for k, v in overrides.items():
        assert mech.params[k] == float(v)
    import pinocchio as pin
    M = pin.crba(mech.model, mech.data, pin.neutral(mech.model))
    assert np.all(np.isfinite(M)) and np.linalg.eigvalsh((M + M.T) / 2).min() > 0


# ------------------------------------------------------------------------------ states
MUTATIONS = ("none", "nan_q", "inf_v", "short_q", "long_v", "off_manifold", "violate_constraint", "text", "huge_v")


@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(60))
@given(data=st.data())
def test_states(name, data):
    mech, pl = mechanism(name), plant(name)
    n = mech.coordinates.size
    # a mechanism may declare the region where its model holds (spec.extras["valid_states"]: half-widths
    # about its default scenario's state); otherwise +-3 (rad or m) and +-5 /s about zero
    valid = mech.spec.extras.get("valid_states")
    centre = (np.asarray(mech.spec.scenario(mech.spec.default_scenario, mech).p0, float) if valid
              else np.zeros(n))
    hp, hv = (valid["p"], valid["pd"]) if valid else (3.0, 5.0)
    p = centre + data.draw(st.lists(st.floats(-hp, hp), min_size=n, max_size=n), label="p")
    pd = data.draw(st.lists(st.floats(-hv, hv), min_size=n, max_size=n), label="pd")
    mutation = data.draw(st.sampled_from(MUTATIONS), label="mutation")
    q, v = mech.to_model(p, pd)
    if pl.constraints:
        v = pl.project_velocity(q, v)
    note(f"q={q.tolist()} v={v.tolist()}")
    q, v = q.astype(object), v.astype(object)
    if mutation == "nan_q":
        q[data.draw(st.integers(0, len(q) - 1))] = math.nan
    elif mutation == "inf_v":
        v[data.draw(st.integers(0, len(v) - 1))] = -math.inf
    elif mutation == "short_q":
        q = q[:-1]
    elif mutation == "long_v":
        v = np.append(v, 0.0)
    elif mutation == "off_manifold":
        q = q * data.draw(st.sampled_from([0.0, 0.5, 1.01, 3.0]))
    elif mutation == "violate_constraint":
        v = v + data.draw(st.lists(st.floats(-1, 1), min_size=len(v), max_size=len(v)).map(np.array))
    elif mutation == "text":
        q = list(q)
        q[0] = "zero"
    elif mutation == "huge_v":
        v = v * 1e7
    dt = mech.spec.scenario(mech.spec.default_scenario, mech).dt  # the step the mechanism is run at
    try:
        res = simulate(pl, q, v, 5 * dt, dt=dt)
    except DivergenceError as exc:  # allowed: a state so fast it leaves every step's accuracy
        assert mutation == "huge_v", exc
        check_error(exc, "diverged", kind=DivergenceError)
        return
    except ZooError as exc:
        assert mutation != "none", exc  # a valid state is simulated
        # each invalid state is refused naming what is wrong with it
        expected = {"nan_q": ["configuration q"], "short_q": ["configuration q"], "off_manifold": ["configuration q"],
                    "text": ["zero"], "inf_v": ["velocity v"], "long_v": ["velocity v"],
                    "violate_constraint": ["velocity constraints", "initial velocity"],
                    "huge_v": ["velocity v", "stability limit"]}[mutation]
        check_error(exc, *expected)
        return
    valid_anyway = {"none", "huge_v", "violate_constraint" if not pl.constraints else None,
                    "off_manifold" if mech.model.nq == mech.model.nv else None}
    assert mutation in valid_anyway, f"{mutation} was accepted"
    # five RK4 steps from an arbitrary state: the balance against the (small) energy change of so
    # short a run is RK4's local error (1e-4..1e-3 of it for the stiff compliant mechanisms, more
    # than the round-off floor at a fast spin), so no fixed bound: the balance must converge at
    # RK4's order (dt and dt/2 over the same time). An odd state the integrator accepts anyway
    # (huge rates, a violated constraint on a plant without constraints) is outside RK4's asymptotic
    # range: there only finite results and a balance within 1 % (no blow-up) are documented.
    if mutation == "none":
        check_result(res, pl, rtol=None)
        rk4_balance_converges(lambda h: simulate(pl, q, v, 5 * dt, dt=h), dt, pl)
    else:
        check_result(res, pl, rtol=1e-2)


@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(20))
@given(data=st.data())
def test_paper_coordinates(name, data):
    mech = mechanism(name)
    n = mech.coordinates.size
    p = data.draw(st.one_of(st.lists(st.floats(-3, 3), min_size=n, max_size=n),
                            st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=n + 1), WEIRD), label="p")
    try:
        q, v = mech.to_model(p)
    except ZooError as exc:
        check_error(exc, "paper coordinates", "entries", "numbers")
        return
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(v))
    back, _ = mech.from_model(q, v)
    assert back.shape == (n,) and np.all(np.isfinite(back))


# ------------------------------------------------------------------------------ scenario options
def _plain_like(value, default) -> bool:
    """value is of the kind the near() strategy draws for an option with this default (a finite
    number, or a list of them of the default's length), so that refusing it needs a reason."""
    if default is None or isinstance(default, bool) or isinstance(value, bool):
        return False
    if isinstance(default, (int, float)):
        return isinstance(value, (int, float)) and math.isfinite(value) and (
            default == 0 or 0.5 * abs(default) <= abs(value) <= 2 * abs(default))
    if isinstance(default, (tuple, list)):
        return (isinstance(value, (tuple, list)) and len(value) == len(default)
                and all(_plain_like(x, d) for x, d in zip(value, default)))
    return False


def _options(spec, scenario):
    factory = spec.scenarios[scenario]
    return {k: prm.default for k, prm in inspect.signature(factory).parameters.items()
            if k != "mech" and prm.default is not inspect.Parameter.empty}


@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(60))
@given(data=st.data())
def test_scenario_options(name, data):
    spec, mech = get(name), mechanism(name)
    scenario = data.draw(st.sampled_from(sorted(spec.scenarios)), label="scenario")
    known = _options(spec, scenario)
    keys = data.draw(st.lists(st.sampled_from(sorted(known) + ["no_such_option"]), max_size=3, unique=True),
                     label="keys")
    opts = {k: data.draw(value_like(known.get(k, 1.0)), label=k) for k in keys}
    integrator = data.draw(st.sampled_from(["rk4", "adaptive"]), label="integrator")
    try:
        traj = lz.run_scenario(mech, scenario, options=opts, t_final=0.02, integrator=integrator)
    except DivergenceError as exc:
        # documented only for an option outside the scenario's physical range (not drawn by near())
        odd = [k for k, v in opts.items() if not _plain_like(v, known.get(k))]
        assert odd, f"an in-range option diverged: {opts}: {exc}"
        check_error(exc, "diverged", kind=DivergenceError)
        return
    except ZooError as exc:
        odd = [k for k, v in opts.items() if not _plain_like(v, known.get(k))]
        check_error(exc, *odd, *[r for k in odd for r in _reprs(opts[k])])
        return
    check_result(traj, None, rtol=1e-3 if integrator == "rk4" else 1e-6)
    assert np.all(np.isfinite(traj.p)) and np.all(np.isfinite(traj.pd))


# ------------------------------------------------------------------------------ integrator settings
@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(60))
@given(t_final=st.one_of(st.floats(1e-3, 0.02), BAD_NUMBERS, WEIRD),
       dt=st.one_of(st.floats(1e-4, 1e-2), BAD_NUMBERS, WEIRD),
       integrator=st.one_of(st.sampled_from(["rk4", "adaptive"]), st.text(max_size=5)),
       rtol=st.one_of(st.just(1e-10), st.floats(1e-12, 1e-3), BAD_NUMBERS, WEIRD),
       max_step=st.one_of(st.just(math.inf), st.floats(1e-4, 1.0), BAD_NUMBERS, WEIRD))
def test_integrator_settings(name, t_final, dt, integrator, rtol, max_step):
    mech, pl = mechanism(name), plant(name)
    sc = mech.spec.scenario(mech.spec.default_scenario, mech)
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    if isinstance(t_final, (int, float)) and isinstance(dt, (int, float)) and not isinstance(dt, bool):
        assume(not (0 < dt < math.inf and 0 < t_final < math.inf) or t_final / dt < 2e3)  # keep examples quick
    def run(h):
        return simulate(pl, q0, v0, t_final, inputs=sc.inputs, dt=h, integrator=integrator, rtol=rtol,
                        max_step=max_step)
    bad = _bad_settings(t_final=t_final, dt=dt, integrator=integrator, rtol=rtol, max_step=max_step)
    try:
        res = run(dt)
    except DivergenceError as exc:
        # documented for an RK4 step near its stability limit or a loose adaptive tolerance
        assert integrator == "rk4" or rtol > 1e-8, exc
        check_error(exc, "diverged", kind=DivergenceError)
        return
    except ZooError as exc:
        # a bad setting is named; valid settings are refused only for dt > t_final and for RK4's
        # stability limit, and the message says which (t_final / dt stays below MAX_SAMPLES here)
        if not bad:
            bad = ["larger than t_final"] if dt > t_final else ["stability limit"] if integrator == "rk4" else []
        check_error(exc, *bad)
        return
    assert not bad, f"accepted {bad}"
    assert res["t"][-1] == pytest.approx(float(t_final), abs=1e-12)
    if integrator == "adaptive":
        # the balance follows the tolerance: 1e-6 at rtol <= 1e-8, and 1e2 rtol at a looser one
        check_result(res, pl, rtol=max(1e-6, 1e2 * rtol) if rtol > 1e-8 else 1e-6)
    else:                    # RK4: its balance error is its truncation error; it must converge at its order
        check_result(res, pl, rtol=None)
        rk4_balance_converges(run, dt, pl)


def _bad_settings(**settings_) -> list:
    """The names of the settings the strategies drew outside their valid ranges."""
    def number(x):
        return isinstance(x, (int, float)) and not isinstance(x, bool)
    ok = {"t_final": lambda x: number(x) and 0 < x < math.inf,
          "dt": lambda x: number(x) and 0 < x < math.inf,
          "integrator": lambda x: x in ("rk4", "adaptive"),
          "rtol": lambda x: number(x) and 1e-14 <= x < 1,       # simulate's documented range
          "max_step": lambda x: number(x) and 0 < x}
    return [k for k, v in settings_.items() if not ok[k](v)]


# ------------------------------------------------------------------------------ the CLI
KEY_TEXT = st.text(st.characters(codec="ascii", exclude_characters="\x00"), max_size=6)
VALUE_TEXT = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), KEY_TEXT,
                       st.sampled_from(["", "1e999", "nan", "-1", "0x10", "1,2", " 3 ", "1,,2", "=", "1e-3"]))


@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(40))
@given(data=st.data())
def test_cli_set_and_option_strings(name, data, tmp_path_factory, capsys):
    spec = get(name)
    sc = spec.default_scenario
    set_key = data.draw(st.one_of(st.sampled_from([p.name for p in spec.parameters]), KEY_TEXT), label="set key")
    opt_key = data.draw(st.one_of(st.sampled_from(sorted(_options(spec, sc)) or ["x"]), KEY_TEXT), label="option key")
    sep = data.draw(st.sampled_from(["=", ""]), label="separator")
    argv = ["simulate", name, "--scenario", sc, "--t-final", "0.01",
            f"--set={set_key}{sep}{data.draw(VALUE_TEXT, label='set value')}",
            f"--option={opt_key}={data.draw(VALUE_TEXT, label='option value')}"]
    out = tmp_path_factory.mktemp("cli") / "t.npz"
    capsys.readouterr()
    code = main(argv + ["-o", str(out)])
    _, err = capsys.readouterr()
    note(f"argv={argv} code={code} err={err}")
    assert "Traceback" not in err
    if code == 0:
        check_result(Trajectory.load(out))
        return
    assert code == 2 and not out.exists()
    assert len(err.strip().splitlines()) == 1 and err.startswith("lagrangian-zoo simulate: error: "), err


# ------------------------------------------------------------------------------ what the long profile found
def test_found_overflowing_parameters_name_the_value():
    """Found by the long profile: L3 = 1e308 overflows in Pinocchio (COM lever squared), r3 = 1e200 in
    xacro ('inf' in the URDF, which Pinocchio rejects on stderr); both now name the parameter."""
    from lagrangian_zoo.errors import ModelError
    with pytest.raises(ModelError, match=r"with L3 = 1e\+308: link 'pendulum': inertia has non-finite"):
        lz.load("rotary_pendulum", L3=1e308)
    with pytest.raises(ModelError, match=r"with r3 = 1e\+200: .*pendulum/inertial/inertia izz='inf' is not finite"):
        lz.load("rotary_pendulum", r3=1e200)


def test_found_control_characters_stay_on_one_line(capsys, tmp_path):
    """Found by the long profile: an option key with a carriage return split the error line."""
    code = main(["simulate", "rotary_pendulum", "--option=0\r0=0", "-o", str(tmp_path / "t.npz")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "0\\r0" in err


# ------------------------------------------------------------------------------ trajectory files
@lru_cache(maxsize=None)
def saved_trajectory(name, folder):
    mech = mechanism(name)
    return lz.run_scenario(mech, mech.spec.default_scenario, t_final=0.05).save(Path(folder) / f"{name}.npz")


FIELD_VALUES = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(np.array),
                         st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4).map(np.array),
                         st.text(max_size=8).map(np.array),
                         st.lists(st.text(max_size=3), max_size=3).map(lambda x: np.array(x, dtype=str)),
                         st.just(np.zeros((2, 2, 2))), st.just(np.array([], dtype=float)),
                         st.just(np.array(1e-3 + 1j)), st.just(np.ones((61, 6), dtype=complex)))


@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(30))
@given(data=st.data())
def test_corrupted_trajectory_files(name, data, tmp_path_factory):
    """A trajectory file truncated, with flipped bytes, or with a field replaced by anything: a
    TrajectoryFileError (or another ZooError from replay), or a trajectory and replay that work."""
    from lagrangian_zoo.replay import replay_html
    folder = tmp_path_factory.getbasetemp() / "corrupt"
    folder.mkdir(exist_ok=True)
    good = saved_trajectory(name, str(folder))
    raw = good.read_bytes()
    how = data.draw(st.sampled_from(["truncate", "flip", "field"]), label="how")
    path = folder / "bad.npz"
    if how == "truncate":
        path.write_bytes(raw[:data.draw(st.integers(0, len(raw) - 1), label="cut")])
    elif how == "flip":
        b = bytearray(raw)
        for i in data.draw(st.lists(st.integers(0, len(raw) - 1), min_size=1, max_size=4), label="positions"):
            b[i] ^= 0xFF
        path.write_bytes(bytes(b))
    else:
        with np.load(good, allow_pickle=False) as z:
            fields = {k: z[k] for k in z.files}
        key = data.draw(st.sampled_from(sorted(fields)), label="field")
        fields[key] = data.draw(FIELD_VALUES, label="value")
        np.savez(path, **fields)
    try:
        traj = Trajectory.load(path)
        page = replay_html(traj, fps=5)
    except ZooError as exc:
        check_error(exc, str(path), "trajectory", "field", "joints", "columns", "parameter", "unknown", "fps",
                    "configuration", "t = ", "replay")
        return
    assert "</html>" in page and np.all(np.isfinite(traj.t))


@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(30))
@given(data=st.data())
def test_cli_other_commands(name, data, tmp_path_factory, capsys):
    """urdf, linearize, list, check and replay with random --set, --at, --states, --fps strings."""
    spec = get(name)
    command = data.draw(st.sampled_from(["urdf", "linearize", "list", "check", "replay"]), label="command")
    value = data.draw(VALUE_TEXT, label="value")
    key = data.draw(st.one_of(st.sampled_from([p.name for p in spec.parameters]), KEY_TEXT), label="key")
    if command == "urdf":
        argv = ["urdf", name, f"--set={key}={value}"]
    elif command == "linearize":
        at = data.draw(st.one_of(st.sampled_from(sorted(spec.equilibria) or ["upright"]), KEY_TEXT), label="at")
        argv = ["linearize", name, f"--at={at}", f"--set={key}={value}", "--json"]
    elif command == "list":
        argv = ["list", data.draw(st.one_of(st.just(name), KEY_TEXT.filter(lambda s: not s.startswith("-"))))]
    elif command == "check":
        if spec.printed_terms is None:
            return
        argv = ["check", name, "--json", f"--states={data.draw(st.sampled_from(['0', '-1', '3', '1e9', 'x']))}",
                f"--seed={data.draw(st.sampled_from(['0', '-5', '7']))}"]
    else:
        folder = tmp_path_factory.mktemp("rp")
        npz = saved_trajectory(name, str(tmp_path_factory.getbasetemp()))
        argv = ["replay", str(npz), "-o", str(folder / "r.html"), f"--fps={value}"]
    capsys.readouterr()
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusal of a value of the wrong type: usage + one line
        code = exc.code
        assert code == 2
        return
    out, err = capsys.readouterr()
    note(f"argv={argv} code={code} err={err}")
    assert "Traceback" not in err
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and err.startswith(f"lagrangian-zoo {command}: error: "), err
    else:
        # exit 1 is documented only for `check` with an unexplained term (its JSON says so)
        if code == 1:
            import json
            assert command == "check" and json.loads(out)["totals"]["unexplained"] > 0, (code, out[:300])
        else:
            assert code == 0, code
        assert out or command == "replay"
        if command == "linearize":
            assert "nan" not in out.lower() and "inf" not in out.lower()


# ------------------------------------------------------------------------------ every verb's numbers (issue 21)
EXTREMES = st.sampled_from(["0", "-1", "-0.5", "1e300", "-1e300", "nan", "inf"])


def _first_coordinate(name):
    return get(name).coordinates.names[0]


def _verb_argv(name, verb, option, value, folder):
    """(argv, output file or None) of ``verb`` on ``name`` with ``option`` set to ``value``; every
    other option takes a cheap valid value (a 2 ms horizon, one random state, bracket depth 1)."""
    c = _first_coordinate(name)
    if verb == "simulate":
        args = {"--t-final": "0.002", "--dt": "0.001", option: value}
        out = folder / "s.npz"
        return ["simulate", name, *(f"{k}={v}" for k, v in args.items()), "-o", str(out)], out
    if verb == "sweep":
        rng = {"START": "0", "STOP": "0.01", "NUM": "2"}
        if option in rng:
            rng[option] = value
        args = {"--t-final": "0.002", "--dt": "0.001"}
        if option not in rng:
            args[option] = value
        if option == "--seed":
            args["--samples"] = "2"
        vary = f"p0.{c}={rng['START']}:{rng['STOP']}" + ("" if "--samples" in args else f":{rng['NUM']}")
        out = folder / "w.csv"
        return ["sweep", name, f"--vary={vary}", *(f"{k}={v}" for k, v in args.items()), "--no-progress",
                "-o", str(out)], out
    if verb == "controllability":
        args = {"--states": "0", "--depth": "1", option: value}
        return ["controllability", name, *(f"{k}={v}" for k, v in args.items()), "--json"], None
    if verb == "modes":
        args = {option: value}
        out = folder / "m.html"
        if option in ("--amplitude", "--animate"):
            args.setdefault("--animate", "1")
            return ["modes", name, *(f"{k}={v}" for k, v in args.items()), "-o", str(out), "--json"], out
        return ["modes", name, *(f"{k}={v}" for k, v in args.items()), "--json"], None
    if verb == "critical-speed":
        speeds = {"LO": "5", "HI": "10", "N": "2"}
        if option in speeds:
            speeds[option] = value
            return ["critical-speed", name, f"--speeds={speeds['LO']}:{speeds['HI']}:{speeds['N']}", "--json"], None
        return ["critical-speed", name, f"--conicity={value}", "--speeds=5:10:2", "--json"], None
    if verb == "ik":
        if option == "--foot-angle":
            return ["ik", name, "--target=0.05,0.05,0.3", f"--foot-angle={value}", "--json"], None
        return ["ik", name, f"--target={value},0.05,0.3", "--json"], None
    if verb == "replay":
        out = folder / "r.html"
        npz = saved_trajectory(name, str(folder.parent))
        return ["replay", str(npz), "-o", str(out), f"--fps={value}"], out
    raise AssertionError(verb)


VERB_OPTIONS = [("simulate", o) for o in ("--t-final", "--dt")] + \
    [("sweep", o) for o in ("--t-final", "--dt", "--samples", "--seed", "--settle-tol", "--threads", "--record-every",
                            "--chunk-size", "START", "STOP", "NUM")] + \
    [("controllability", o) for o in ("--states", "--depth", "--seed")] + \
    [("modes", o) for o in ("--step", "--amplitude", "--animate")] + \
    [("critical-speed", o) for o in ("--conicity", "LO", "HI", "N")] + \
    [("ik", o) for o in ("--target", "--foot-angle")] + [("replay", "--fps")]


def _finite_output(path):
    """What a success wrote holds no NaN or inf (a trajectory, a results table, a page's numbers)."""
    if path is None or not path.exists():
        return
    if path.suffix == ".npz":
        check_result(Trajectory.load(path))
    elif path.suffix == ".csv":
        import csv
        rows = list(csv.DictReader(path.open()))
        assert rows and all(math.isfinite(float(v)) for r in rows for k, v in r.items()
                            if k.startswith(("final_", "max_abs_")))


@pytest.mark.parametrize("name", MECHANISMS)
@settings(max_examples=examples(30))
@given(data=st.data())
def test_every_verb_numeric_option_at_its_extremes(name, data, tmp_path_factory, capsys):
    """Every numeric option of simulate, sweep, controllability, modes, critical-speed, ik and replay at
    0, negative, +-1e300, NaN, inf: a success (exit 0, finite output) or exit 2 with one line naming
    the command; never a traceback (argparse's own refusal of a non-integer is exit 2 too)."""
    verb, option = data.draw(st.sampled_from(VERB_OPTIONS), label="verb, option")
    value = data.draw(EXTREMES, label="value")
    folder = tmp_path_factory.mktemp("verb")
    argv, out = _verb_argv(name, verb, option, value, folder)
    capsys.readouterr()
    try:
        code = main(argv)
    except SystemExit as exc:
        assert exc.code == 2
        return
    _, err = capsys.readouterr()
    note(f"argv={argv} code={code} err={err}")
    assert "Traceback" not in err and "nan" not in err.split("error:")[0]
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and err.startswith(f"lagrangian-zoo {verb}: error: "), err
        assert out is None or not out.exists()
        return
    assert code == 0, err
    _finite_output(out)
