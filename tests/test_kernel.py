"""The compiled RK4 kernel (lagrangian_zoo.kernel) against the Python RK4 loop it replaces.

The independent reference is the Python path of the same integrator (LAGRANGIAN_ZOO_KERNEL=off):
a separate implementation of the step (numpy stages, Python friction law, pin.integrate) that the
rest of the suite checks against hand solutions and conservation laws. Both call the same compiled
ABA (the kernel links the wheel's libpinocchio_default), so they differ only in the order of the
RK4 sums; over 0.3 s that round-off stays below KERNEL_TOL.

Every test here runs with LAGRANGIAN_ZOO_KERNEL=require: if the kernel cannot be built on this
machine the tests fail with the build's reason; they never pass by silently using the Python path.
"""
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from _generic_models import free_flyer, skate_planar
from lagrangian_zoo import kernel
from lagrangian_zoo.batch import BatchZeroOrderHold, simulate_batch
from lagrangian_zoo.bench import Pair, comparable
from lagrangian_zoo.errors import DivergenceError, ZooError
from lagrangian_zoo.forces import ExternalForce
from lagrangian_zoo.inputs import PiecewiseConstant, ZeroOrderHold
from lagrangian_zoo.mechanism import list_mechanisms
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

ROOT = Path(__file__).resolve().parent.parent
# [rad, rad/s, m, J] round-off of two summation orders over 300 RK4 steps: measured <= 2e-12 on the
# zoo's URDFs (states of order 1); 1e-9 leaves room for faster mechanisms, and a wrong term (a
# missing friction term, a stage out of place) shows at 1e-4 or more.
KERNEL_TOL = 1e-9
FIELDS = ("q", "v", "u", "energy", "work_input", "work_friction", "work_external")


@pytest.fixture(autouse=True)
def require_kernel(monkeypatch):
    monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "require")


def python_path(monkeypatch, fn):
    monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "off")
    try:
        return fn()
    finally:
        monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "require")


def assert_close(a, b, tol=KERNEL_TOL):
    for key in FIELDS:
        assert a[key].shape == b[key].shape, key
        if a[key].size == 0:         # a mechanism without inputs (rail_vehicle): u is (n, 0)
            continue
        err = np.abs(a[key] - b[key]).max()
        assert err <= tol * max(1.0, np.abs(b[key]).max()), (key, err)
    assert np.array_equal(a["t"], b["t"])


def _schedule(nu):
    # a switch off the 1 ms grid (0.1234 s): the step is split there, in both paths
    return PiecewiseConstant([(0.0, 0.1234, np.full(nu, 0.05)), (0.1234, 0.3, np.full(nu, -0.03))], nu=nu)


URDF_PLANTS = [name for name in list_mechanisms() if comparable(lz.load(name))]


@pytest.mark.parametrize("name", URDF_PLANTS)
def test_kernel_equals_python_rk4_on_every_fixed_base_urdf(name, monkeypatch):
    """Every mechanism's URDF dynamics (damping from the URDF, its input map), a held schedule."""
    pair_plant = Pair(lz.load(name)).plant
    assert kernel.for_plant(pair_plant) is not None
    rng = np.random.default_rng(1)
    q0 = pin.neutral(pair_plant.model)
    v0 = rng.uniform(-0.3, 0.3, pair_plant.nv)
    run = lambda: simulate(pair_plant, q0, v0, 0.3, inputs=_schedule(pair_plant.nu), dt=1e-3)  # noqa: E731
    assert_close(run(), python_path(monkeypatch, run))


def test_kernel_with_regularised_coulomb_and_zero_order_hold(monkeypatch):
    """The tanh Coulomb law in both regimes (a joint near rest, one sliding) and a state feedback
    sampled every 10 ms (the kernel runs between samples)."""
    mech = lz.load("rotary_pendulum")
    model = mech.model.copy()
    model.friction[:] = [5e-3, 2e-3, 1e-3]          # [N m]; with v_eps 0.05 rad/s RK4 at 1 ms is stable
    plant = Plant(model, B=mech.input_matrix(), v_eps=0.05)
    assert plant._coulomb is not None and kernel.for_plant(plant) is not None
    q0, v0 = mech.to_model([0.1, -0.2, 3.0], [0.0, 1e-4, 2.0])

    def make():
        return ZeroOrderHold(lambda t, q, v: -0.05 * v[:2], 0.01)
    run = lambda: simulate(plant, q0, v0, 0.3, inputs=make(), dt=1e-3)  # noqa: E731
    assert_close(run(), python_path(monkeypatch, run))


