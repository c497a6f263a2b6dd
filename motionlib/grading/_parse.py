"""``ast.parse`` for code that runs in the grader's threads.

CPython 3.11 keeps the AST constructor's recursion counter in state that all threads share, so
``ast.parse`` can fail with "SystemError: AST constructor recursion depth mismatch" when another
thread converts an AST at the same moment (our own parses, and also the traceback module, which
parses source lines to place its carets). The grader grades submissions in parallel threads:
every parse of ours goes through one lock, and the rare collision with a parse we do not control
is retried (it is a race, not a property of the source).
"""

from __future__ import annotations

import ast
import threading
import time

_LOCK = threading.Lock()
#: Tries of one parse that keeps colliding with another thread's AST conversion.
TRIES = 20


def parse(source: str) -> ast.Module:
    """``ast.parse(source)``, one thread at a time, retried after a cross-thread collision."""
    for attempt in range(TRIES):
        try:
            with _LOCK:
                return ast.parse(source)
        except SystemError:
            if attempt == TRIES - 1:
                raise
            time.sleep(0.001 * (attempt + 1))
    raise AssertionError("unreachable")
