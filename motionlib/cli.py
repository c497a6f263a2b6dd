"""The ``motionlib`` command: release, validate and grade exercise sets.

    motionlib release    [--solutions DIR] [--out DIR] [--bundle ZIP] [--check]
    motionlib validate   [--solutions DIR] [--jobs N] [--seeds N] [--set NN_topic ...]
    motionlib grade      SUBMISSION... --out DIR [--roster CSV] [--solutions DIR] [--jobs N]
                         [--timeout S] [--seed S]
    motionlib gradescope [--set NN_topic] [--out ZIP_OR_DIR] [--solutions DIR] [--seed S]

Exit status: 0 when the command did its work (``grade``: every submission was graded, even
with zero points), 1 when it could not (broken solutions, a grader error, a folder it cannot
write), 2 for bad usage. Whenever it exits non-zero it says why on stderr, and where to read
more (``grading.json`` in the output folder, or the log of an internal error).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


def _positive(kind: type) -> object:
    def parse(text: str) -> float | int:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if value <= 0:
            raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
        return value

    return parse


def _add_limits(parser: argparse.ArgumentParser, jobs: str = "kernels at a time (2)") -> None:
    from .grading.kernel import Limits

    d = Limits()
    group = parser.add_argument_group("limits of each student's kernel")
    group.add_argument("--jobs", type=_positive(int), default=2, help=jobs)
    group.add_argument(
        "--timeout", type=_positive(float), default=d.call_timeout,
        help=f"seconds per cell and per function call ({d.call_timeout:g})",
    )  # fmt: skip
    group.add_argument(
        "--notebook-timeout", type=_positive(float), default=d.notebook_timeout,
        help=f"seconds per notebook, restarts included ({d.notebook_timeout:g})",
    )  # fmt: skip
    group.add_argument("--memory", type=_positive(int), default=d.memory_mb, help="MB (2048)")
    group.add_argument(
        "--output", type=_positive(int), default=d.output_kb, help="KB of printed output (1024)"
    )
    group.add_argument(
        "--sandbox", choices=["auto", "jail", "uid", "plain"], default="auto",
        help="jail: namespaces, chroot and a separate uid (root, or a user namespace); uid: "
        "a separate uid only (root); plain: rlimits only, student code runs as you (only when "
        "asked for); auto: jail, else uid as root, else refuse",
    )  # fmt: skip


def _limits(args: argparse.Namespace):
    from .grading.kernel import Limits

    return Limits(
        call_timeout=args.timeout,
        notebook_timeout=args.notebook_timeout,
        memory_mb=args.memory,
        output_kb=args.output,
    )


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="motionlib", description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    commands = parser.add_subparsers(dest="command", required=True)

    release = commands.add_parser("release", help="write exercises/ and the student bundle")
    release.add_argument("--solutions", type=Path, default=Path("solutions"))
    release.add_argument("--out", type=Path, default=Path("exercises"))
    release.add_argument("--bundle", type=Path, default=Path("dist/motionlib-exercises.zip"))
    release.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 if --out is not what release writes (up to rounding)",
    )

    validate = commands.add_parser("validate", help="prove every exercise set sound")
    validate.add_argument("--solutions", type=Path, default=Path("solutions"))
    validate.add_argument(
        "--seeds", type=_positive(int), default=500,
        help="student ids the reference is graded under, in process (500)",
    )  # fmt: skip
    validate.add_argument(
        "--set", dest="sets", action="append", metavar="NN_topic",
        help="validate only this set (repeat for more); default every set",
    )  # fmt: skip
    _add_limits(validate, "kernels at a time, and processes for the student seeds (2)")

    grade = commands.add_parser("grade", help="grade notebooks, folders or zip files")
    grade.add_argument("submissions", nargs="+", type=Path)
    grade.add_argument("--out", type=Path, required=True, help="folder for the reports")
    grade.add_argument("--solutions", type=Path, default=Path("solutions"))
    grade.add_argument(
        "--seed", type=int, default=0, help="batch seed of the hidden inputs (recorded; 0)"
    )
    grade.add_argument(
        "--roster", type=Path, help="CSV of student ids: one grades.csv row per student, "
        "'missing' for those who handed in nothing",
    )  # fmt: skip
    _add_limits(grade)

    gradescope = commands.add_parser(
        "gradescope", help="build Gradescope autograder zips (one per exercise set)"
    )
    gradescope.add_argument(
        "--set", dest="exercise_set", metavar="NN_topic",
        help="the one exercise set of the bundle (default: every set, one bundle each)",
    )  # fmt: skip
    gradescope.add_argument(
        "--out", type=Path, help="the zip (with --set; default autograder-NN_topic.zip) or "
        "the folder of the zips (default dist/gradescope)",
    )  # fmt: skip
    gradescope.add_argument("--solutions", type=Path, default=Path("solutions"))
    gradescope.add_argument("--seed", type=int, default=0, help="batch seed of the hidden inputs")
    return parser


def _release(args: argparse.Namespace) -> int:
    from .grading.release import release, release_files

    if args.check:
        from .grading.staleness import committed_files, differences, explain

        found = differences(committed_files(args.out), release_files(args.solutions))
        print(explain(found))
        return 1 if found else 0
    written = release(args.solutions, args.out, args.bundle)
    print(f"released {len(written)} files to {args.out} and {args.bundle}")
    return 0


def _progress(done: int, total: int, result) -> None:
    if result.status == "graded":
        what = f"{result.score:.4g}/{result.max_score:.4g}"
    else:
        what = result.status
    restarts = f", {result.restarts} restarts" if result.restarts else ""
    print(
        f"[{done:>{len(str(total))}}/{total}] {result.id}: {what} "
        f"({result.seconds:.1f} s{restarts})",
        file=sys.stderr,
        flush=True,
    )


def _fail(command: str, reason: str, status: int = 1) -> int:
    print(f"motionlib {command}: {reason}", file=sys.stderr, flush=True)
    return status


def _writable(folder: Path) -> str | None:
    """Why the reports cannot be written into ``folder``, or None when they can.

    Creates nothing: a batch that is refused later (by the sandbox's checks) leaves no empty
    output folder behind.
    """
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if existing == folder and not folder.is_dir():
        return f"cannot write the reports to {folder} (it is a file, not a folder)"
    if not existing.is_dir():
        return f"cannot write the reports to {folder} ({existing} is a file, not a folder)"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"cannot write the reports to {folder} ({existing} is not writable)"
    return None


def _grade(args: argparse.Namespace) -> int:
    from .grading.grader import grade_all
    from .grading.notebook import load_sets
    from .grading.reports import summary_line, write_reports
    from .grading.roster import read_roster
    from .grading.submissions import collect

    sets = load_sets(args.solutions)
    if not sets:
        return _fail("grade", f"no NN_*.ipynb exercise sets in {args.solutions}")
    roster = None
    if args.roster is not None:
        try:
            roster = read_roster(args.roster)
        except ValueError as exc:
            return _fail("grade", str(exc), 2)
    try:
        submissions = collect(args.submissions)
    except ValueError as exc:
        return _fail("grade", str(exc), 2)
    if not submissions:
        return _fail("grade", "no files found in the submissions given", 2)
    problem = _writable(args.out)
    if problem:
        return _fail("grade", f"{problem}; nothing was graded")
    from .grading.kernel import SandboxUnavailable

    try:
        batch = grade_all(
            submissions, sets, _limits(args), args.jobs, args.seed, args.sandbox, _progress,
            out=args.out,
        )  # fmt: skip
    except SandboxUnavailable as exc:
        return _fail("grade", str(exc))
    try:
        write_reports(batch, args.out, roster)
    except OSError as exc:
        return _fail("grade", f"cannot write the reports to {args.out} ({exc.strerror or exc})")
    summary = summary_line(batch.results)
    if roster is not None:
        handed_in = {r.id for r in batch.results}
        from .grading.roster import owner

        owners = {owner(i, roster) for i in handed_in}
        summary += f"; roster of {len(roster)}: {sum(s not in owners for s in roster)} missing"
    print(summary)
    print(f"reports in {args.out} (sandbox: {batch.sandbox}, seed {batch.seed})")
    errors = [r for r in batch.results if r.status == "error"]
    if errors:
        lines = [f"{len(errors)} of {len(batch.results)} submissions could not be graded "
                 "because of a grader error (not the students' fault):"]  # fmt: skip
        lines += [f"  {r.id}: {r.message.splitlines()[0] if r.message else 'no message'}"
                  for r in errors[:10]]  # fmt: skip
        lines.append(f"  details of each in {args.out / 'grading.json'}")
        return _fail("grade", "\n".join(lines))
    return 0


def _validate(args: argparse.Namespace) -> int:
    from .grading.validate import validate

    report = validate(
        args.solutions, _limits(args), args.jobs, args.sandbox, args.seeds, only=args.sets
    )
    print(report.text())
    if not report.ok:
        return _fail("validate", "the exercise sets are not sound (the problems are listed above)")
    return 0


def _gradescope(args: argparse.Namespace) -> int:
    from .grading.gradescope import build_autograders

    try:
        paths = build_autograders(args.solutions, args.out, args.exercise_set, seed=args.seed)
    except ValueError as exc:
        return _fail("gradescope", str(exc), 2)
    for path in paths:
        print(f"wrote {path}")
    return 0


def _crash(command: str, exc: BaseException) -> int:
    """An error the command did not foresee: one line of reason, the traceback in a log."""
    import tempfile
    import traceback

    text = "".join(traceback.format_exception(exc))
    try:
        handle, name = tempfile.mkstemp(prefix=f"motionlib-{command}-", suffix=".log")
        with open(handle, "w") as log:
            log.write(text)
        where = f"the traceback is in {name}"
    except OSError:
        where = "traceback:\n" + text
    return _fail(command, f"internal error: {type(exc).__name__}: {exc}; {where}")


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``motionlib`` command."""
    args = _parser().parse_args(argv)
    from .grading.notebook import NotebookError

    handlers = {
        "release": _release,
        "validate": _validate,
        "grade": _grade,
        "gradescope": _gradescope,
    }
    try:
        return handlers[args.command](args)
    except NotebookError as exc:
        return _fail(args.command, str(exc))
    except KeyboardInterrupt:
        return _fail(args.command, "interrupted", 130)
    except Exception as exc:
        return _crash(args.command, exc)


if __name__ == "__main__":
    raise SystemExit(main())