@pytest.mark.parametrize("make", [free_flyer, skate_planar], ids=["free_flyer", "planar"])
def test_kernel_chart_jacobian_joints(make, monkeypatch):
    """Free-flyer (quaternion) and planar roots: the chart's dIntegrate solve in the kernel."""
    model = make()
    plant = Plant(model)
    assert kernel.for_plant(plant) is not None
    rng = np.random.default_rng(2)
    q0 = pin.neutral(model)
    v0 = rng.uniform(-1, 1, model.nv)
    run = lambda: simulate(plant, q0, v0, 0.3, dt=1e-3)  # noqa: E731
    a, b = run(), python_path(monkeypatch, run)
    assert_close(a, b)
    unit = a["q"][:, 3:7] if make is free_flyer else a["q"][:, 2:4]      # quaternion, or (cos, sin) of yaw
    assert np.abs(np.linalg.norm(unit, axis=1) - 1).max() <= 1e-12       # stays on the manifold (round-off)


def test_kernel_batch_equals_python_batch_with_groups_and_holds(monkeypatch):
    """Rows with their own masses (two ModelPool groups), their own damping, decimated recording,
    and a batched zero-order-hold controller: kernel batch = Python batch, and = simulate per row."""
    base = lz.load("rotary_pendulum")
    heavy = lz.load("rotary_pendulum", **{base.spec.parameters[0].name: base.spec.parameters[0].default * 1.5})
    plants = []
    for i in range(6):
        mech = heavy if i % 2 else base
        model = mech.model.copy()
        model.damping[:] = np.asarray(model.damping) * (1 + 0.2 * i)
        plants.append(Plant(model, B=mech.input_matrix()))
    rng = np.random.default_rng(3)
    states = [base.to_model(rng.uniform(-0.4, 0.4, 3), rng.uniform(-1, 1, 3)) for _ in plants]
    Q, V = np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def run():
        ctrl = BatchZeroOrderHold(lambda t, q, v: -0.03 * v[:, :2], 0.004)
        return simulate_batch(plants, Q, V, 0.3, inputs=ctrl, dt=1e-3, record_every=7, threads=2)
    a = run()
    b = python_path(monkeypatch, run)
    assert a.info["paths"].startswith("compiled RK4 kernel") and not b.info["paths"].startswith("compiled")
    assert "2 dynamics group(s)" in a.info["paths"]
    for field in ("q", "v", "u", "work", "energy", "q_final", "v_final"):
        x, y = getattr(a, field), getattr(b, field)
        assert np.abs(x - y).max() <= KERNEL_TOL * max(1.0, np.abs(y).max()), field
    single = simulate(plants[1], Q[1], V[1], 0.3, inputs=ZeroOrderHold(lambda t, q, v: -0.03 * v[:2], 0.004), dt=1e-3)
    assert np.abs(single["q"][-1] - a.q_final[1]).max() <= KERNEL_TOL


def test_kernel_divergence_reports_like_the_python_path(monkeypatch):
    """A step past the stability limit: the kernel hands the failing step back to the Python loop,
    so the error, its time and the partial trajectory are the Python path's."""
    mech = lz.load("rotary_pendulum")
    plant = mech.plant()
    q0, v0 = mech.to_model([0.0, 0.0, 3.0], [0.0, 0.0, 1.0])
    tau = np.array([50.0, 0.0])

    def run():
        with pytest.raises(DivergenceError) as info:
            simulate(plant, q0, v0, 5.0, inputs=tau, dt=0.05, check_stiffness=False)
        return info.value
    a, b = run(), python_path(monkeypatch, run)
    assert str(a) == str(b) and a.t == b.t and a.step == b.step
    assert np.abs(a.partial["q"] - b.partial["q"]).max() <= KERNEL_TOL * max(1, np.abs(b.partial["q"]).max())


def test_ineligible_plants_use_the_python_path():
    """A component without a compiled description (a force given as a Python function): refused by
    name, and the run says it took the Python path."""
    mech = lz.load("rotary_pendulum")
    push = mech.plant(elements=[ExternalForce(mech.model.frames[-1].name, lambda t, q, v: np.array([0.1, 0, 0]))])
    assert "ExternalForce" in kernel.eligible(push) and kernel.for_plant(push) is None
    q0, v0 = mech.to_model([0.1, 0.0, 0.2], [0.0, 0.0, 0.0])
    res = simulate(push, q0, v0, 0.05)
    assert np.isfinite(res["q"]).all() and res["path"].startswith("Python RK4")


