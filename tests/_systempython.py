"""A Python that other users can run: Debian's interpreter with this course's packages.

/root is private here and the course's virtualenv lives under /root/.pyenv, so a kernel under
another uid (the ``uid`` sandbox) or a grader run as ``nobody`` (the user-namespace jail) cannot
start that interpreter. This one is a virtualenv of /usr/bin/python3.11 in a folder anyone may
enter, reusing the course virtualenv's site-packages (world-readable) through a ``.pth`` file:
no download, made in a second.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

SYSTEM_PYTHON = "/usr/bin/python3.11"


@contextmanager
def system_python():
    folder = Path(tempfile.mkdtemp(prefix="motionlib-py-"))
    os.chmod(folder, 0o755)
    try:
        subprocess.run([SYSTEM_PYTHON, "-m", "venv", "--without-pip", str(folder)], check=True)
        site = Path(sys.prefix) / "lib" / "python3.11" / "site-packages"
        (folder / "lib" / "python3.11" / "site-packages" / "course-venv.pth").write_text(
            f"import site; site.addsitedir({str(site)!r})\n"
        )
        yield str(folder / "bin" / "python")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def open_folder(prefix: str, owner: int | None = None) -> Path:
    """A temporary folder others may enter (and ``owner`` owns)."""
    folder = Path(tempfile.mkdtemp(prefix=prefix))
    os.chmod(folder, 0o755)
    if owner is not None:
        os.chown(folder, owner, owner)
    return folder
