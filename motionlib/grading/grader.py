"""``motionlib grade``: grade submissions against the solutions, one sandboxed kernel each.

For one submission the grader

1. parses the notebook (never runs it here) and works out its exercise set;
2. draws the inputs of every check (hidden generated checks with a seed derived from the batch
   seed and the student's id, recorded) and computes the expected values with the reference
   answers, here, in its own process;
3. starts a kernel in the sandbox (:mod:`motionlib.grading.kernel`), runs the student's code
   cells in their order with a time limit per cell, carrying on after errors;
4. calls each exercise's function on its inputs through :mod:`motionlib.grading.harness` (a time
   limit per call), and takes back only plain data;
5. compares each result with the expected value (or runs the check's property) here, and gives
   partial credit per check with a message for each lost point.

A kernel that dies, hangs or breaks a limit costs only the case it was running: it is killed,
restarted, the cells are run again (without the cells that hung or killed it) and grading goes
on, up to a bounded number of restarts. One submission never affects another: each has its own
kernel, uid, folders and budgets, and any failure is caught and reported per submission.
"""

from __future__ import annotations

import hashlib
import secrets
import threading
import time
import traceback
import warnings
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import diagnose, redefined, values
from .calling import call
from .clock import backstop
from .compare import COMPARISONS, compare, same_structure
from .kernel import GiveUp, Kernel, KernelLost, Limits, OutputBudget, Sandbox
from .notebook import Cell, ExerciseSet, NotebookError, parse_notebook
from .spec import Check, Exercise, case_seed
from .submissions import Submission, identify

#: Calls of one exercise that may time out or kill the kernel before its remaining cases are
#: failed without being tried (each strike costs up to a call timeout or a kernel restart).
STRIKES = 3
#: Longest message kept for one case.
MAX_MESSAGE = 400
#: Most cells listed in a result when the notebook has more than that: the troubled ones first.
MAX_CELLS_LISTED = 100


class GraderError(Exception):
    """The grader itself cannot work (broken solutions, a sandbox that does not start)."""


# ------------------------------------------------------------------ outcomes


@dataclass
class CheckOutcome:
    """One check of one exercise for one student."""

    name: str
    hidden: bool
    points: float
    score: float
    cases: int
    passed: int
    seed: int | None  # the seed its inputs were drawn with (generated checks)
    compare: str
    rtol: float
    atol: float
    hint: str
    messages: list[str] = field(default_factory=list)  # one per failed case, first few
    # The diagnoses of the declared mistakes the failed cases agree with (diagnose.py).
    diagnoses: list[str] = field(default_factory=list)
    inputs: str = ""  # public checks: the inputs of the first failed case, abbreviated
    # Hidden checks: the comparison's full messages (with expected values), for grading.json only.
    details: list[str] = field(default_factory=list)

    @property
    def status(self) -> str:
        return "passed" if self.passed == self.cases else "failed"

    @property
    def summary(self) -> str:
        """What the student reads for this check."""
        if self.passed == self.cases:
            return ""
        first = self.messages[0] if self.messages else "failed"
        if self.cases == 1:
            return first
        return f"{self.cases - self.passed} of {self.cases} cases failed; first: {first}"


@dataclass
class ExerciseOutcome:
    name: str
    points: float
    checks: list[CheckOutcome]
    note: str = ""  # which definition was graded, when the notebook has several
    mistakes: list[str] = field(default_factory=list)  # the diagnoses the exercise declares

    @property
    def score(self) -> float:
        return sum(c.score for c in self.checks)


@dataclass
class CellOutcome:
    index: int
    status: str  # "ok", "error", "timeout", "killed", "skipped"
    message: str = ""


@dataclass
class Result:
    """Everything the reports need about one submission."""

    id: str
    source: str
    status: str  # "graded", "unreadable", "unknown set", "error", or a Submission.kind
    message: str = ""
    exercise_set: str | None = None
    title: str = ""
    identified_by: str = ""
    seed: int | None = None
    exercises: list[ExerciseOutcome] = field(default_factory=list)
    cells: list[CellOutcome] = field(default_factory=list)
    restarts: int = 0
    seconds: float = 0.0
    max_score: float = 0.0

    @property
    def score(self) -> float:
        return sum(e.score for e in self.exercises)


