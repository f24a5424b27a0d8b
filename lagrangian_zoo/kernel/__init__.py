"""The compiled RK4 kernel: ``simulate`` and ``simulate_batch``'s fixed-step loop in C++.

The Python RK4 loop spends ~10 us of interpreter and numpy overhead per stage; Pinocchio's ABA on a
3-dof arm costs ~0.7 us. ``rk4_kernel.cpp`` runs the same Runge-Kutta-Munthe-Kaas step (the same
chart, friction law, work integrals and divergence test as ``simulate``) with Pinocchio's C++ ABA,
``integrate`` and ``dIntegrate``, and OpenMP over a batch's trajectories, so no Python runs per step.

Build. Compiled once per machine with the system C++ compiler against the headers the ``pin`` wheel
ships (its ``include/pinocchio``, Boost, and Eigen from ``cmeel-eigen``), linked to the wheel's
``libpinocchio_default`` (the same compiled ABA as the Python bindings, so the two paths agree to
round-off). The CMake config the wheel ships was tried first: its ``find_dependency(urdfdom_headers)``
fails (the wheel does not ship urdfdom_headers), and the kernel needs none of it, so the compiler is
called directly with the compile definitions of that config. The shared library is cached in
``$LAGRANGIAN_ZOO_CACHE`` (default ``$XDG_CACHE_HOME/lagrangian-zoo``, else ``~/.cache/lagrangian-zoo``),
keyed by the source, the pin version and prefix and the flags (not the compiler, so a built kernel is
found once the compiler is gone), with a JSON manifest beside it (size, SHA-256, compiler) that is
checked before every load; one lock per key. A build takes 1-2 min of CPU and says so on its own lines.

When it is used. ``LAGRANGIAN_ZOO_KERNEL``: ``auto`` (default: build on first need, then use; on any
failure, say why once and use the Python path), ``off`` (never), ``require`` (fail if unavailable).
A plant is eligible when it is a plain ``Plant`` (ABA + viscous + regularised Coulomb friction)
whose force elements, velocity constraints and prescribed motion all have a compiled description
(``elements.py``: JointSpring, SpringDamper, EndStop, Bushing, GroundContact, a mechanism's element
with ``kernel_item``, RollingWheel, PrescribedMotion), with inputs held over each step (schedules,
zero-order holds). ``eligible`` names what is missing otherwise, and that plant runs the Python
path. Before a model is used, its rebuilt C++ copy must give the Python model's ABA at random
states to 1e-12 relative (else the Python path is used, and the reason given).
"""
from __future__ import annotations

import contextlib
import ctypes
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import warnings
import weakref
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import ZooError
from .elements import describe, prescribed_table  # noqa: F401 - the kernel's plant descriptions

SOURCE = Path(__file__).with_name("rk4_kernel.cpp")
ABI_VERSION = 2
MODES = ("auto", "off", "require")

# pinocchio's joint kinds (JointModel.shortname()) -> the kernel's codes (enum Kind in rk4_kernel.cpp)
KIND_CODES = {name: i for i, name in enumerate((
    "JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned",
    "JointModelRUBX", "JointModelRUBY", "JointModelRUBZ", "JointModelRevoluteUnboundedUnaligned",
    "JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned",
    "JointModelFreeFlyer", "JointModelPlanar", "JointModelSpherical", "JointModelSphericalZYX",
    "JointModelTranslation"))}
AXIS_KINDS = {"JointModelRevoluteUnaligned", "JointModelRevoluteUnboundedUnaligned", "JointModelPrismaticUnaligned"}

