"""``ast.parse`` for code that runs in the grader's threads.

CPython 3.11's parser is not safe to call from two threads at once: a deep expression parsed in
one thread while another parses can fail with "SystemError: AST constructor recursion depth
mismatch". The grader grades submissions in parallel threads, so every parse goes through one
lock (parsing takes microseconds; the lock costs nothing measurable).
"""

from __future__ import annotations

import ast
import threading

_LOCK = threading.Lock()


def parse(source: str) -> ast.Module:
    """``ast.parse(source)``, one thread at a time."""
    with _LOCK:
        return ast.parse(source)
