"""Start ``ipykernel`` with only some motionlib subpackages importable (the graded kernel).

    python -m motionlib.grading.restricted curves,easing -f kernel.json ...

The first argument lists the subpackages the exercise set allows (see
:mod:`motionlib.grading.library`); the rest goes to ``ipykernel_launcher``. In the jail the
other subpackages are not even on disk; this finder gives the same error everywhere, and in the
``uid`` and ``plain`` sandboxes it is the only barrier (a student can remove it).
"""

from __future__ import annotations

import runpy
import sys
from importlib.abc import MetaPathFinder

ALWAYS = ("grading", "_validate")


class Refuse(MetaPathFinder):
    """Refuse ``motionlib.<name>`` unless ``name`` is allowed."""

    def __init__(self, allowed: tuple[str, ...]) -> None:
        self.allowed = (*ALWAYS, *allowed)

    def find_spec(self, fullname: str, path=None, target=None):
        parts = fullname.split(".")
        if parts[0] == "motionlib" and len(parts) > 1 and parts[1] not in self.allowed:
            raise ModuleNotFoundError(
                f"No module named {fullname!r} (this exercise set's graded kernel has no "
                f"motionlib.{parts[1]})",
                name=fullname,
            )
        return None


def main(argv: list[str]) -> None:
    allowed = tuple(name for name in argv[1].split(",") if name) if len(argv) > 1 else ()
    sys.meta_path.insert(0, Refuse(allowed))
    sys.argv = ["ipykernel_launcher", *argv[2:]]
    runpy.run_module("ipykernel_launcher", run_name="__main__", alter_sys=True)


if __name__ == "__main__":
    main(sys.argv)
