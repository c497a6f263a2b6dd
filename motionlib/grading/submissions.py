"""What was handed in: notebooks, folders of notebooks and zip files, and which set each answers.

Submissions are read into memory here (bounded sizes, zip members never extracted to disk) and
only ever parsed as JSON in the grader's process; their code runs only in a sandboxed kernel.
"""

from __future__ import annotations

import zipfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from .notebook import MAX_NOTEBOOK_BYTES, ExerciseSet, Notebook, answer_cells, defined_functions

#: Most notebooks taken from one zip file, and most bytes read from it in all.
MAX_ZIP_MEMBERS = 2000
MAX_ZIP_BYTES = 500_000_000


@dataclass
class Submission:
    """One file to report on: a notebook to grade, or a file that gets a row saying why not."""

    id: str  # unique in the batch: file stem, or folder/zip path without .ipynb
    source: str  # where it came from, for the reports
    data: bytes | None = None
    error: str | None = None  # why it could not be read, if so
    #: Not graded, and why, as the report's status: "not a notebook", "unsafe path",
    #: "duplicate", "wrong set", ... ("" for a file to grade).
    kind: str = ""


def _skip(parts: Iterable[str]) -> bool:
    """Hidden files and folders, checkpoints and macOS by-products, skipped when searching."""
    return any(p.startswith(".") or p in ("__MACOSX", ".ipynb_checkpoints") for p in parts)


def _read(path: Path) -> tuple[bytes | None, str | None]:
    try:
        with path.open("rb") as file:
            data = file.read(MAX_NOTEBOOK_BYTES + 1)
    except OSError as exc:
        return None, f"cannot be read: {exc.strerror}"
    if len(data) > MAX_NOTEBOOK_BYTES:
        return None, f"is larger than {MAX_NOTEBOOK_BYTES // 1_000_000} MB"
    return data, None


@dataclass
class _Found:
    ident: str  # the full id: folder or zip path, without .ipynb
    short: str  # the id when it is unique in the batch
    source: str
    data: bytes | None = None
    error: str | None = None
    kind: str = ""


def _unsafe(name: str) -> bool:
    """A zip member whose path leaves the archive's folder (``..``, absolute, a drive)."""
    posix = name.replace("\\", "/")
    return (
        posix.startswith("/")
        or ".." in PurePosixPath(posix).parts
        or (len(posix) > 1 and posix[1] == ":")
    )


def _from_zip(path: Path, prefix: str, short_prefix: str) -> list[_Found]:
    """A row for every member of the zip ``path``; its notebooks' ids keep the zip's name.

    ``prefix`` starts the full id of each member, ``short_prefix`` (the zip's stem) the id used
    when it is unique: ``alice.zip:hw.ipynb`` is ``alice/hw``, ``alice.zip:alice.ipynb`` is
    ``alice``.
    """
    try:
        archive = zipfile.ZipFile(path)
    except (OSError, zipfile.BadZipFile) as exc:
        return [
            _Found(prefix, short_prefix, str(path), None, f"is not a readable zip file ({exc})")
        ]
    found: list[_Found] = []
    total = notebooks = 0
    with archive:
        for info in archive.infolist():
            source = f"{path}:{info.filename}"
            if _unsafe(info.filename):
                base = PurePosixPath(info.filename.replace("\\", "/")).name
                ident = f"{short_prefix}/{base}"
                found.append(
                    _Found(ident, ident, source, None,
                           "has a path outside the zip's folder (.. or absolute); skipped",
                           "unsafe path")
                )  # fmt: skip
                continue
            name = PurePosixPath(info.filename)
            if info.is_dir() or _skip(name.parts):
                continue
            stem = name.with_suffix("") if name.suffix == ".ipynb" else name
            ident = f"{prefix}/{stem.as_posix()}"
            short = short_prefix if stem.name == short_prefix else f"{short_prefix}/{stem.name}"
            if name.suffix != ".ipynb":
                found.append(
                    _Found(ident, short, source, None, "is not a notebook (.ipynb)",
                           "not a notebook")
                )  # fmt: skip
                continue
            notebooks += 1
            if notebooks > MAX_ZIP_MEMBERS:
                found.append(
                    _Found(ident, short, source, None,
                           f"was not read: the zip holds more than {MAX_ZIP_MEMBERS} notebooks")
                )  # fmt: skip
                continue
            if info.file_size > MAX_NOTEBOOK_BYTES or total + info.file_size > MAX_ZIP_BYTES:
                found.append(_Found(ident, short, source, None, "is too large"))
                continue
            try:
                with archive.open(info) as file:
                    data = file.read(MAX_NOTEBOOK_BYTES + 1)
            except Exception as exc:  # corrupt member, unsupported compression, ...
                found.append(_Found(ident, short, source, None, f"cannot be read ({exc})"))
                continue
            total += len(data)
            found.append(_Found(ident, short, source, data, None))
    return found


