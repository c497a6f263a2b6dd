"""``motionlib gradescope``: Gradescope autograder bundles, and what runs inside them.

Gradescope's autograder specification: the zip's contents are extracted into
``/autograder/source``, ``setup.sh`` runs there once (as root) when the image is built,
``run_autograder`` is copied to ``/autograder/run_autograder`` and runs from ``/autograder`` for
each submission, the student's files are in ``/autograder/submission`` and the results go to
``/autograder/results/results.json``. One bundle grades one exercise set, so its zip holds,
at its root::

    setup.sh                     makes /autograder/venv, pip-installs package/, locks source/
    run_autograder               python -m motionlib.grading.gradescope run --root /autograder
    motionlib-autograder.json    the exercise set, the limits and the batch seed
    solutions/NN_topic.ipynb     the one solutions notebook
    package/                     motionlib's source (pyproject.toml, README.md, motionlib/)

``run`` grades ONE notebook of ``ROOT/submission``: the notebook of the bundle's set (by its
metadata, answer cells or function names; when several are, the one named ``NN_topic.ipynb``,
else the first by name). Every other file uploaded is named in the output as not graded, so the
score never exceeds the set's maximum whatever is uploaded. Public checks are ``visible``,
hidden ones ``after_published``; the top-level output (which students see at once) names no
hidden check and shows no hidden input or value, only the hidden points at stake.

``ROOT`` is ``/autograder`` on Gradescope; ``MOTIONLIB_AUTOGRADER_ROOT`` (and
``MOTIONLIB_AUTOGRADER_PYTHON`` for the interpreter, ``MOTIONLIB_SETUP_PYTHON`` for the Python
that ``setup.sh`` makes the venv with) relocate it, so that the tests run both scripts against
a temporary folder laid out the same way. ``setup.sh`` makes ``source`` readable by root only and
the venv readable by everyone; ``run`` makes ``source`` and ``submission`` private again before
grading, so that a kernel that runs under its own uid without a private filesystem (the ``uid``
sandbox) cannot read the solutions or the submission's files.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import stat
import sys
import traceback
import zipfile
from dataclasses import asdict
from pathlib import Path
from typing import Any

import motionlib

from .grader import GraderError, Result, grade_all, student_seed
from .kernel import Limits
from .notebook import ExerciseSet, NotebookError, load_sets, parse_notebook
from .release import ZIP_TIME
from .reports import _round, gradescope
from .student import points_text
from .submissions import Submission, collect, identify

SETUP = """\
#!/usr/bin/env bash
# Gradescope runs this once, as root, in /autograder/source (the zip's contents).
set -euo pipefail
ROOT="${MOTIONLIB_AUTOGRADER_ROOT:-/autograder}"
SOURCE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PYTHON3="${MOTIONLIB_SETUP_PYTHON:-python3}"
fail() { echo "setup.sh: $1" >&2; exit 1; }
if ! "$PYTHON3" -m venv --help >/dev/null 2>&1; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3 python3-venv python3-pip
fi
"$PYTHON3" -m venv "$ROOT/venv" || fail "could not make the venv $ROOT/venv with $PYTHON3"
"$ROOT/venv/bin/python" -m pip install --quiet "$SOURCE/package" \\
    || fail "pip could not install motionlib from $SOURCE/package (see pip's message above)"
"$ROOT/venv/bin/python" -c "import motionlib.grading, ipykernel, numpy" \\
    || fail "motionlib was installed but does not import (see the message above)"
# The solutions are for root alone; the venv must be usable by the kernel's own uid.
chmod -R go-rwx "$SOURCE"
chmod -R a+rX "$ROOT/venv"
chmod a+x "$ROOT"
echo "setup.sh: motionlib installed in $ROOT/venv; grading $(sed -n 's/.*"set": "\\(.*\\)".*/\\1/p' "$SOURCE/motionlib-autograder.json")"
"""

RUN = """\
#!/usr/bin/env bash
# Gradescope runs this for each submission; it writes $ROOT/results/results.json.
ROOT="${MOTIONLIB_AUTOGRADER_ROOT:-/autograder}"
PYTHON="${MOTIONLIB_AUTOGRADER_PYTHON:-$ROOT/venv/bin/python}"
if [ ! -x "$PYTHON" ]; then
    echo "run_autograder: no Python at $PYTHON: did setup.sh run and succeed?" >&2
    mkdir -p "$ROOT/results" 2>/dev/null
    echo '{"score": 0, "output": "The autograder is not installed (no Python); tell your instructor.", "visibility": "visible", "tests": []}' > "$ROOT/results/results.json"
    exit 1
