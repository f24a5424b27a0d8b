"""SIGTERM as an exception, so that an interrupted command cleans up as on Ctrl-C.

Python's default for SIGTERM ends the process at once: no ``finally`` block, no ``with`` exit, no
atexit handler runs, so a half-written temporary file or a started server would be left behind.
``sigterm_raises`` turns SIGTERM into ``Terminated`` (a BaseException, like KeyboardInterrupt, so
that ``except Exception`` does not swallow it) for the duration of a block; the CLI wraps every
subcommand in it and exits with 128 + 15.
"""
from __future__ import annotations

import signal
import threading
from contextlib import contextmanager

EXIT_SIGTERM = 128 + signal.SIGTERM


class Terminated(BaseException):
    """The process received SIGTERM."""


def _raise(signum, frame):
    raise Terminated(f"terminated by signal {signum}")


@contextmanager
def sigterm_raises():
    """Within the block, SIGTERM raises ``Terminated``; the previous handler is restored after.
    Outside the main thread (where Python cannot set handlers) the block runs unchanged."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