def _in_folder(folder: Path, given: set[Path]) -> list[_Found]:
    """A row for every file under ``folder`` (notebooks, zips expanded, anything else)."""
    found: list[_Found] = []
    for path in sorted(folder.rglob("*")):
        relative = path.relative_to(folder)
        if _skip(relative.parts) or path.is_dir():
            continue
        if _real(path) in given:
            continue  # also named on its own: that mention gives its row
        stem = relative.with_suffix("") if relative.suffix in (".ipynb", ".zip") else relative
        ident = f"{folder.name}/{stem.as_posix()}"
        if path.suffix == ".zip" and path.is_file():
            found += _from_zip(path, ident, path.stem)
        elif path.suffix == ".ipynb":
            data, error = _read(path)
            found.append(_Found(ident, stem.name, str(path), data, error))
        else:
            found.append(
                _Found(ident, relative.name, str(path), None, "is not a notebook (.ipynb)",
                       "not a notebook")
            )  # fmt: skip
    return found


def _real(path: Path) -> Path:
    try:
        return path.resolve()
    except (OSError, RuntimeError):
        return path.absolute()


def collect(paths: Iterable[str | Path]) -> list[Submission]:
    """A row for every file in ``paths`` (notebooks, folders searched recursively, zip files).

    Notebooks are read to be graded; every other file found gets a row saying why it is not
    graded (not a notebook, unreadable, a zip member with an unsafe path, a file named twice).
    Hidden files and folders (``.name``, ``.ipynb_checkpoints``, ``__MACOSX``) are skipped.
    Raises ``ValueError`` naming a path that does not exist or is neither kind.
    """
    paths = [Path(raw) for raw in paths]
    for path in paths:
        if not (path.is_dir() or path.is_file()):
            raise ValueError(
                f"submission {path} does not exist (expected a notebook, folder or zip)."
            )
    given = {_real(p) for p in paths if p.is_file()}
    found: list[_Found] = []
    seen: dict[Path, str] = {}
    for path in paths:
        if path.is_dir():
            found += _in_folder(path, given)
            continue
        real = _real(path)
        ident = f"{path.parent.name}/{path.stem}"
        if real in seen:
            found.append(
                _Found(ident, path.stem, str(path), None,
                       f"is the same file as {seen[real]}, given twice; graded once", "duplicate")
            )  # fmt: skip
            continue
        seen[real] = str(path)
        if path.suffix == ".zip":
            found += _from_zip(path, path.stem, path.stem)
        else:
            data, error = _read(path)
            found.append(_Found(ident, path.stem, str(path), data, error))
    return _unique(found)


def _unique(found: list[_Found]) -> list[Submission]:
    """Shortest ids that are unique: the short id unless two submissions share it."""
    submissions = []
    shorts = [f.short for f in found if f.kind != "duplicate"]
    seen: dict[str, int] = {}
    for item in found:
        if item.kind == "duplicate":
            name = f"{item.short} (given again)"
        else:
            name = item.short if shorts.count(item.short) == 1 else item.ident
        if name in seen:
            seen[name] += 1
            name = f"{name}-{seen[name]}"
        else:
            seen[name] = 1
        submissions.append(Submission(name, item.source, item.data, item.error, item.kind))
    return submissions


def identify(notebook: Notebook, sets: dict[str, ExerciseSet]) -> tuple[str | None, str]:
    """The exercise set a submission answers, and how it was recognised.

    The notebook metadata first, then the answer cells' exercise names, then the names of the
    functions its code cells define (parsed, never run).
    """
    declared = notebook.exercise_set
    if declared in sets:
        return declared, "notebook metadata"
    by_cells = {cell.exercise for cell in answer_cells(notebook) if cell.exercise}
    defined: set[str] = set()
    for cell in notebook.code_cells:
        defined |= defined_functions(cell.source)
    for names, how in ((by_cells, "answer cell metadata"), (defined, "function names")):
        scores = {name: len(names & set(s.exercises)) for name, s in sets.items()}
        best = max(scores.values(), default=0)
        winners = [name for name, score in scores.items() if score == best]
        if best and len(winners) == 1:
            return winners[0], how
    return None, ""