fi
exec "$PYTHON" -m motionlib.grading.gradescope run --root "$ROOT" --sandbox "${MOTIONLIB_SANDBOX:-auto}"
"""

CONFIG = "motionlib-autograder.json"


def _package_files() -> dict[str, bytes]:
    """motionlib's source tree (what ``pip install`` needs), by path in the package folder."""
    root = Path(motionlib.__file__).resolve().parent.parent
    pyproject = root / "pyproject.toml"
    if not pyproject.is_file() or 'name = "motionlib"' not in pyproject.read_text():
        raise RuntimeError(
            f"motionlib's source (pyproject.toml) is not beside the package in {root}: "
            "build the bundle from a checkout of the course"
        )
    files = {"pyproject.toml": pyproject.read_bytes()}
    if (root / "README.md").is_file():
        files["README.md"] = (root / "README.md").read_bytes()
    for path in sorted((root / "motionlib").rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
            files[path.relative_to(root).as_posix()] = path.read_bytes()
    return files


def bundle_bytes(
    solutions: str | Path,
    limits: Limits | None = None,
    seed: int = 0,
    exercise_set: str | None = None,
) -> bytes:
    """The autograder zip of ``exercise_set`` (of the sets in ``solutions``; loaded to check).

    ``exercise_set`` may be omitted when ``solutions`` holds a single set. Raises ``ValueError``
    when the set is not there or when it is omitted and there are several.
    """
    sets = load_sets(solutions)
    if not sets:
        raise ValueError(f"no NN_*.ipynb exercise sets in {solutions}")
    if exercise_set is None:
        if len(sets) > 1:
            raise ValueError(
                f"{solutions} holds {len(sets)} exercise sets; a bundle grades one: name it "
                f"with --set (one of {', '.join(sets)}) or omit --out to write one bundle each"
            )
        exercise_set = next(iter(sets))
    if exercise_set not in sets:
        raise ValueError(
            f"no exercise set {exercise_set} in {solutions}; expected one of {', '.join(sets)}"
        )
    entries: dict[str, tuple[bytes, int]] = {
        "setup.sh": (SETUP.encode(), 0o755),
        "run_autograder": (RUN.encode(), 0o755),
    }
    config = {"set": exercise_set, "limits": asdict(limits or Limits()), "seed": seed}
    entries[CONFIG] = ((json.dumps(config, indent=1) + "\n").encode(), 0o644)
    path = sets[exercise_set].path
    entries[f"solutions/{path.name}"] = (path.read_bytes(), 0o644)
    for name, data in _package_files().items():
        entries[f"package/{name}"] = (data, 0o644)
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, (data, mode) in sorted(entries.items()):
            info = zipfile.ZipInfo(name, date_time=ZIP_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (stat.S_IFREG | mode) << 16
            archive.writestr(info, data)
    return buffer.getvalue()


def build_autograder(
    solutions: str | Path, out: str | Path, seed: int = 0, exercise_set: str | None = None
) -> Path:
    """Write the autograder zip of one set to ``out``; returns its path."""
    out = Path(out)
    data = bundle_bytes(solutions, seed=seed, exercise_set=exercise_set)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(data)
    return out


def build_autograders(
    solutions: str | Path,
    out: str | Path | None = None,
    exercise_set: str | None = None,
    seed: int = 0,
) -> list[Path]:
    """``motionlib gradescope``: one bundle for ``exercise_set``, or one per set.

    With a set, ``out`` is the zip (default ``autograder-NN_topic.zip``); without, ``out`` is
    the folder that gets ``autograder-NN_topic.zip`` for every set (default
    ``dist/gradescope``).
    """
    if exercise_set is not None:
        target = Path(out) if out is not None else Path(f"autograder-{exercise_set}.zip")
        return [build_autograder(solutions, target, seed, exercise_set)]
    folder = Path(out) if out is not None else Path("dist/gradescope")
    if folder.suffix == ".zip":
        sets = load_sets(solutions)
        if len(sets) == 1:
            return [build_autograder(solutions, folder, seed, next(iter(sets)))]
        raise ValueError(
            f"--out {folder} names one zip, but a bundle grades one exercise set and "
            f"{solutions} holds {len(sets)}: add --set NN_topic, or give a folder for one "
            "bundle per set"
        )
    names = list(load_sets(solutions))
    if not names:
        raise ValueError(f"no NN_*.ipynb exercise sets in {solutions}")
    return [
        build_autograder(solutions, folder / f"autograder-{name}.zip", seed, name) for name in names
    ]


# ------------------------------------------------------------------ inside Gradescope


def _student_key(root: Path) -> str:
    """Who handed in (for the per-student seed): Gradescope's submission metadata."""
    try:
        metadata = json.loads((root / "submission_metadata.json").read_text())
    except (OSError, ValueError):
        return "student"
    users = metadata.get("users") if isinstance(metadata, dict) else None
    if isinstance(users, list) and users and isinstance(users[0], dict):
        for key in ("email", "sid", "name"):
            if isinstance(users[0].get(key), str):
                return users[0][key]
    return str(metadata.get("id", "student")) if isinstance(metadata, dict) else "student"


def _private(path: Path) -> None:
    """Make ``path`` (and what is inside) readable by its owner only."""
    if not path.exists():
        return
    for item in [path, *path.rglob("*")]:
        try:
            mode = item.lstat().st_mode
            if not stat.S_ISLNK(mode):
                item.chmod(stat.S_IMODE(mode) & 0o700)
        except OSError:
            pass


def _choose(
    submissions: list[Submission], exercise_set: str, sets: dict[str, ExerciseSet]
) -> tuple[Submission | None, list[tuple[str, str]]]:
    """The one notebook to grade, and every other file with why it is not graded."""
    candidates: list[Submission] = []
    others: list[tuple[str, str]] = []
    for submission in submissions:
        name = submission.source.rsplit("/", 1)[-1]
        if submission.kind or submission.data is None:
            others.append((name, f"{submission.kind or 'unreadable'}: {submission.error}"))
            continue
        try:
            found, _ = identify(parse_notebook(submission.data, name), sets)
        except NotebookError as exc:
            others.append((name, f"unreadable: {exc}"))
            continue
        if found == exercise_set:
            candidates.append(submission)
        else:
            others.append((name, f"not a notebook of {exercise_set}"))
    if not candidates:
        return None, others
    preferred = [c for c in candidates if c.source.endswith(f"/{exercise_set}.ipynb")]
    chosen = (preferred or candidates)[0]
    for submission in candidates:
        if submission is not chosen:
            name = submission.source.rsplit("/", 1)[-1]
            others.append((name, f"another notebook of {exercise_set}; only one is graded"))
    return chosen, others


def _not_graded_text(others: list[tuple[str, str]], chosen: Submission | None) -> str:
    if not others:
        return ""
    lines = ["", "**Files not graded** (one notebook is graded per submission):", ""]
    lines += [f"- `{_md(name)}`: {_md(why)}" for name, why in others]
    if chosen is not None:
        lines += ["", f"Graded: `{_md(chosen.source.rsplit('/', 1)[-1])}`."]
    return "\n".join(lines)


def _md(text: str) -> str:
    return "".join(c if c.isprintable() else " " for c in str(text)).replace("`", "'")[:300]


def top_level_output(result: Result) -> str:
    """What a student sees at once: public checks in full, hidden ones only as points at stake.

    No hidden check's name, input, expected value or outcome is in it (Gradescope shows the
    ``after_published`` tests, hidden checks, only once grades are published).
    """
    if result.status != "graded":
        return f"**Not graded** ({result.status}): {_md(result.message)}"
    public = [(e, c) for e in result.exercises for c in e.checks if not c.hidden]
    public_points = sum(c.points for _, c in public)
    public_score = sum(c.score for _, c in public)
    hidden_points = sum(c.points for e in result.exercises for c in e.checks if c.hidden)
    lines = [
        f"## {result.exercise_set}: public checks {points_text(public_score)} / "
        f"{points_text(public_points)}",
        "",
    ]
    for exercise, check in public:
        verdict = "passed" if check.status == "passed" else _md(check.summary)
        lines.append(
            f"- {exercise.name}: {_md(check.name)}: "
            f"{points_text(check.score)} / {points_text(check.points)}: {verdict}"
        )
    if hidden_points:
        lines += [
            "",
            f"Hidden checks worth {points_text(hidden_points)} more points were run on inputs "
            "drawn for you; their results are shown when grades are published.",
        ]
    if result.message:
        lines += ["", f"Note: {_md(result.message)}"]
    troubled = [c for c in result.cells if c.status != "ok"]
    if troubled:
        lines += ["", "Notebook cells that did not run cleanly:"]
        lines += [f"- cell {c.index + 1}: {c.status}: {_md(c.message)}" for c in troubled]
    return "\n".join(lines)


def results_for(root: Path, sandbox: str = "auto") -> tuple[dict[str, Any], bool]:
    """Grade one notebook of ``root/submission``; Gradescope's results, whether it worked."""
    source = root / "source"
    config = json.loads((source / CONFIG).read_text())
    limits = Limits(**config["limits"])
    sets = load_sets(source / "solutions")
    exercise_set = config.get("set") or next(iter(sets))
    if exercise_set not in sets:
        raise GraderError(f"the bundle's solutions do not hold its set {exercise_set}")
    sets = {exercise_set: sets[exercise_set]}
    results_dir = root / "results"
    if os.geteuid() == 0:
        # Gradescope leaves these open to everyone; the student's uid must reach none of them
        # (results/ above all: a kernel writing results.json would set its own grade).
        _private(source)
        _private(root / "submission")
        results_dir.mkdir(parents=True, exist_ok=True)
        _private(results_dir)
    submissions = collect([root / "submission"]) if (root / "submission").is_dir() else []
    chosen, others = _choose(submissions, exercise_set, sets)
    if chosen is None:
        message = (
            f"No notebook of {exercise_set} was found in the submission: upload your "
            f"exercise notebook ({exercise_set}.ipynb)."
        )
        output = message + _not_graded_text(others, None)
        results = {"score": 0.0, "output": output, "output_format": "md"}
        return {**results, "visibility": "visible", "tests": []}, True
    key = _student_key(root)
    chosen.id = f"{key}/{chosen.id}"
    batch = grade_all(
        [chosen], sets, limits, jobs=1, seed=config["seed"], sandbox_mode=sandbox, out=results_dir
    )
    (result,) = batch.results
    combined = gradescope(result)
    combined["score"] = min(combined["score"], _round(sets[exercise_set].points))
    combined["output"] = top_level_output(result) + _not_graded_text(others, chosen)
    combined["output_format"] = "md"
    combined["visibility"] = "visible"
    combined["extra_data"] = {
        "motionlib": motionlib.__version__,
        "exercise_set": exercise_set,
        "sandbox": batch.sandbox,
        "seed": config["seed"],
        "student_seeds": {result.id: student_seed(config["seed"], result.id)},
        "not_graded": [name for name, _ in others],
    }
    if result.status == "error":  # the instructor reads why; the student, that it is not theirs
        print(f"run_autograder: grader error on {result.id}: {result.message}", file=sys.stderr)
        combined["output"] = (
            "The autograder could not grade this submission (an error of the grader, not of "
            "your work); tell your instructor."
        )
    return combined, result.status != "error"


def run(root: str | Path, sandbox: str = "auto") -> int:
    """What ``run_autograder`` does; returns the exit status (and says why when it is not 0).

    The reason goes to stderr (Gradescope keeps it in ``results/stdout`` for the instructor),
    with the traceback of an unforeseen error in ``results/motionlib-autograder.log``.
    """
    root = Path(root)
    results_dir = root / "results"
    log = results_dir / "motionlib-autograder.log"
    try:
        results_dir.mkdir(parents=True, exist_ok=True)
        results, worked = results_for(root, sandbox)
    except Exception as exc:  # the grader itself failed: say so where Gradescope shows it
        reason = f"{type(exc).__name__}: {exc}"
        try:
            log.write_text(traceback.format_exc())
            where = f"the traceback is in {log}"
        except OSError:
            where = "traceback:\n" + traceback.format_exc()
        print(f"run_autograder: the autograder failed ({reason}); {where}", file=sys.stderr)
        results = {
            "score": 0.0,
            "output": f"The autograder failed ({reason}); tell your instructor.",
            "visibility": "visible",
            "tests": [],
        }
        worked = False
    try:
        (results_dir / "results.json").write_text(json.dumps(results, indent=1) + "\n")
    except OSError as exc:
        print(
            f"run_autograder: cannot write {results_dir / 'results.json'} ({exc.strerror or exc})",
            file=sys.stderr,
        )
        return 1
    if not worked:
        print(
            "run_autograder: exit 1: the submission could not be graded because of a grader "
            "error (see above; results.json says so to the student)",
            file=sys.stderr,
        )
    return 0 if worked else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m motionlib.grading.gradescope")
    commands = parser.add_subparsers(dest="command", required=True)
    inside = commands.add_parser("run", help="grade /autograder/submission (inside Gradescope)")
    inside.add_argument("--root", type=Path, default=Path("/autograder"))
    inside.add_argument("--sandbox", choices=["auto", "jail", "uid", "plain"], default="auto")
    args = parser.parse_args(argv)
    return run(args.root, args.sandbox)


if __name__ == "__main__":
    sys.exit(main())
