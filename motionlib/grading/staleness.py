"""Is a released ``exercises/`` folder what ``motionlib release`` writes, up to rounding?

The released check files carry expected values that the reference answers compute. Two
processors (or two builds of numpy and libm) may round the same computation differently in the
last bit, so comparing the files byte for byte would call a correct folder stale on another
machine. :func:`differences` compares them as data instead: notebooks, statements, hints,
names, tolerances and every non-float value exactly; floating-point numbers (plain or inside
arrays) within a relative tolerance far below any check's tolerance and far above rounding:

.. math:: |a - b| \\le r \\max(|a|, |b|) + a_0, \\qquad r = 10^{-12},\\ a_0 = 10^{-14}.

A one-ulp change of a value near 1 is about :math:`2.2 \\times 10^{-16}` and passes; a
changed expected value (:math:`10^{-9}` relative or more) does not.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import values

#: Relative and absolute tolerance between a committed float and the one release computes.
RTOL = 1e-12
ATOL = 1e-14
#: Float differences up to this relative size look like another machine's arithmetic (as opposed
#: to a changed reference), and the message says so.
ROUNDING_LIKE = 1e-6


@dataclass(frozen=True)
class Difference:
    """One place where a committed released file differs from what release writes."""

    path: str  # relative to the exercises folder, e.g. "checks/03_quaternions.json"
    where: str  # e.g. "exercises[2].checks[0].cases[1].expected[3]"; "" for the whole file
    committed: str
    released: str
    #: relative difference when both sides are floats, else None
    relative: float | None = None

    @property
    def rounding_like(self) -> bool:
        return self.relative is not None and self.relative <= ROUNDING_LIKE

    def __str__(self) -> str:
        where = f" at {self.where}" if self.where else ""
        size = f" (relative difference {self.relative:.1e})" if self.relative is not None else ""
        return (
            f"exercises/{self.path}{where}: committed {self.committed}, "
            f"release writes {self.released}{size}"
        )


def _close(a: float, b: float) -> bool:
    if np.isnan(a) or np.isnan(b):
        return bool(np.isnan(a) and np.isnan(b))
    if np.isinf(a) or np.isinf(b):
        return a == b
    return abs(a - b) <= RTOL * max(abs(a), abs(b)) + ATOL


def _relative(a: float, b: float) -> float:
    scale = max(abs(a), abs(b))
    return float(abs(a - b) / scale) if scale > 0 else float(abs(a - b))


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _compare(committed: Any, released: Any, path: str, where: str) -> list[Difference]:
    if isinstance(committed, dict) and set(committed) == {"$npy"}:
        committed = values.decode(committed)
    if isinstance(released, dict) and set(released) == {"$npy"}:
        released = values.decode(released)
    if isinstance(committed, np.ndarray) or isinstance(released, np.ndarray):
        return _compare_arrays(committed, released, path, where)
    if type(committed) is float and type(released) is float:
        if _close(committed, released):
            return []
        return [
            Difference(path, where, repr(committed), repr(released), _relative(committed, released))
        ]
    if type(committed) is not type(released):
        return [Difference(path, where, _short(committed), _short(released))]
    if isinstance(committed, dict):
        if sorted(committed) != sorted(released):
            return [
                Difference(path, where, f"keys {sorted(committed)}", f"keys {sorted(released)}")
            ]
        found = []
        for key in sorted(committed):
            found += _compare(committed[key], released[key], path, f"{where}.{key}".lstrip("."))
        return found
    if isinstance(committed, list):
        if len(committed) != len(released):
            return [Difference(path, where, f"{len(committed)} items", f"{len(released)} items")]
        found = []
        for i, (a, b) in enumerate(zip(committed, released, strict=True)):
            found += _compare(a, b, path, f"{where}[{i}]")
        return found
    if committed != released:
        return [Difference(path, where, _short(committed), _short(released))]
    return []


def _compare_arrays(committed: Any, released: Any, path: str, where: str) -> list[Difference]:
    if not (isinstance(committed, np.ndarray) and isinstance(released, np.ndarray)):
        return [Difference(path, where, _short(committed), _short(released))]
    if committed.dtype != released.dtype or committed.shape != released.shape:
        return [
            Difference(
                path,
                where,
                f"array {committed.dtype} {committed.shape}",
                f"array {released.dtype} {released.shape}",
            )
        ]
    if committed.dtype.kind not in "fc":
        if np.array_equal(committed, released):
            return []
        index = tuple(int(i) for i in np.argwhere(committed != released)[0])
        return [
            Difference(
                path, f"{where}{list(index)}", _short(committed[index]), _short(released[index])
            )
        ]
    a = committed.astype(complex).ravel()
    b = released.astype(complex).ravel()
    found = []
    for part in (np.real, np.imag):
        x, y = part(a), part(b)
        scale = np.maximum(np.abs(x), np.abs(y))
        with np.errstate(invalid="ignore"):
            bad = ~((np.abs(x - y) <= RTOL * scale + ATOL) | (np.isnan(x) & np.isnan(y)) | (x == y))
        if bad.any():
            i = int(np.argmax(bad))
            index = [int(k) for k in np.unravel_index(i, committed.shape)]
            found.append(
                Difference(
                    path,
                    f"{where}{index}",
                    repr(float(x[i])),
                    repr(float(y[i])),
                    _relative(float(x[i]), float(y[i])),
                )
            )
    return found


def committed_files(folder: str | Path) -> dict[str, str]:
    """The released files in ``folder`` (notebooks and ``checks/*.json``) by relative path."""
    folder = Path(folder)
    return {
        p.relative_to(folder).as_posix(): p.read_text(encoding="utf-8")
        for p in [*folder.glob("*.ipynb"), *folder.glob("checks/*.json")]
    }


def differences(committed: dict[str, str], released: dict[str, str]) -> list[Difference]:
    """Where the committed released files differ from what release writes, up to rounding.

    Parameters
    ----------
    committed, released : dict of str to str
        File texts by path relative to the exercises folder (``NN_topic.ipynb``,
        ``checks/NN_topic.json``): what is committed, and what
        :func:`motionlib.grading.release.release_files` returns.

    Returns
    -------
    list of Difference
        Empty when the folder is in sync. JSON check files are compared as data, floats within
        ``RTOL``/``ATOL``; every other file (and every non-float value) exactly.
    """
    found = []
    for path in sorted(set(committed) | set(released)):
        if path not in released:
            found.append(Difference(path, "", "a file", "no such file (stale)"))
        elif path not in committed:
            found.append(Difference(path, "", "no such file", "a file"))
        elif path.endswith(".json"):
            found += _compare(json.loads(committed[path]), json.loads(released[path]), path, "")
        elif committed[path] != released[path]:
            line = next(
                (
                    i
                    for i, (a, b) in enumerate(
                        zip(
                            committed[path].splitlines(), released[path].splitlines(), strict=False
                        ),
                        1,
                    )
                    if a != b
                ),
                None,
            )
            where = f"line {line}" if line else "the end of the file"
            found.append(Difference(path, where, "other text", "this text"))
    return found


def explain(found: list[Difference]) -> str:
    """A message for a developer: stale files to release, or another machine's rounding."""
    if not found:
        return "exercises/ is in sync with solutions/."
    listed = "\n".join(f"  {d}" for d in found[:10])
    more = f"\n  ... and {len(found) - 10} more" if len(found) > 10 else ""
    if all(d.rounding_like for d in found):
        return (
            "exercises/ differs from what `motionlib release` computes on this machine only in "
            "the last digits of expected values:\n"
            f"{listed}{more}\n"
            "If you did not change solutions/, this comes from this machine's floating-point "
            "arithmetic (processor, numpy or libm), not from a stale file: do not run "
            "`motionlib release` to silence it, report it with the lines above."
        )
    return (
        "exercises/ is stale: it is not what `motionlib release` writes from solutions/:\n"
        f"{listed}{more}\n"
        "If you changed solutions/, run `motionlib release` and commit exercises/."
    )
