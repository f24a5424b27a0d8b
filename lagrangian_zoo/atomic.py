"""Atomic output files: a file appears whole under its name, or not at all.

Every file the library writes (URDF, .npz, HTML, PNG, CSV, JSON, model cards) goes through
``atomic_output``: the content is written to a temporary file in the target's own folder (same file
system, so the rename is atomic), flushed and fsync'ed, then ``os.replace``'d onto the target. A
failure (full disk, an exception in the caller's code) or an interrupt (SIGINT, and SIGTERM once the
CLI turns it into an exception) removes the temporary file and leaves any previous file untouched.
Only SIGKILL or a power loss can leave a temporary behind; it is named ``.<name>.<random>.tmp`` and
removed by the next write of ``<name>`` in that folder once it is older than a day (younger ones may
be another process's write under way; ``find DIR -name '.*.tmp' -mmin +1 -delete`` removes them by hand).

A target that exists and is not a regular file (``/dev/full``, a FIFO, ``/dev/stdout``) cannot be
replaced by a rename: it is written in place, as before.
"""
from __future__ import annotations

import os
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path

from .interrupts import raise_if_interrupted

TMP_SUFFIX = ".tmp"


def _umask() -> int:
    """The process's umask, read without changing it where Linux tells it (/proc); elsewhere set
    and restored at once."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _fsync_dir(folder: Path) -> None:
    """Make the rename itself durable (best effort: some file systems refuse directory fsync)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextmanager
def atomic_output(path, mode: str = "wb", encoding: str | None = None):
    """Open a temporary file beside ``path`` for writing; on a clean exit it replaces ``path``.

    >>> with atomic_output("out/run.json", "w", encoding="utf-8") as f:
    ...     f.write(text)
    """
    path = Path(path)
    if path.is_symlink():  # replace the file the link points to, not the link
        path = Path(os.path.realpath(path))
    if path.exists() and not stat.S_ISREG(path.stat().st_mode):
        with _naming(path), open(path, mode, encoding=encoding) as f:  # a device or pipe: no rename possible
            yield f
        return
    folder = path.parent if str(path.parent) else Path(".")
    remove_stale_temporaries(folder, path.name)
    with _naming(path):
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TMP_SUFFIX, dir=folder)
    with _naming(path):
        yield from _write_replace(path, folder, fd, tmp, mode, encoding)


@contextmanager
def _naming(path: Path):
    """An OSError without a file name (ENOSPC from write or fsync) gets ``path`` as its file name, so
    the one-line error says which file could not be written."""
    try:
        yield
    except OSError as exc:
        if exc.filename is None:
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None
        raise


STALE_AGE = 86400.0  # [s] a temporary this old is no write under way: what a SIGKILL or power loss left


def remove_stale_temporaries(folder: Path, name: str, max_age: float = STALE_AGE) -> list[Path]:
    """Remove ``.<name>.<random>.tmp`` files in ``folder`` older than ``max_age`` seconds (left by a
    SIGKILL during an earlier write of ``name``); younger ones may be another process's write."""
    import time
    removed = []
    now = time.time()
    for p in Path(folder).glob(f".{name}.*{TMP_SUFFIX}"):
        try:
            if p.is_file() and now - p.stat().st_mtime > max_age:
                p.unlink()
                removed.append(p)
        except OSError:
            pass
    return removed


def _write_replace(path, folder, fd, tmp, mode, encoding):
    try:
        # mkstemp makes the file 0600; give it what a plain open() would (or the old file's mode)
        perms = stat.S_IMODE(path.stat().st_mode) if path.exists() else 0o666 & ~_umask()
        os.chmod(tmp, perms)
        with os.fdopen(fd, mode, encoding=encoding) as f:
            fd = None
            yield f
            f.flush()
            os.fsync(f.fileno())
        raise_if_interrupted()   # a signal some library swallowed during the write: no file
        os.replace(tmp, path)
    except BaseException:  # KeyboardInterrupt and the CLI's SIGTERM exception too
        if fd is not None:
            os.close(fd)
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    _fsync_dir(folder)


def write_text(path, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically; returns the path."""
    with atomic_output(path, "w", encoding=encoding) as f:
        f.write(text)
    return Path(path)


def write_bytes(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    with atomic_output(path, "wb") as f:
        f.write(data)
    return Path(path)


def stray_temporaries(folder) -> list[Path]:
    """Temporary files of ``atomic_output`` left in ``folder`` (recursively): only a SIGKILL or a
    power loss during a write leaves one."""
    return sorted(p for p in Path(folder).rglob(f".*{TMP_SUFFIX}") if p.is_file())