def test_a_plant_run_by_the_kernel_still_pickles_and_copies():
    """Process and Dask sweeps send plants to workers: the kernel's handle must not ride along."""
    import copy
    import pickle
    mech = lz.load("rotary_pendulum")
    plant = mech.plant()
    q0, v0 = mech.to_model([0.1, 0.0, 0.2], [0.0, 0.0, 0.0])
    simulate(plant, q0, v0, 0.01)
    assert kernel.for_plant(plant) is not None
    for twin in (pickle.loads(pickle.dumps(plant)), copy.deepcopy(plant)):
        a, b = simulate(twin, q0, v0, 0.05), simulate(plant, q0, v0, 0.05)
        assert np.array_equal(a["q"], b["q"])


def test_the_model_check_rejects_a_different_model():
    """The guard that every kernel model passes: its ABA must equal the Python model's."""
    mech = lz.load("rotary_pendulum")
    km = kernel.Model(kernel.library(), mech.model)
    other = mech.model.copy()
    other.inertias[2] = pin.Inertia(other.inertias[2].mass * 1.01, other.inertias[2].lever, other.inertias[2].inertia)
    with pytest.raises(ZooError, match="kernel's copy of the model gives ABA"):
        km._check(other)


def _run_isolated(env, code):
    full = dict(os.environ, PYTHONPATH=str(ROOT), **env)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=full, timeout=300)


SNIPPET = ("import warnings, numpy as np, lagrangian_zoo as lz\n"
           "from lagrangian_zoo.simulate import simulate\n"
           "m = lz.load('rotary_pendulum'); q, v = m.to_model([0.1, 0, 0.2], [0, 0, 0])\n"
           "r = simulate(m.plant(), q, v, 0.05)\n"
           "print('ok', r['q'].shape)\n")


def test_without_a_compiler_auto_falls_back_and_require_fails(tmp_path):
    """A machine with no C++ compiler: 'auto' warns once and integrates in Python; 'require' fails
    with the reason; an unknown mode is refused by name."""
    env = {"CXX": str(tmp_path / "no-such-compiler"), "LAGRANGIAN_ZOO_CACHE": str(tmp_path / "cache"),
           "PATH": "/nonexistent"}
    auto = _run_isolated(dict(env, LAGRANGIAN_ZOO_KERNEL="auto"), SNIPPET)
    assert auto.returncode == 0 and "ok (51, 6)" in auto.stdout, auto.stderr
    assert "compiled RK4 kernel is unavailable" in auto.stderr and "no C++ compiler" in auto.stderr
    req = _run_isolated(dict(env, LAGRANGIAN_ZOO_KERNEL="require"), SNIPPET)
    assert req.returncode != 0 and "LAGRANGIAN_ZOO_KERNEL=require" in req.stderr
    bad = _run_isolated(dict(env, LAGRANGIAN_ZOO_KERNEL="fast"), SNIPPET)
    assert bad.returncode != 0 and "LAGRANGIAN_ZOO_KERNEL = 'fast' is not allowed" in bad.stderr
    assert not (tmp_path / "cache").exists() or not any((tmp_path / "cache").glob("*.so"))


def test_the_cache_key_follows_the_source(tmp_path, monkeypatch):
    """A changed kernel source (or pin version) is a new library name: a stale build is never loaded."""
    monkeypatch.setenv("LAGRANGIAN_ZOO_CACHE", str(tmp_path))
    first = kernel.library_path()
    src = tmp_path / "rk4_kernel.cpp"
    src.write_text(kernel.SOURCE.read_text() + "\n// changed\n")
    monkeypatch.setattr(kernel.cache, "SOURCE", src)   # the key is computed in kernel/cache.py
    assert kernel.library_path() != first and kernel.library_path().parent == tmp_path


# ------------------------------------------------------------------------------ the cache (issue 21, 22)
FAKE_CXX = """#!/bin/sh
# a stand-in compiler: '--version', else copy the real kernel to the -o path (after FAKE_SLEEP s)
if [ "$1" = "--version" ]; then echo "fake-c++ 1.0"; exit 0; fi
echo $$ > "$FAKE_DIR/driver.pid"
sleep "${FAKE_SLEEP:-0}" &
echo $! > "$FAKE_DIR/child.pid"
wait
out=""
while [ $# -gt 0 ]; do [ "$1" = "-o" ] && out="$2"; shift; done
cp "$REAL_KERNEL" "$out"
"""
SIM_CMD = ["-m", "lagrangian_zoo", "simulate", "rotary_pendulum", "--scenario", "passive", "--t-final", "0.1"]


