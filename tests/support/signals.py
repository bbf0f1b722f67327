"""Ctrl-C in tests that a shell may have started in the background.

A non-interactive shell starts a background job with SIGINT ignored, and Python then installs
no KeyboardInterrupt handler (``make test &`` ran the Ctrl-C tests deaf). A test that sends
SIGINT restores the terminal's behaviour first.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator


def default_sigint() -> None:
    """``preexec_fn`` of a child that must take SIGINT as a terminal's Ctrl-C."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@contextlib.contextmanager
def python_sigint() -> Iterator[None]:
    """Python's own KeyboardInterrupt handler in this process, for the block."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)