# ------------------------------------------------------------------ planning


@dataclass
class Planned:
    """A check with its drawn inputs and, unless it is a property check, the expected values."""

    exercise: Exercise
    check: Check
    hidden: bool
    seed: int | None
    inputs: list[dict[str, Any]]
    expected: list[Any]  # the reference's results (property checks: the shape to expect)


def student_seed(batch_seed: int, student: str) -> int:
    """The seed of one student's hidden inputs: a stable hash of the batch seed and the id."""
    digest = hashlib.sha256(f"{batch_seed}:{student}".encode()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


def plan(exercise_set: ExerciseSet, seed: int) -> list[Planned]:
    """Inputs and expected values of every check of the set, for the student with ``seed``."""
    planned = []
    for exercise in exercise_set.exercises.values():
        reference = exercise_set.references[exercise.name]
        for hidden, checks in ((False, exercise.public), (True, exercise.hidden)):
            for check in checks:
                check_seed = case_seed(seed, exercise.name, check.name) if hidden else check.seed
                inputs = check.cases(check_seed)
                # Property checks too: their results must look like the reference's first.
                expected = [_reference(reference, exercise, check, i) for i in inputs]
                used_seed = check_seed if check.is_generated else None
                planned.append(Planned(exercise, check, hidden, used_seed, inputs, expected))
    return planned


def _reference(reference: Callable, exercise: Exercise, check: Check, inputs: dict) -> Any:
    result, error = call(reference, values.roundtrip(inputs))
    if error is not None:
        raise GraderError(
            f"the reference answer of {exercise.name} fails on check {check.name!r}: {error}"
        )
    return values.roundtrip(result)


# ------------------------------------------------------------------ running the kernel


class _Answers:
    """Collects the harness's published results for one batch of cases."""

    def __init__(self, nonce: str, count: int, timeout: float) -> None:
        self.nonce = nonce
        self.count = count
        self.timeout = timeout
        self.results: dict[int, tuple[str | None, str | None]] = {}
        self.pending_timeout: int | None = None  # interrupted, and nothing came back since
        self.timeouts = 0
        self.allowed_timeouts = STRIKES
        self.abandoned = False

    def current(self) -> int | None:
        return next((i for i in range(self.count) if i not in self.results), None)

    def on_timeout(self) -> bool:
        """Mark the running case as timed out; True when the batch should be abandoned."""
        position = self.current()
        if position is not None:
            self.pending_timeout = position
            self.results[position] = (None, f"took longer than {self.timeout:g} s (interrupted)")
        self.timeouts += 1
        self.abandoned = self.timeouts >= self.allowed_timeouts
        return self.abandoned

    def on_lost(self, reason: str, name: str) -> None:
        """The kernel was lost: blame the case that was running."""
        if self.pending_timeout is not None and self.abandoned:
            return  # the grader stopped the kernel itself: the case keeps its timeout message
        if self.pending_timeout is not None:
            message = f"took longer than {self.timeout:g} s and did not stop when interrupted"
            self.results[self.pending_timeout] = (None, message)
            return
        position = self.current()
        if position is not None:
            self.results[position] = (None, f"{reason} while running {name}")

    def on_result(self, payload: Any) -> bool:
        if not isinstance(payload, dict) or payload.get("nonce") != self.nonce:
            return False
        position = payload.get("case")
        if type(position) is not int:
            return False
        error = payload.get("error")
        error = error[:MAX_MESSAGE] if isinstance(error, str) else None
        if position == -1 and error:  # the function is not there at all
            for i in range(self.count):
                self.results.setdefault(i, (None, error))
            return True
        if position == self.pending_timeout:  # the interrupted case ended: keep its timeout
            self.pending_timeout = None
            return True
        if not 0 <= position < self.count or position in self.results:
            return False
        self.pending_timeout = None
        if payload.get("interrupted"):
            self.results[position] = (None, f"took longer than {self.timeout:g} s (interrupted)")
            return True
        value = payload.get("value")
        self.results[position] = (value if isinstance(value, str) else None, error)
        if value is None and error is None:
            self.results[position] = (None, "no result came back")
        return True


class Run:
    """The kernel side of grading one submission: cells, calls, restarts, budgets."""

    def __init__(self, sandbox: Sandbox, cells: list[Cell], modules: tuple[str, ...] = ()) -> None:
        self.sandbox = sandbox
        self.limits: Limits = sandbox.limits
        self.cells = cells
        self.modules = modules
        self.budget = OutputBudget(
            self.limits.output_kb * 1024, self.limits.max_messages, self.limits.max_traffic_mb << 20
        )
        self.started = time.monotonic()
        self.starved = 0.0  # seconds the notebook's stopped kernels waited for a CPU
        self.kernel: Kernel | None = None
        self.starts = 0
        self.bad_cells: dict[int, CellOutcome] = {}
        self.outcomes: dict[int, CellOutcome] = {}
        self.strikes: dict[str, int] = {}
        self.gave_up = ""

    def remaining(self) -> float:
        """Charged seconds left of the notebook's limit (a hard cap on the total, restarts
        included): wall-clock time minus the time its kernels waited for a CPU, with a
        wall-clock backstop (:mod:`motionlib.grading.clock`)."""
        wall = time.monotonic() - self.started
        starved = self.starved + (self.kernel.starved() if self.kernel is not None else 0.0)
        limit = self.limits.notebook_timeout
        return min(limit - max(wall - starved, 0.0), backstop(limit) - wall)

    def close(self) -> None:
        self._lost()

    def _lost(self) -> None:
        if self.kernel is not None:
            self.kernel.close()
            self.starved += self.kernel.starved()
        self.kernel = None

    def _give_up(self, exc: KernelLost) -> None:
        if isinstance(exc, GiveUp) and not self.gave_up:
            self.gave_up = str(exc)

    def ensure_kernel(self) -> bool:
        """A running kernel with the student's cells run; False once grading must give up."""
        while self.kernel is None:
            if self.gave_up:
                return False
            if self.remaining() <= 0:
                self.gave_up = f"the notebook ran out of time ({self.limits.notebook_timeout:g} s)"
                return False
            if self.starts > self.limits.max_restarts:
                self.gave_up = f"gave up after {self.limits.max_restarts} kernel restarts"
                return False
            self.starts += 1
            self.budget.used = 0  # the output budget is per kernel run
            kernel = Kernel(self.sandbox, self.budget, self.modules)
            try:
                kernel.start()
            except KernelLost as exc:
                kernel.close()
                raise GraderError(f"the kernel died while starting: {exc}") from exc
            except Exception as exc:
                kernel.close()
                raise GraderError(f"the kernel could not start: {exc}") from exc
            self.kernel = kernel
            self._run_cells()
        return True

    def _run_cells(self) -> None:
        for number, cell in enumerate(self.cells):
            if number >= self.limits.max_cells:
                self.outcomes[cell.index] = CellOutcome(
                    cell.index,
                    "skipped",
                    f"not run: only the first {self.limits.max_cells:,} code cells are run",
                )
                continue
            if self.gave_up:
                self.outcomes[cell.index] = CellOutcome(
                    cell.index, "skipped", f"not run: {self.gave_up}"
                )
                continue
            if cell.index in self.bad_cells:
                bad = self.bad_cells[cell.index]
                why = "timed out" if bad.status == "timeout" else "stopped the kernel"
                self.outcomes[cell.index] = CellOutcome(
                    cell.index, "skipped", f"not run again: it {why} ({bad.message})"
                )
                continue
            timeout = min(self.limits.call_timeout, self.remaining())
            if timeout <= 0:
                self.outcomes[cell.index] = CellOutcome(cell.index, "skipped", "out of time")
                continue
            assert self.kernel is not None
            try:
                reply = self.kernel.execute(cell.source, timeout, time_left=self.remaining)
            except KernelLost as exc:
                outcome = CellOutcome(cell.index, "killed", str(exc))
                self.bad_cells[cell.index] = outcome
                self.outcomes[cell.index] = outcome
                self._give_up(exc)
                self._lost()
                if self.gave_up:
                    continue  # the cells after it are listed as not run
                return
            if reply.timed_out:
                outcome = CellOutcome(cell.index, "timeout", f"took longer than {timeout:g} s")
                self.bad_cells[cell.index] = outcome
            elif reply.status != "ok":
                message = f"{reply.ename}: {reply.evalue}" if reply.evalue else reply.ename
                outcome = CellOutcome(cell.index, "error", message[:MAX_MESSAGE])
            else:
                outcome = CellOutcome(cell.index, "ok")
            self.outcomes[cell.index] = outcome

    def call(self, name: str, cases: list[dict[str, Any]]) -> list[tuple[str | None, str | None]]:
        """The function ``name`` on each case: ``(encoded result or None, error or None)``."""
        results: dict[int, tuple[str | None, str | None]] = {}
        remaining = list(range(len(cases)))
        while remaining:
            if self.strikes.get(name, 0) >= STRIKES:
                reason = (
                    f"not run: {STRIKES} earlier calls of {name} timed out or killed the kernel"
                )
                break
            if not self.ensure_kernel():
                reason = f"not run: {self.gave_up}"
                break
            timeout = min(self.limits.call_timeout, self.remaining())
            if timeout <= 0:
                self.gave_up = f"the notebook ran out of time ({self.limits.notebook_timeout:g} s)"
                reason = f"not run: {self.gave_up}"
                break
            answers = _Answers(secrets.token_hex(8), len(remaining), timeout)
            answers.allowed_timeouts = STRIKES - self.strikes.get(name, 0)
            payload = values.dumps([cases[i] for i in remaining])
            code = (
                "__import__('motionlib.grading.harness', fromlist=['run'])"
                f".run({name!r}, {payload!r}, {answers.nonce!r})"
            )
            assert self.kernel is not None
            try:
                self.kernel.execute(
                    code, timeout, answers.on_result, answers.on_timeout, self.remaining
                )
            except KernelLost as exc:
                self._give_up(exc)
                if answers.pending_timeout is None:
                    self.strikes[name] = self.strikes.get(name, 0) + 1  # a death, not a timeout
                self._lost()
                answers.on_lost(str(exc), name)
            self.strikes[name] = self.strikes.get(name, 0) + answers.timeouts
            batch = remaining
            for position, outcome in answers.results.items():
                results[batch[position]] = outcome
            remaining = [i for i in batch if i not in results]
            if remaining and self.kernel is not None:
                reason = "no result came back (did the notebook replace the grader's helpers?)"
                break
        else:
            reason = ""
        for i in remaining:
            results[i] = (None, reason)
        return [results[i] for i in range(len(cases))]


# ------------------------------------------------------------------ judging


def judge(
    planned: Planned,
    answers: list[tuple[Any, str | None]],
    read: Callable[[Any], Any] = values.loads,
) -> CheckOutcome:
    """Compare the student's answers for one check with the expected values, here.

    ``answers``: ``(result, error)`` per case, a result as JSON text from the kernel, which
    ``read`` decodes (``validate`` hands over values it computed itself, with
    ``read=values.roundtrip``: the same values without the text in between).
    """
    check = planned.check
    passed = 0
    messages: list[str] = []
    details: list[str] = []
    diagnoses: list[str] = []
    shown = ""
    for index, (text, error) in enumerate(answers):
        found: list[str] = []
        if error is None:
            error, detail, found = _judge_case(planned, index, text, read)
            if detail and len(details) < 3:
                details.append(detail[:MAX_MESSAGE])
        if error is None:
            passed += 1
            continue
        if len(messages) < 3:
            messages.append(error[:MAX_MESSAGE])
        if not planned.hidden and not shown:
            shown = diagnose.inputs_text(values.roundtrip(planned.inputs[index]))
        diagnoses += [d for d in found if d not in diagnoses]
    total = len(answers)
    return CheckOutcome(
        name=check.name,
        hidden=planned.hidden,
        points=check.points,
        score=check.points * passed / total if total else 0.0,
        cases=total,
        passed=passed,
        seed=planned.seed,
        compare=check.compare if check.property is None else "property",
        rtol=check.rtol,
        atol=check.atol,
        hint=check.hint,
        messages=messages,
        diagnoses=diagnoses,
        inputs=shown,
        details=details,
    )


def _judge_case(
    planned: Planned, index: int, text: Any, read: Callable[[Any], Any] = values.loads
) -> tuple[str | None, str, list]:
    """``(message or None, the full message a hidden check keeps from the student, diagnoses)``."""
    if text is None:
        return "no result came back", "", []
    try:
        got = read(text)
    except values.EncodingError as exc:
        return f"returned data the grader cannot read ({exc})", "", []
    check = planned.check
    expected = planned.expected[index]
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            if check.property is not None:
                message = same_structure(expected, got)
                if message is None:
                    message = check.property(values.roundtrip(planned.inputs[index]), got)
                message = None if message is None else str(message)
            else:
                name = check.compare if check.compare in COMPARISONS else "allclose"
                message = compare(name, expected, got, check.rtol, check.atol)
    except Exception as exc:  # odd data a comparison or property did not foresee
        return (
            f"the result could not be checked ({type(exc).__name__}: {exc})"[:MAX_MESSAGE],
            "",
            [],
        )
    if message is None:
        return None, "", []
    found = diagnose.grader_diagnoses(planned, index, got)
    if planned.hidden and check.property is None:
        return diagnose.hidden_message(check, expected, got, message), message, found
    return message, "", found


# ------------------------------------------------------------------ one submission, a batch


def grade_one(
    submission: Submission, sets: dict[str, ExerciseSet], sandbox: Sandbox, batch_seed: int
) -> Result:
    """Grade one submission; every failure of the submission is reported in the result."""
    started = time.monotonic()
    result = Result(submission.id, submission.source, "graded")
    try:
        _grade_into(result, submission, sets, sandbox, batch_seed)
    except GraderError as exc:
        result.status, result.message = "error", str(exc)
    except Exception as exc:  # a bug of the grader: report it, keep the batch going
        result.status = "error"
        result.message = f"internal error: {type(exc).__name__}: {exc}"
        result.message += "\n" + "".join(traceback.format_exception(exc))[-2000:]
    result.seconds = time.monotonic() - started
    return result


def _grade_into(
    result: Result,
    submission: Submission,
    sets: dict[str, ExerciseSet],
    sandbox: Sandbox,
    batch_seed: int,
) -> None:
    if submission.kind:  # a row for a file that is not graded (not a notebook, a duplicate)
        result.status, result.message = submission.kind, f"{submission.source} {submission.error}."
        return
    if submission.data is None:
        result.status, result.message = "unreadable", f"{submission.source} {submission.error}."
        return
    try:
        notebook = parse_notebook(submission.data, submission.source)
    except NotebookError as exc:
        result.status, result.message = "unreadable", str(exc)
        return
    name, how = identify(notebook, sets)
    if name is None:
        known = ", ".join(sorted(sets)) or "none"
        result.status = "unknown set"
        result.message = (
            "this notebook does not answer a known exercise set (no motionlib.exercise_set "
            f"metadata and no matching functions); known sets: {known}."
        )
        return
    exercise_set = sets[name]
    result.exercise_set, result.title, result.identified_by = name, exercise_set.title, how
    result.max_score = exercise_set.points
    result.seed = student_seed(batch_seed, submission.id)
    planned = plan(exercise_set, result.seed)
    run = Run(sandbox, list(notebook.code_cells), exercise_set.modules)
    try:
        outcomes: dict[str, list[CheckOutcome]] = {n: [] for n in exercise_set.exercises}
        for exercise in exercise_set.exercises.values():
            mine = [p for p in planned if p.exercise is exercise]
            cases = [inputs for p in mine for inputs in p.inputs]
            answers = run.call(exercise.name, cases)
            start = 0
            for p in mine:
                outcomes[exercise.name].append(judge(p, answers[start : start + len(p.inputs)]))
                start += len(p.inputs)
    finally:
        run.close()
    result.exercises = [
        ExerciseOutcome(
            n,
            exercise_set.exercises[n].points,
            checks,
            redefined.notebook_note(notebook.code_cells, n) or "",
            [m.diagnosis for m in exercise_set.exercises[n].mistakes],
        )
        for n, checks in outcomes.items()
    ]
    result.cells = _listed_cells(
        [
            run.outcomes.get(
                c.index, CellOutcome(c.index, "skipped", "not run: grading gave up first")
            )
            for c in notebook.code_cells
        ]
    )
    result.restarts = max(run.starts - 1, 0)
    if run.gave_up:
        result.message = run.gave_up
    if len(result.cells) < len(notebook.code_cells):
        cut = f"the report lists {len(result.cells)} of the notebook's {len(notebook.code_cells):,} code cells (cut)"
        result.message = f"{result.message}; {cut}" if result.message else cut


def _listed_cells(cells: list[CellOutcome]) -> list[CellOutcome]:
    """All cells, or for a huge notebook the first :data:`MAX_CELLS_LISTED` troubled ones
    (so that the reports of one submission stay small)."""
    if len(cells) <= MAX_CELLS_LISTED:
        return cells
    troubled = [c for c in cells if c.status != "ok"]
    return troubled[:MAX_CELLS_LISTED]


def _private_paths(
    sets: dict[str, ExerciseSet], submissions: list[Submission], out: str | Path | None
) -> list[Path]:
    """What a kernel must not open: the solutions' folders, the submissions, the reports."""
    paths = {Path(s.path).resolve().parent for s in sets.values()}
    paths |= {Path(s.source).resolve() for s in submissions if s.source}
    if out is not None:
        paths.add(Path(out).resolve())
    return sorted(paths)


@dataclass
class Batch:
    """A graded batch: the results in submission order and what the reports record."""

    results: list[Result]
    seed: int
    sandbox: str
    sandbox_note: str
    limits: Limits
    seconds: float


def grade_all(
    submissions: list[Submission],
    sets: dict[str, ExerciseSet],
    limits: Limits,
    jobs: int = 2,
    seed: int = 0,
    sandbox_mode: str = "auto",
    progress: Callable[[int, int, Result], None] | None = None,
    out: str | Path | None = None,
) -> Batch:
    """Grade ``submissions`` with ``jobs`` kernels at a time.

    Raises :class:`~motionlib.grading.kernel.SandboxUnavailable` when no acceptable sandbox
    starts, or when the ``uid`` sandbox's kernels could open the solutions, a submission or
    the output folder ``out`` (see :meth:`Sandbox.require_private`).
    """
    started = time.monotonic()
    sandbox = Sandbox(limits, sandbox_mode)
    try:
        sandbox.require_private(_private_paths(sets, submissions, out))
    except BaseException:
        sandbox.close()
        raise
    done = 0
    lock = threading.Lock()

    def one(submission: Submission) -> Result:
        nonlocal done
        result = grade_one(submission, sets, sandbox, seed)
        with lock:
            done += 1
            if progress:
                progress(done, len(submissions), result)
        return result

    pool = ThreadPoolExecutor(max_workers=max(1, jobs))
    try:
        results = list(pool.map(one, submissions))
    except BaseException:
        # Ctrl-C: drop the submissions not started; those running end within their limits.
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    finally:
        pool.shutdown(wait=True)
        sandbox.close()
    return Batch(results, seed, sandbox.mode, sandbox.reason, limits, time.monotonic() - started)