@pytest.fixture
def fake_cache(tmp_path):
    """(cache folder, environment) of a fresh cache whose compiler is FAKE_CXX (copies the real
    kernel: a rebuild takes no CPU); the real kernel comes from the session's build."""
    real = kernel.build()
    cxx = tmp_path / "fake-c++"
    cxx.write_text(FAKE_CXX)
    cxx.chmod(0o755)
    cache = tmp_path / "cache"
    cache.mkdir()
    env = dict(os.environ, PYTHONPATH=str(ROOT), LAGRANGIAN_ZOO_CACHE=str(cache), CXX=str(cxx),
               REAL_KERNEL=str(real), FAKE_DIR=str(tmp_path), LAGRANGIAN_ZOO_KERNEL="require")
    return cache, env, real


def _cli(env, *args, cwd=None, timeout=300):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, cwd=cwd,
                          timeout=timeout)


def _place(cache, real, data: bytes | None = None, manifest=True) -> Path:
    """The real library (or ``data`` in its place) under its cache name, with the real manifest."""
    target = cache / real.name
    target.write_bytes(real.read_bytes() if data is None else data)
    if manifest:
        (cache / kernel.manifest_path(real).name).write_text(kernel.manifest_path(real).read_text())
    return target


def test_a_truncated_library_is_rebuilt_not_loaded(fake_cache, tmp_path):
    """Issue 21: the first 1000 bytes of the library under its name killed every run with SIGBUS
    (exit 135), and `kernel` said built True. Now its size and SHA-256 are checked before dlopen:
    status says damaged, a run rebuilds it (here the stand-in compiler) and runs; without a compiler,
    auto falls back with the reason and require refuses with it."""
    cache, env, real = fake_cache
    target = _place(cache, real, real.read_bytes()[:1000])
    status = _cli(env, "-m", "lagrangian_zoo", "kernel", "--json")
    assert '"built": false' in status.stdout and "1000 bytes" in status.stdout, status.stdout
    nocxx = dict(env, CXX=str(tmp_path / "none"), PATH="/nonexistent")
    auto = _cli(dict(nocxx, LAGRANGIAN_ZOO_KERNEL="auto"), *SIM_CMD, "-o", str(tmp_path / "a.npz"))
    assert auto.returncode == 0, auto.stderr
    assert "unavailable" in auto.stderr and "1000 bytes" in auto.stderr and "cannot be rebuilt" in auto.stderr
    req = _cli(nocxx, *SIM_CMD, "-o", str(tmp_path / "r.npz"))
    assert req.returncode == 2 and "1000 bytes" in req.stderr and "Traceback" not in req.stderr, req.stderr
    fixed = _cli(env, *SIM_CMD, "-o", str(tmp_path / "f.npz"))
    assert fixed.returncode == 0 and "rebuilding" in fixed.stderr, fixed.stderr
    assert target.read_bytes() == real.read_bytes() and kernel.verify(target) is None


def test_a_library_without_the_kernel_symbols_falls_back_or_is_refused(fake_cache, tmp_path):
    """libm under the kernel's name (with a manifest that matches it, so only the symbol check can
    catch it) gave an AttributeError traceback; now auto falls back and require refuses, naming it."""
    import ctypes.util
    import json
    cache, env, real = fake_cache
    libm = Path("/lib/x86_64-linux-gnu/libm.so.6")
    if not libm.is_file():
        libm = Path(ctypes.util.find_library("m") or "/nonexistent")
    target = _place(cache, real, libm.read_bytes(), manifest=False)
    kernel.manifest_path(target).write_text(json.dumps({"size": target.stat().st_size,
                                                        "sha256": kernel._sha256(target)}))
    auto = _cli(dict(env, LAGRANGIAN_ZOO_KERNEL="auto"), *SIM_CMD, "-o", str(tmp_path / "a.npz"))
    assert auto.returncode == 0 and "is not the RK4 kernel" in auto.stderr, auto.stderr
    assert "AttributeError" not in auto.stderr and "Traceback" not in auto.stderr
    req = _cli(env, *SIM_CMD, "-o", str(tmp_path / "r.npz"))
    assert req.returncode == 2 and "is not the RK4 kernel: it lacks lz_abi_version" in req.stderr, req.stderr


def test_a_built_kernel_is_used_without_a_compiler(fake_cache, tmp_path):
    """The cache key needed `c++ --version`: a built kernel was ignored once the compiler was gone.
    Now the key has no compiler in it (the manifest records it) and require runs from the cache."""
    cache, env, real = fake_cache
    _place(cache, real)
    nocxx = dict(env, CXX=str(tmp_path / "none"), PATH="/nonexistent")
    run = _cli(nocxx, *SIM_CMD, "-o", str(tmp_path / "r.npz"))
    assert run.returncode == 0 and "compiling" not in run.stderr, run.stderr
    assert not (tmp_path / "driver.pid").exists()       # the compiler was never called


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    return "\nState:\tZ" not in state


