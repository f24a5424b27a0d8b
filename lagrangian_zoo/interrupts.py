"""SIGTERM as an exception, so that an interrupted command cleans up as on Ctrl-C.

Python's default for SIGTERM ends the process at once: no ``finally`` block, no ``with`` exit, no
atexit handler runs, so a half-written temporary file or a started server would be left behind.
``sigterm_raises`` turns SIGTERM into ``Terminated`` (a BaseException, like KeyboardInterrupt, so
that ``except Exception`` does not swallow it) for the duration of a block; the CLI wraps every
subcommand in it and exits with 128 + 15.

A library may swallow the exception: trimesh (imported by yourdfpy) wraps its optional imports in
``except BaseException``, so a SIGTERM or Ctrl-C that lands during that import would be lost and the
command would run on and write its output. The block therefore also installs a SIGINT handler (when
Python's default one is in place) and records every signal it turns into an exception;
``raise_if_interrupted()`` raises it again. The block calls it on the way out and
``atomic.atomic_output`` before it commits a file, so an interrupted command never writes an output
and always exits with the signal's code.
"""
from __future__ import annotations

import signal
import threading
from contextlib import contextmanager

EXIT_SIGTERM = 128 + signal.SIGTERM


class Terminated(BaseException):
    """The process received SIGTERM."""


_received: list[int] = []   # signals turned into exceptions inside the block (process-wide, like signals)


def _exception(signum) -> BaseException:
    return KeyboardInterrupt() if signum == signal.SIGINT else Terminated(f"terminated by signal {signum}")


def _raise(signum, frame):
    _received.append(signum)
    raise _exception(signum)


def raise_if_interrupted() -> None:
    """Raise the exception of a signal received in a ``sigterm_raises`` block, even if some library
    swallowed it when it was first raised; nothing when no signal came."""
    if _received:
        raise _exception(_received[-1])


@contextmanager
def sigterm_raises():
    """Within the block, SIGTERM raises ``Terminated``; the previous handler is restored after.
    Outside the main thread (where Python cannot set handlers) the block runs unchanged."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _received.clear()
    previous = signal.signal(signal.SIGTERM, _raise)
    previous_int = signal.getsignal(signal.SIGINT)
    if previous_int is signal.default_int_handler:   # not when the caller ignores SIGINT
        signal.signal(signal.SIGINT, _raise)
    try:
        yield
        raise_if_interrupted()
    finally:
        signal.signal(signal.SIGTERM, previous)
        signal.signal(signal.SIGINT, previous_int)
        _received.clear()
