"""Proof, before the ``uid`` sandbox grades, that a kernel's uid cannot reach what it must not.

The ``uid`` sandbox has no private filesystem: its kernel can open whatever "other" users may
(a git clone leaves ``solutions/`` readable by everyone). Before grading, the grader therefore
starts a probe as a kernel's uid, in the same sandbox, that tries to open every file and list
every folder of the solutions, the submissions and the output folder, and to create a file in
the folders. If any attempt works, grading is refused with the path and the fix.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

#: Most paths tried (a huge folder of submissions: the first ones are enough to refuse).
MAX_PATHS = 20_000

PROBE = r"""
import os, sys
found = []
for line in open(sys.argv[1]).read().split("\0"):
    if not line:
        continue
    path = line[2:]
    try:
        if line[0] == "d":
            os.listdir(path)
            found.append("list\t" + path)
        else:
            os.close(os.open(path, os.O_RDONLY | os.O_NONBLOCK))
            found.append("read\t" + path)
    except OSError:
        pass
    if line[0] == "d":
        try:
            probe = os.path.join(path, ".motionlib-probe-%d" % os.getpid())
            os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
            os.unlink(probe)
            found.append("write into\t" + path)
        except OSError:
            pass
with open("found.txt", "w") as file:
    file.write("\n".join(found))
"""


def _existing(path: Path) -> Path:
    """``path``, or its nearest ancestor that exists (a zip member, an output folder to be)."""
    path = Path(os.path.abspath(path))
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def paths_to_try(tops: Iterable[Path]) -> list[tuple[str, Path, Path]]:
    """``(kind, path, top)`` for every folder ("d") and file ("f") under each of ``tops``."""
    tried: list[tuple[str, Path, Path]] = []
    seen: set[Path] = set()
    for top in tops:
        top = _existing(top)
        for path in [top, *(top.rglob("*") if top.is_dir() else [])]:
            if path in seen or path.is_symlink():
                continue
            seen.add(path)
            tried.append(("d" if path.is_dir() else "f", path, top))
            if len(tried) >= MAX_PATHS:
                return tried
    return tried


def refusal(found: list[str], tops: dict[Path, Path], uid: int | None) -> str | None:
    """The message for what the probe could reach (``found`` lines), or None if nothing."""
    if not found:
        return None
    what, path = found[0].split("\t", 1)
    top = tops.get(Path(path), Path(path))
    more = f" (and {len(found) - 1} more)" if len(found) > 1 else ""
    return (
        f"the uid sandbox refuses to grade: a kernel's uid ({uid}) can {what} {path}{more}, "
        f"so a student could read the solutions, other submissions or the reports. Make it "
        f"private first, e.g. chmod -R go-rwx {top}, or grade in the jail."
    )


def write_list(folder: Path, tried: list[tuple[str, Path, Path]]) -> Path:
    """The list the probe reads: ``kind:path`` entries separated by NUL."""
    listing = folder / "paths.txt"
    listing.write_text("".join(f"{kind}:{path}\0" for kind, path, _ in tried))
    return listing
