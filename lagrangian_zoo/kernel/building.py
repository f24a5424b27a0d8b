"""Building the kernel into the cache: once per key, under a per-key file lock (a waiting process says
whom it waits for), the compiler in its own process group (killed with us), the library moved into
place atomically, its manifest written last."""
from __future__ import annotations

import contextlib
import ctypes
import os
import shutil
import subprocess
import tempfile
import threading
import time
from pathlib import Path

import pinocchio as pin

from ..errors import ZooError
from .cache import (ABI_VERSION, _lock_path, _sha256, _short_hash, command, compiler, library_path, manifest_path,
                    pin_prefix, verify)

BUILD_TIMEOUT = 900  # [s] a loaded 2-core machine took 4 min; beyond this something is wrong


def _compiler_version(cxx: str) -> str:
    try:
        out = subprocess.run([cxx, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ZooError(f"the C++ compiler {cxx} does not run: {exc}") from None
    return out.strip().splitlines()[0] if out.strip() else ""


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