def test_a_killed_build_leaves_no_compiler_and_no_build_folder(fake_cache, tmp_path):
    """SIGTERM during a build left the compiler running and a tmp*/ folder in the cache: the
    compiler now runs in its own process group, killed as the build unwinds; a stale build folder of
    this key (and any older than a day) is removed by the next build."""
    import signal
    import time
    cache, env, real = fake_cache
    proc = subprocess.Popen([sys.executable, "-m", "lagrangian_zoo", "kernel", "build"],
                            env=dict(env, FAKE_SLEEP="300"), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    child = tmp_path / "child.pid"
    deadline = time.monotonic() + 60
    while not (child.exists() and child.read_text().strip()) and time.monotonic() < deadline:
        time.sleep(0.1)
    pids = [int((tmp_path / f).read_text()) for f in ("driver.pid", "child.pid")]
    assert all(_alive(p) for p in pids) and list(cache.glob("tmp*"))
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=30)
    # the group was signalled before the build returned; a loaded machine may take a moment to end
    # and reap them (0.5 s was once too short at load 15): poll up to 10 s, never longer
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(p) for p in pids), pids
    assert not list(cache.glob("tmp*")), list(cache.iterdir())
    # what a SIGKILL leaves: this key's folder, and another key's older than a day
    mine = cache / f"tmp_{real.stem}_left"
    old = cache / "tmpold123"
    for d in (mine, old):
        d.mkdir()
        (d / "part.o").write_text("x")
    os.utime(old, (time.time() - 2 * 86400,) * 2)
    recent = cache / "tmp_otherkey_building"
    recent.mkdir()
    done = _cli(env, "-m", "lagrangian_zoo", "kernel", "build")
    assert done.returncode == 0, done.stderr
    assert not mine.exists() and not old.exists() and recent.exists()


def test_the_build_is_announced_on_its_own_lines_and_kept_out_of_run_times(fake_cache, tmp_path):
    """Issue 22: a first-use build (here 3 s of the stand-in compiler) says what it does, on lines of
    its own, with its elapsed time; the run time simulate reports excludes it (0.1 s of rotary_pendulum
    takes ~0.1 s; with the build it would read > 3 s)."""
    import re
    cache, env, real = fake_cache
    run = _cli(dict(env, FAKE_SLEEP="3"), *SIM_CMD, "-o", str(tmp_path / "r.npz"))
    assert run.returncode == 0, run.stderr
    lines = run.stderr.splitlines()
    assert any(ln.startswith("lagrangian-zoo: compiling the RK4 kernel once") for ln in lines), lines
    built = [ln for ln in lines if ln.startswith("lagrangian-zoo: compiled the RK4 kernel in")]
    assert built and float(re.search(r"in ([\d.]+) s", built[0]).group(1)) >= 3.0
    wall = float(re.search(r"in ([\d.]+) s wall", run.stdout).group(1))
    assert wall < 2.5, run.stdout


def test_a_build_waits_on_its_own_key_and_names_the_holder(fake_cache, tmp_path):
    """Issue 22: one lock for every environment queued unrelated builds, silently. The lock is now
    per cache key; a process waiting on it says for whom (pid) and for how long."""
    import fcntl
    cache, env, real = fake_cache
    assert kernel._lock_path(real).name == f".{real.stem}.lock"
    other = real.with_name("lz_rk4_00000000_0000000000000000.so")
    assert kernel._lock_path(other) != kernel._lock_path(real)
    fd = os.open(cache / kernel._lock_path(real).name, os.O_CREAT | os.O_RDWR)
    fcntl.flock(fd, fcntl.LOCK_EX)
    os.write(fd, str(os.getpid()).encode())
    try:
        proc = subprocess.Popen([sys.executable, "-m", "lagrangian_zoo", "kernel", "build"], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        first = _line_within(proc, 120)   # said while we still hold the lock
        assert proc.poll() is None        # it waits for us
    finally:
        os.close(fd)                      # releases the lock
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 0, out
    assert f"waiting for process {os.getpid()}, which is building the RK4 kernel" in first, first
    assert re.search(rf"waited \d+\.\d s for process {os.getpid()}'s kernel build", out), out


def _line_within(proc, seconds):
    import select
    ready, _, _ = select.select([proc.stdout], [], [], seconds)
    return proc.stdout.readline() if ready else ""
