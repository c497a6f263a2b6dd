"""Which parts of motionlib a graded kernel may import, and the filtered copy the jail binds.

motionlib implements most exercises (``curves.Bezier`` answers ``de_casteljau``), so a graded
kernel must not reach the implementation of what its exercise set asks for. A solutions notebook
declares what its kernel gets in the notebook metadata ``motionlib.modules`` (a list among
:data:`SUBPACKAGES`; default none). ``motionlib`` itself, :mod:`motionlib.grading` (for
``check()`` and the grader's harness) and :mod:`motionlib._validate` are always there.

In the ``jail`` the kernel's ``motionlib`` folder is a copy holding only those parts (bound over
the real one), so the rest does not exist for it. In the ``uid`` and ``plain`` sandboxes the
kernel can read the real files; there :mod:`motionlib.grading.restricted` refuses the imports
(which a determined student can undo: see ``docs/grading.md``).
"""

from __future__ import annotations

import ast
import shutil
from collections.abc import Iterable
from pathlib import Path

import motionlib

PACKAGE = Path(motionlib.__file__).resolve().parent
#: The subpackages a set may allow, in the order of the lectures.
SUBPACKAGES = ("curves", "arclength", "easing", "quaternion", "frames", "coaster", "viz")
#: Parts of the package every graded kernel has.
ALWAYS = ("__init__.py", "_validate.py", "py.typed", "grading")


def allowed(modules: Iterable[str]) -> tuple[str, ...]:
    """``modules`` checked and in lecture order; ValueError for a name that is not a subpackage."""
    if isinstance(modules, str):
        raise ValueError(f"modules must be a list of names; got the string {modules!r}.")
    names = list(modules)
    unknown = [n for n in names if n not in SUBPACKAGES]
    if unknown:
        raise ValueError(
            f"unknown motionlib module(s) {unknown} in modules; expected some of "
            f"{', '.join(SUBPACKAGES)}."
        )
    return tuple(n for n in SUBPACKAGES if n in names)


def _path(name: str) -> Path:
    folder = PACKAGE / name
    return folder if folder.is_dir() else PACKAGE / f"{name}.py"


def imports_of(name: str) -> set[str]:
    """The motionlib subpackages that subpackage ``name`` imports (parsed, never run)."""
    path = _path(name)
    files = sorted(path.rglob("*.py")) if path.is_dir() else [path]
    found: set[str] = set()
    for file in files:
        depth = len(file.relative_to(PACKAGE).parts) - 1  # folders below motionlib/
        for node in ast.walk(ast.parse(file.read_text())):
            targets: list[str] = []
            if isinstance(node, ast.ImportFrom):
                module = node.module or ""
                if node.level == 0 and module.startswith("motionlib."):
                    targets = [module.split(".")[1]]
                elif node.level == 0 and module == "motionlib":
                    targets = [alias.name for alias in node.names]
                elif node.level == depth + 1:  # relative to motionlib/ itself
                    targets = [module.split(".")[0]] if module else [a.name for a in node.names]
            elif isinstance(node, ast.Import):
                targets = [
                    a.name.split(".")[1] for a in node.names if a.name.startswith("motionlib.")
                ]
            found.update(t for t in targets if t in SUBPACKAGES and t != name)
    return found


def missing_dependencies(modules: Iterable[str]) -> dict[str, set[str]]:
    """For each allowed module, the subpackages it imports that are not allowed."""
    chosen = set(allowed(modules))
    return {n: imports_of(n) - chosen for n in sorted(chosen) if imports_of(n) - chosen}


def filtered_copy(folder: Path, modules: Iterable[str]) -> Path:
    """Write ``folder/motionlib`` with only :data:`ALWAYS` and ``modules``; return that path."""
    target = Path(folder) / "motionlib"
    target.mkdir(parents=True, mode=0o755)
    skip = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in (*ALWAYS, *allowed(modules)):
        source = PACKAGE / name if name in ALWAYS else _path(name)
        if source.is_dir():
            shutil.copytree(source, target / source.name, ignore=skip)
        elif source.exists():
            shutil.copy2(source, target / source.name)
    for path in (target, *target.rglob("*")):
        path.chmod(0o755 if path.is_dir() else 0o644)
    Path(folder).chmod(0o755)
    return target
