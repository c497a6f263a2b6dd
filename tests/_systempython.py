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
import stat
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

SYSTEM_PYTHON = "/usr/bin/python3.11"


ROOT = Path(__file__).resolve().parent.parent


def open_to_others(path: Path) -> bool:
    """Whether users other than the owner may enter every folder down to ``path`` and read it."""
    path = path.resolve()
    for folder in [*reversed(path.parents), path]:
        mode = folder.stat().st_mode
        if not mode & stat.S_IXOTH or (folder == path and not mode & stat.S_IROTH):
            return False
    return True


def _link_or_copy(source: str, target: str) -> None:
    try:
        os.link(source, target)  # the same file, readable as it is (pip and git write 644)
    except OSError:  # another file system
        shutil.copy2(source, target)


@contextmanager
def system_python():
    """Debian's Python in a virtualenv anyone may use, with the course's packages.

    Where the course's virtualenv and checkout are open to other users, a ``.pth`` file points
    at their site-packages. A clone in a private folder (``mktemp -d``, a home folder of mode
    700) is not: then site-packages and the motionlib package are linked (hard links, or copies
    across file systems) into the new virtualenv, without the editable install's finder, which
    would point back into the private checkout.
    """
    folder = Path(tempfile.mkdtemp(prefix="motionlib-py-"))
    os.chmod(folder, 0o755)
    try:
        subprocess.run([SYSTEM_PYTHON, "-m", "venv", "--without-pip", str(folder)], check=True)
        site = Path(sys.prefix) / "lib" / "python3.11" / "site-packages"
        mine = folder / "lib" / "python3.11" / "site-packages"
        if open_to_others(site) and open_to_others(ROOT / "motionlib"):
            (mine / "course-venv.pth").write_text(f"import site; site.addsitedir({str(site)!r})\n")
        else:
            shutil.copytree(site, mine, symlinks=True, dirs_exist_ok=True,
                            copy_function=_link_or_copy,
                            ignore=shutil.ignore_patterns("__editable__*"))  # fmt: skip
            shutil.copytree(ROOT / "motionlib", mine / "motionlib", copy_function=_link_or_copy,
                            ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
            for item in [mine, *mine.rglob("*")]:
                if item.is_dir() and not item.is_symlink():
                    item.chmod(0o755)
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
