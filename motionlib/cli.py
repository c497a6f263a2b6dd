"""The ``motionlib`` command: release, validate and grade exercise sets.

    motionlib release    [--solutions DIR] [--out DIR] [--bundle ZIP] [--check]
    motionlib validate   [--solutions DIR] [--jobs N]
    motionlib grade      SUBMISSION... --out DIR [--solutions DIR] [--jobs N] [--timeout S] [--seed S]
    motionlib gradescope --out autograder.zip [--solutions DIR] [--seed S]

Exit status: 0 when the command did its work (``grade``: every submission was graded, even
with zero points), 1 when it could not (broken solutions, a grader error), 2 for bad usage.
"""

from __future__ import annotations

import argparse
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


def _add_limits(parser: argparse.ArgumentParser) -> None:
    from .grading.kernel import Limits

    d = Limits()
    group = parser.add_argument_group("limits of each student's kernel")
    group.add_argument("--jobs", type=_positive(int), default=2, help="kernels at a time (2)")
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
        help="jail: namespaces, chroot and a separate uid (root); uid: a separate uid only "
        "(root); plain: rlimits only; auto: the strongest that works here",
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
    _add_limits(validate)

    grade = commands.add_parser("grade", help="grade notebooks, folders or zip files")
    grade.add_argument("submissions", nargs="+", type=Path)
    grade.add_argument("--out", type=Path, required=True, help="folder for the reports")
    grade.add_argument("--solutions", type=Path, default=Path("solutions"))
    grade.add_argument(
        "--seed", type=int, default=0, help="batch seed of the hidden inputs (recorded; 0)"
    )
    _add_limits(grade)

    gradescope = commands.add_parser("gradescope", help="build a Gradescope autograder zip")
    gradescope.add_argument("--out", type=Path, default=Path("autograder.zip"))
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


def _grade(args: argparse.Namespace) -> int:
    from .grading.grader import grade_all
    from .grading.notebook import load_sets
    from .grading.reports import summary_line, write_reports
    from .grading.submissions import collect

    sets = load_sets(args.solutions)
    if not sets:
        print(f"motionlib grade: no NN_*.ipynb exercise sets in {args.solutions}", file=sys.stderr)
        return 1
    try:
        submissions = collect(args.submissions)
    except ValueError as exc:
        print(f"motionlib grade: {exc}", file=sys.stderr)
        return 2
    if not submissions:
        print("motionlib grade: no notebooks found in the submissions given", file=sys.stderr)
        return 2
    batch = grade_all(
        submissions, sets, _limits(args), args.jobs, args.seed, args.sandbox, _progress
    )
    write_reports(batch, args.out)
    print(summary_line(batch.results))
    print(f"reports in {args.out} (sandbox: {batch.sandbox}, seed {batch.seed})")
    return 1 if any(r.status == "error" for r in batch.results) else 0


def _validate(args: argparse.Namespace) -> int:
    from .grading.validate import validate

    report = validate(args.solutions, _limits(args), args.jobs, args.sandbox)
    print(report.text())
    return 0 if report.ok else 1


def _gradescope(args: argparse.Namespace) -> int:
    from .grading.gradescope import build_autograder

    path = build_autograder(args.solutions, args.out, seed=args.seed)
    print(f"wrote {path}")
    return 0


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
        print(f"motionlib {args.command}: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"motionlib {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