# the compile definitions of the pin wheel's CMake config (pinocchio::pinocchio_headers, _default)
DEFINES = ("BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "NDEBUG")
FLAGS = ("-O3", "-std=c++17", "-fPIC", "-shared", "-fopenmp")
# trajectory-steps per kernel call (~2 s at the kernel's speed): simulate and the batch engine split
# longer runs, so that Ctrl-C, SIGTERM and progress reports are acted on between calls
CHUNK = 500_000
BUILD_TIMEOUT = 900  # [s] a loaded 2-core machine took 4 min; beyond this something is wrong

_lock = threading.Lock()
# plant -> (dynamic signature, kernel Model): kept outside the Plant so that a Plant still pickles and
# deep-copies (process and Dask sweeps send plants to workers); entries go with their plant
_models: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
_state: dict = {}   # process-wide: the loaded library, or the reason it is unavailable


_override: list = []   # modes pushed by ``using`` (innermost last)


@contextlib.contextmanager
def using(value: str):
    """Run a block with the kernel mode ``value`` (e.g. "off": time the Python path in one process)."""
    if value not in MODES:
        raise ZooError(f"kernel mode {value!r} is not allowed; use one of {', '.join(MODES)}")
    _override.append(value)
    try:
        yield
    finally:
        _override.pop()


def mode() -> str:
    if _override:
        return _override[-1]
    value = os.environ.get("LAGRANGIAN_ZOO_KERNEL", "auto").strip().lower() or "auto"
    if value not in MODES:
        raise ZooError(f"LAGRANGIAN_ZOO_KERNEL = {value!r} is not allowed; use one of {', '.join(MODES)}")
    return value


def cache_dir() -> Path:
    if os.environ.get("LAGRANGIAN_ZOO_CACHE"):
        return Path(os.environ["LAGRANGIAN_ZOO_CACHE"]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "lagrangian-zoo"


def pin_prefix() -> Path:
    """The install prefix of the pin wheel (its include/pinocchio and lib/libpinocchio_default)."""
    here = Path(pin.__file__).resolve()
    for parent in here.parents:
        if (parent / "include" / "pinocchio").is_dir():
            return parent
    raise ZooError(f"the pin installation at {here.parent} ships no C++ headers (include/pinocchio)")


def _eigen_include(prefix: Path) -> Path:
    for cand in (prefix / "include" / "eigen3", Path(sys.prefix) / "include" / "eigen3", Path("/usr/include/eigen3")):
        if (cand / "Eigen" / "Core").is_file():
            return cand
    raise ZooError("no Eigen headers found (pip install cmeel-eigen, or apt install libeigen3-dev)")


def compiler() -> str:
    cxx = os.environ.get("CXX") or shutil.which("c++") or shutil.which("g++") or shutil.which("clang++")
    if not cxx or not shutil.which(cxx):
        raise ZooError("no C++ compiler found (CXX, c++, g++ or clang++)")
    return cxx


def command(output: Path) -> list[str]:
    prefix = pin_prefix()
    lib = prefix / "lib"
    return ([compiler(), *FLAGS] + [f"-D{d}" for d in DEFINES]
            + ["-I", str(prefix / "include"), "-I", str(_eigen_include(prefix)), str(SOURCE), "-o", str(output),
               f"-L{lib}", "-lpinocchio_default", f"-Wl,-rpath,{lib}"])


def library_path() -> Path:
    """The cached library's path. Its key (source, pin version and prefix, flags, platform) needs no
    compiler, so a built kernel is found on a machine whose compiler is gone; the compiler that built
    it is recorded in the manifest beside it (``manifest_path``)."""
    prefix = str(pin_prefix())
    key = hashlib.sha256("\n".join([SOURCE.read_text(), pin.__version__, prefix, str(ABI_VERSION),
                                    " ".join(FLAGS + DEFINES), sys.platform]).encode()).hexdigest()[:16]
    # one name per pin installation (each virtual environment links its own libpinocchio_default)
    return cache_dir() / f"lz_rk4_{_short_hash(prefix)}_{key}.so"


def _short_hash(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def manifest_path(path: Path) -> Path:
    """The JSON beside a built library: its size, SHA-256, compiler and build time."""
    return path.with_suffix(".json")


def _lock_path(path: Path) -> Path:
    """One lock per cache key: builds of other keys (other environments, sources) never queue here."""
    return path.with_name(f".{path.stem}.lock")


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def verify(path: Path) -> str | None:
    """None when the library at ``path`` is the one its manifest describes (size and SHA-256), else
    why not. Checked before every load: ``dlopen`` of a truncated library dies of SIGBUS."""
    import json
    if not path.is_file():
        return f"no library at {path}"
    try:
        info = json.loads(manifest_path(path).read_text())
        size, digest = int(info["size"]), str(info["sha256"])
    except (OSError, ValueError, KeyError, TypeError):
        return f"the library {path.name} has no readable manifest {manifest_path(path).name}"
    actual = path.stat().st_size
    if actual != size:
        return f"the library {path.name} has {actual} bytes, its manifest says {size} (damaged)"
    if _sha256(path) != digest:
        return f"the library {path.name} does not match the SHA-256 of its manifest (damaged)"
    return None


def _compiler_version(cxx: str) -> str:
    try:
        out = subprocess.run([cxx, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ZooError(f"the C++ compiler {cxx} does not run: {exc}") from None
    return out.strip().splitlines()[0] if out.strip() else ""


def _announce(text: str) -> None:
    """A status line of its own on stderr (tqdm.write: never glued to a progress bar)."""
    try:
        from tqdm import tqdm
        tqdm.write(text, file=sys.stderr)
    except ImportError:
        print(text, file=sys.stderr, flush=True)
    sys.stderr.flush()


_spent = [0.0]   # [s] this process has spent building or waiting for a build (see ``stopwatch``)


class stopwatch:
    """Wall time of a block without the kernel's build or wait for another process's build:
    ``with kernel.stopwatch() as sw: ...; sw.seconds`` (reported run times never include a build)."""

    def __enter__(self):
        self._start, self._spent0 = time.perf_counter(), _spent[0]
        self.seconds = 0.0
        return self

    def __exit__(self, *exc):
        self.seconds = max(0.0, time.perf_counter() - self._start - (_spent[0] - self._spent0))
        return False


def build(force: bool = False, log=None) -> Path:
    """Compile the kernel into the cache (once; ``force`` rebuilds; a damaged library is rebuilt).
    Returns the library's path. ``log``: callable for status lines (the wait, the build, its time)."""
    path = library_path()
    if not force and verify(path) is None:
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    try:
        with _build_lock(path, log):
            return _build_locked(path, force, log)
    finally:
        _spent[0] += time.perf_counter() - start


@contextlib.contextmanager
def _build_lock(path: Path, log, poll: float = 0.5, every: float = 30.0):
    """Hold this cache key's lock; while another process holds it, say so (its pid, the time waited)."""
    import fcntl
    fd = os.open(_lock_path(path), os.O_CREAT | os.O_RDWR, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            _wait_for_lock(fd, path, log, poll, every)
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode(), 0)   # the holder, named to whoever waits
        yield
    finally:
        os.close(fd)


def _wait_for_lock(fd, path, log, poll, every):
    import fcntl
    say = log or (lambda s: None)
    holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
    start = time.perf_counter()
    say(f"lagrangian-zoo: waiting for process {holder}, which is building the RK4 kernel "
        f"{path.name} (lock {_lock_path(path)})")
    last = start
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            break
        except BlockingIOError:
            time.sleep(poll)
            if time.perf_counter() - last >= every:
                last = time.perf_counter()
                say(f"lagrangian-zoo: still waiting for process {holder}'s kernel build "
                    f"({last - start:.0f} s)")
    say(f"lagrangian-zoo: waited {time.perf_counter() - start:.1f} s for process {holder}'s kernel build")


def _clean_stale_builds(path: Path, max_age: float = 86400.0) -> None:
    """Remove the build folders a killed build left (we hold this key's lock, so this key's are stale;
    other keys' only when older than ``max_age`` s: they may be another process's build under way)."""
    now = time.time()
    for tmp in path.parent.glob("tmp*"):
        if not tmp.is_dir():
            continue
        mine = tmp.name.startswith(f"tmp_{path.stem}_")
        try:
            old = now - tmp.stat().st_mtime > max_age
        except OSError:
            continue
        if mine or old:
            shutil.rmtree(tmp, ignore_errors=True)


def _build_locked(path, force, log):
    if not force and verify(path) is None:
        return path                                # another process built it meanwhile
    _clean_stale_builds(path)
    damaged = verify(path) if path.exists() else None
    try:
        cxx = compiler()
    except ZooError as exc:
        raise ZooError(f"{damaged}, and it cannot be rebuilt: {exc}" if damaged else str(exc)) from None
    version = _compiler_version(cxx)
    if log is not None:
        why = f" ({damaged}; rebuilding)" if damaged else ""
        log(f"lagrangian-zoo: compiling the RK4 kernel once into {path.parent}{why} (1-2 min of CPU; "
            f"LAGRANGIAN_ZOO_KERNEL=off skips it)")
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix=f"tmp_{path.stem}_", dir=path.parent) as tmp:
        out = Path(tmp) / path.name
        _compile(command(out), log, start)
        manifest = _manifest(out, cxx, version, time.perf_counter() - start)
        os.replace(out, path)      # atomic: other processes see the whole library or none
    from ..atomic import write_text
    write_text(manifest_path(path), manifest)   # until it is there, readers wait on our lock
    if log is not None:
        log(f"lagrangian-zoo: compiled the RK4 kernel in {time.perf_counter() - start:.1f} s")
    # older builds for this pin installation (older sources, compilers); other environments' stay
    for stale in path.parent.glob(f"lz_rk4_{_short_hash(str(pin_prefix()))}_*"):
        if stale.suffix in (".so", ".json") and stale.stem != path.stem:
            stale.unlink(missing_ok=True)
    return path


def _manifest(lib: Path, cxx: str, version: str, seconds: float) -> str:
    import json
    return json.dumps({"size": lib.stat().st_size, "sha256": _sha256(lib), "compiler": cxx,
                       "compiler_version": version, "pin": pin.__version__, "abi": ABI_VERSION,
                       "build_seconds": round(seconds, 1),
                       "built": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}, indent=1)


def _compile(cmd: list[str], log, start: float, every: float = 30.0) -> None:
    """Run the compiler in its own process group; on any exit of ours (error, Ctrl-C, SIGTERM, the
    timeout) the whole group (driver, cc1plus, ld) is killed, so no compiler outlives the build."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_die_with_parent)
    try:
        stderr = _wait_compiler(proc, log, start, every)
    finally:
        if proc.poll() is None:   # interrupted or timed out: the driver and its children go
            _kill_group(proc)
    if proc.returncode != 0:
        tail = "\n".join(stderr.strip().splitlines()[-12:])
        raise ZooError(f"compiling the kernel failed (exit {proc.returncode}):\n{tail}")


def _wait_compiler(proc, log, start, every):
    chunks = []
    reader = threading.Thread(target=lambda: chunks.append(proc.stderr.read()), daemon=True)
    reader.start()
    while True:
        try:
            proc.wait(timeout=every)
            break
        except subprocess.TimeoutExpired:
            elapsed = time.perf_counter() - start
            if elapsed > BUILD_TIMEOUT:
                raise ZooError(f"compiling the kernel took more than {BUILD_TIMEOUT} s") from None
            if log is not None:
                log(f"lagrangian-zoo: still compiling the RK4 kernel ({elapsed:.0f} s)")
    reader.join(timeout=5)
    return "".join(chunks)


def _die_with_parent():
    """In the compiler's process (Linux): SIGKILL it if this Python process dies (even of SIGKILL)."""
    try:
        ctypes.CDLL(None).prctl(1, 9)    # PR_SET_PDEATHSIG, SIGKILL
    except (OSError, AttributeError):
        pass


def _kill_group(proc) -> None:
    import signal
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        pass


def _load(path: Path):
    lib = ctypes.CDLL(str(path))
    if lib.lz_abi_version() != ABI_VERSION:
        raise ZooError(f"the kernel at {path} has ABI {lib.lz_abi_version()}, expected {ABI_VERSION}")
    P, I, D = ctypes.c_void_p, ctypes.c_int, ctypes.c_double
    lib.lz_new.restype = P
    lib.lz_new.argtypes = [I] + [P] * 7 + [I, P, I]
    lib.lz_free.argtypes = [P]
    lib.lz_aba.argtypes = [P] * 5
    lib.lz_rk4.restype = I
    lib.lz_rk4.argtypes = ([P, I, I] + [P] * 4 + [I, P, I, P, I, P, I] + [P, I, P, I, I, P] + [I, P, P, I]
                           + [P] * 5 + [D, P, P, I])
    lib.lz_rhs.restype = I
    lib.lz_rhs.argtypes = [P, I, P, P, D, P, I, P, I, P, I, P, I, P, I, P, I, I, P, P, P, P, P, I]
    return lib


SYMBOLS = ("lz_abi_version", "lz_new", "lz_free", "lz_sizes", "lz_aba", "lz_rk4")


def _load_checked(path: Path):
    """``_load`` of a library that ``build`` verified, refused (ZooError) if it is not the kernel: a
    library that dlopen refuses or that lacks the kernel's entry points (another library under its name)."""
    reason = verify(path)
    if reason is not None:
        raise ZooError(reason)
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as exc:
        raise ZooError(f"the library {path} does not load: {exc}") from None
    missing = [name for name in SYMBOLS if not hasattr(lib, name)]
    if missing:
        raise ZooError(f"the library {path} is not the RK4 kernel: it lacks {', '.join(missing)} "
                       f"(`lagrangian-zoo kernel build --force` rebuilds it)")
    try:
        return _load(path)
    except AttributeError as exc:
        raise ZooError(f"the library {path} is not the RK4 kernel: {exc}") from None


def library():
    """The loaded kernel library, or None (mode off, or unavailable in auto: the reason is warned once)."""
    m = mode()
    if m == "off":
        return None
    with _lock:
        if "lib" not in _state and "error" not in _state:
            try:
                _state["lib"] = _load_checked(build(log=_announce))
            except (ZooError, OSError) as exc:
                _state["error"] = str(exc)
                if m == "auto":
                    warnings.warn(f"the compiled RK4 kernel is unavailable, using the Python path: {exc}",
                                  stacklevel=3)
    if "error" in _state and m == "require":
        raise ZooError(f"LAGRANGIAN_ZOO_KERNEL=require but the kernel is unavailable: {_state['error']}")
    return _state.get("lib")


def status() -> dict:
    """What ``lagrangian-zoo kernel`` reports: mode, cache path, built or not, last error."""
    out = {"mode": mode(), "cache": str(cache_dir())}
    try:
        path = library_path()
        damaged = verify(path) if path.exists() else None
        out.update(library=str(path), built=path.is_file() and damaged is None)
        if damaged:
            out["damaged"] = damaged + " (rebuilt on next use, or `lagrangian-zoo kernel build`)"
    except ZooError as exc:
        out.update(library=None, built=False, error=str(exc))
    if "error" in _state:
        out["error"] = _state["error"]
    return out


def _ptr(a):
    # the address as an int (ctypes passes it as void *): data_as() costs ~25 us a call, 18 calls per
    # kernel call, which a zero-order-hold segment of two steps felt
    return None if a is None else a.ctypes.data


class Model:
    """A C++ copy of a pin.Model inside the kernel, checked against the Python model's ABA."""

    CHECK_RTOL = 1e-12   # the same compiled ABA on the same numbers: round-off only

    def __init__(self, lib, model):
        self.lib = lib
        self.nq, self.nv = model.nq, model.nv
        n = model.njoints
        kinds = [j.shortname() for j in model.joints]
        bad = sorted({k for k in kinds[1:] if k not in KIND_CODES})
        if bad:
            raise ZooError(f"the kernel does not build joints of kind {', '.join(bad)}")
        parent = np.array(model.parents, dtype=np.int32)
        kind = np.array([0] + [KIND_CODES[k] for k in kinds[1:]], dtype=np.int32)
        axis = np.zeros((n, 3))
        place = np.zeros((n, 12))
        inertia = np.zeros((n, 10))
        for i in range(n):
            if kinds[i] in AXIS_KINDS:
                axis[i] = model.joints[i].extract().axis
            M = model.jointPlacements[i]
            place[i, :9], place[i, 9:] = M.rotation.ravel(), M.translation
            Y = model.inertias[i]
            C = Y.inertia
            inertia[i] = [Y.mass, *Y.lever, C[0, 0], C[0, 1], C[0, 2], C[1, 1], C[1, 2], C[2, 2]]
        gravity = np.array(model.gravity.linear, dtype=float)
        armature = np.array(model.armature, dtype=float)
        from ..joints import needs_chart_jacobian
        self.chart_jac = needs_chart_jacobian(model)
        err = ctypes.create_string_buffer(512)
        h = lib.lz_new(n, _ptr(parent), _ptr(kind), _ptr(axis), _ptr(place), _ptr(inertia), _ptr(gravity),
                       _ptr(armature), int(self.chart_jac), err, 512)
        if not h:
            raise ZooError(f"the kernel could not build the model: {err.value.decode()}")
        self.handle = ctypes.c_void_p(h)
        sizes = (ctypes.c_int * 3)()
        lib.lz_sizes(self.handle, sizes)
        if tuple(sizes) != (model.nq, model.nv, model.njoints):
            raise ZooError(f"the kernel's model has (nq, nv, njoints) = {tuple(sizes)}, Python's "
                           f"{(model.nq, model.nv, model.njoints)}")
        self._check(model)

    def _check(self, model):
        rng = np.random.default_rng(0)
        data = model.createData()
        checked = 0
        for _ in range(6):
            # a state near neutral (integrate keeps quaternions and (cos, sin) pairs on the manifold)
            q = pin.integrate(model, pin.neutral(model), rng.uniform(-1, 1, model.nv))
            v, tau = rng.normal(size=model.nv), rng.normal(size=model.nv)
            ref = pin.aba(model, data, q, v, tau)
            if not np.all(np.isfinite(ref)):      # a model singular there (a massless chain): no test
                continue
            a = np.empty(model.nv)
            self.lib.lz_aba(self.handle, _ptr(q), _ptr(v), _ptr(tau), _ptr(a))
            if not np.allclose(a, ref, rtol=self.CHECK_RTOL, atol=self.CHECK_RTOL * np.abs(ref).max()):
                raise ZooError(f"the kernel's copy of the model gives ABA {a.tolist()}, Python's {ref.tolist()}")
            checked += 1
            if checked == 3:
                return
        raise ZooError("the model's ABA is not finite at states near neutral; the kernel's copy cannot be checked")

    def __del__(self):
        try:
            self.lib.lz_free(self.handle)
        except Exception:       # interpreter shutdown: the library may be gone already
            pass

    def rk4(self, Q, V, W, tau_in, damping, coulomb, v_eps, hs, rec_idx, threads=1, energy=False,
            max_speed=1e6, out=None, desc=None, par=None, ts=None, pm=None):
        """Advance B rows (Q (B, nq), V (B, nv), W (B, 3), modified in place) by the steps ``hs``,
        inputs held (tau_in (1 or B, nv) [N m or N]); friction -damping v - coulomb tanh(v / v_eps)
        (damping, coulomb: (1 or B, nv), coulomb None for none; v_eps (1 or B,)). Records the state
        after rec_idx[j] steps, into ``out`` = (Qrec, Vrec, Wrec) when given (C-contiguous float64
        arrays of shapes (nrec, B, nq), (nrec, B, nv), (nrec, B, 3): a recorder's own buffers, so
        nothing is copied), else into new arrays. desc: the plant's components (``elements.describe``;
        None: none), par their doubles (1 or B, len) (default desc.par); ts (len(hs),) the steps' start
        times [s] (elements and prescribed motion depend on t); pm the prescribed motion's table
        (``elements.prescribed_table``). Returns (Qrec, Vrec, Wrec, Erec (or None), fail
        (B,): the step a row diverged at, before which it stopped, else -1)."""
        B = Q.shape[0]
        hs = np.ascontiguousarray(hs, dtype=float)
        rec_idx = np.ascontiguousarray(rec_idx, dtype=np.int32)
        nrec = rec_idx.size
        if out is None:
            out = (np.empty((nrec, B, self.nq)), np.empty((nrec, B, self.nv)), np.empty((nrec, B, 3)))
        Qrec, Vrec, Wrec = out
        for a, shape in zip(out, ((nrec, B, self.nq), (nrec, B, self.nv), (nrec, B, 3))):
            if a.shape != shape or not a.flags.c_contiguous or a.dtype != np.float64:
                raise ZooError(f"kernel output of shape {a.shape} must be C-contiguous float64 of shape {shape}")
        Erec = np.empty((nrec, B, 2)) if energy else None
        fail = np.empty(B, dtype=np.int32)
        arrs = [np.ascontiguousarray(a, dtype=float) for a in (tau_in, damping)]
        mu = None if coulomb is None else np.ascontiguousarray(coulomb, dtype=float)
        eps = np.ascontiguousarray(np.atleast_1d(v_eps), dtype=float)
        for a, name in ((Q, "Q"), (V, "V"), (W, "W")):
            if not (a.flags.c_contiguous and a.dtype == np.float64):
                raise ZooError(f"kernel state {name} must be a C-contiguous float64 array")
        ints, par, ts, pm = _components(desc, par, ts, pm, hs.size)
        err = ctypes.create_string_buffer(512)
        rc = self.lib.lz_rk4(self.handle, B, int(threads), _ptr(Q), _ptr(V), _ptr(W), _ptr(arrs[0]), arrs[0].shape[0],
                             _ptr(arrs[1]), arrs[1].shape[0], _ptr(mu), 0 if mu is None else mu.shape[0], _ptr(eps),
                             eps.shape[0], _ptr(ints), 0 if ints is None else ints.size, _ptr(par),
                             0 if par is None else par.shape[0], 0 if par is None else par.shape[1], _ptr(pm),
                             hs.size, _ptr(ts), _ptr(hs), nrec, _ptr(rec_idx), _ptr(Qrec), _ptr(Vrec), _ptr(Wrec),
                             _ptr(Erec), float(max_speed), _ptr(fail), err, 512)
        if rc < 0:
            raise ZooError(f"the kernel refused the plant's description: {err.value.decode()}")
        return Qrec, Vrec, Wrec, Erec, fail


    def rhs(self, Q, V, t, tau_in, damping, coulomb, v_eps, desc=None, par=None, pm=None, energy=False):
        """The right-hand side at B states (Q (B, nq), V (B, nv)) and time t [s]: (A (B, nv) the
        accelerations, P (B, 3) the powers (input, friction, external) [W], E (B, 2) (kinetic,
        potential + stored) [J] or None). Arguments as ``rk4``; pm: the prescribed (q_b, v_b, a_b) at t.
        A row where the right-hand side is undefined (a wheel lying flat) gets NaN accelerations."""
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=float)
        V = np.ascontiguousarray(np.atleast_2d(V), dtype=float)
        B = Q.shape[0]
        A, P = np.empty((B, self.nv)), np.empty((B, 3))
        E = np.empty((B, 2)) if energy else None
        tau = np.ascontiguousarray(np.atleast_2d(tau_in), dtype=float)
        b = np.ascontiguousarray(np.atleast_2d(damping), dtype=float)
        mu = None if coulomb is None else np.ascontiguousarray(np.atleast_2d(coulomb), dtype=float)
        eps = np.ascontiguousarray(np.atleast_1d(v_eps), dtype=float)
        if desc is not None and desc.prescribed:
            pm = np.ascontiguousarray(pm, dtype=float)[None]
        ints, par, _, pm = _components(desc, par, None, pm, 1)
        err = ctypes.create_string_buffer(512)
        rc = self.lib.lz_rhs(self.handle, B, _ptr(Q), _ptr(V), float(t), _ptr(tau), tau.shape[0], _ptr(b), b.shape[0],
                             _ptr(mu), 0 if mu is None else mu.shape[0], _ptr(eps), eps.shape[0], _ptr(ints),
                             0 if ints is None else ints.size, _ptr(par), 0 if par is None else par.shape[0],
                             0 if par is None else par.shape[1], _ptr(pm), _ptr(A), _ptr(P), _ptr(E), err, 512)
        if rc < 0:
            raise ZooError(f"the kernel refused the plant's description: {err.value.decode()}")
        return A, P, E


def _components(desc, par, ts, pm, nsteps):
    """The C arrays of a description (or Nones), checked for shape."""
    ts = None if ts is None else np.ascontiguousarray(ts, dtype=float)
    if ts is not None and ts.shape != (nsteps,):
        raise ZooError(f"kernel step times of shape {ts.shape}, expected ({nsteps},)")
    if desc is None:
        return None, None, ts, None
    par = np.ascontiguousarray(np.atleast_2d(desc.par if par is None else par), dtype=float)
    if par.shape[1] == 0:                 # constraints or prescribed motion without doubles: a valid pointer
        par = np.zeros((par.shape[0], 1))
    if desc.prescribed:
        if pm is None or pm.shape[0] != nsteps:
            raise ZooError("prescribed motion needs its table at every step (elements.prescribed_table)")
        pm = np.ascontiguousarray(pm, dtype=float)
    return np.ascontiguousarray(desc.ints, dtype=np.int32), par, ts, pm


def eligible(plant) -> str | None:
    """None when the kernel can integrate this plant, else why not (one line): a component without
    a compiled description (``elements.describe``), exact stick-slip friction, an unknown joint kind."""
    from ..plant import Plant
    from .elements import reason
    if type(plant) is not Plant:
        return f"a {type(plant).__name__}, not a plain Plant"
    why = reason(plant)
    if why is not None:
        return why
    if plant.coulomb != "regularised" and plant.exact_coulomb:
        return "exact stick-slip Coulomb friction"
    bad = sorted({j.shortname() for j in plant.model.joints[1:]} - set(KIND_CODES))
    if bad:
        return f"joints of kind {', '.join(bad)}"
    return None


def why_not(plant, inputs_hold: bool = True) -> str:
    """Why ``for_plant`` gives no kernel for this plant (one line, for the result's "path")."""
    if mode() == "off":
        return "LAGRANGIAN_ZOO_KERNEL=off"
    if not inputs_hold:
        return "inputs not held over each step"
    why = eligible(plant)
    if why is not None:
        return f"not eligible for the compiled kernel: {why}"
    if _state.get("error"):
        return f"the compiled kernel is unavailable: {_state['error']}"
    return "the compiled kernel's copy of the model failed its check"


def for_plant(plant, inputs_hold: bool = True):
    """The checked kernel model of a plant (cached on the plant), or None when the kernel is off,
    unavailable, or the plant or inputs are not eligible (the Python path is then used)."""
    if mode() == "off" or not inputs_hold or eligible(plant) is not None:
        return None
    from ..joints import dynamic_signature
    key = dynamic_signature(plant.model)     # a model edited in place gets a new copy
    cached = _models.get(plant)
    if cached is not None and cached[0] == key:
        return cached[1]
    lib = library()
    if lib is None:
        return None
    try:
        km = Model(lib, plant.model)
    except ZooError as exc:
        if mode() == "require":
            raise
        warnings.warn(f"compiled RK4 kernel not used for this plant: {exc}", stacklevel=3)
        km = None
    _models[plant] = (key, km)
    return km


def friction_arrays(plant):
    """(damping (nv,), coulomb (nv,) or None, v_eps) as the Plant's friction law uses them."""
    if not plant.friction:
        return np.zeros(plant.nv), None, plant.v_eps
    return plant._damping, plant._coulomb, plant.v_eps
