"""The authoring API: how a solutions notebook declares the checks of its exercises.

A ``checks`` cell of ``solutions/NN_topic.ipynb`` calls :func:`exercise` once per exercise::

    from motionlib.grading.spec import case, exercise, generated, mistake, variant

    def random_segment(rng):                 # rng: a seeded numpy Generator
        return dict(p0=rng.normal(size=3), p1=rng.normal(size=3), u=rng.uniform())

    def added_offset(p0, p1, u):             # a usual mistake, same signature as the answer
        return p0 + u * p1

    def blended(p0, p1, u):                  # another correct answer
        return (1 - u) * p0 + u * p1

    exercise(
        "lerp",
        kind="warm-up",                      # "warm-up" | "derive" | "debug" | "build"
        lesson="01_interpolation.ipynb#Linear interpolation",
        public=[case("starts at p0", dict(p0=[0.0, 0.0], p1=[2.0, 1.0], u=0.0), hint="...")],
        hidden=[generated("random 3-D segments", random_segment, count=20, points=2)],
        mutants=[mistake(added_offset, "This is what you get when p1 is added to p0 "
                                       "instead of the difference p1 - p0.")],
        variants=[variant(blended, "(1 - u) p0 + u p1 is the same line.")],
        library="from motionlib.curves import Polyline\\nreturn ...",
    )

The expected value of every case is the reference function (the exercise's ``answer`` cell)
applied to the case's inputs, computed in the grader's process. A check passes a case when the
comparison named by ``compare`` (see :mod:`motionlib.grading.compare`) accepts the student's
result within ``rtol``/``atol``, or, for a hidden check with a ``property``, when
``property(inputs, result)`` returns ``None``. A generated check earns its points in proportion
to the cases it passes.

Public checks ship to students as plain data, so they cannot carry a ``property``; a public
``generated`` check is expanded once, with its own fixed ``seed``, when the exercises are
released.

A :func:`mistake` pairs a usual wrong answer with a diagnosis sentence that ``check()`` and the
grader show to a student whose failing result agrees with it; a :func:`variant` is another correct
answer that ``motionlib validate`` proves gets full marks; ``library`` is the body of an answer that
merely calls motionlib's own implementation, which ``validate`` proves earns nothing.
"""

from __future__ import annotations

import builtins
import contextlib
import hashlib
import math
import textwrap
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import values
from .compare import COMPARISONS

#: Default tolerances of a check: :math:`|g - e| \le \mathrm{atol} + \mathrm{rtol}\,|e|`.
DEFAULT_RTOL = 1e-7
DEFAULT_ATOL = 1e-9
#: Most cases one generated check may ask for.
MAX_COUNT = 1000

Inputs = dict[str, Any]
Generator = Callable[[np.random.Generator], Inputs]
Property = Callable[[Inputs, Any], "str | None"]


@dataclass(frozen=True)
class Check:
    """One check of an exercise: fixed inputs (:func:`case`) or an input generator
    (:func:`generated`), its points, tolerance, comparison and hint."""

    name: str
    points: float
    inputs: Inputs | None = None
    generator: Generator | None = None
    count: int = 1
    rtol: float = DEFAULT_RTOL
    atol: float = DEFAULT_ATOL
    compare: str = "allclose"
    hint: str = ""
    property: Property | None = None
    seed: int = 0

    def __repr__(self) -> str:
        kind = f"generated x{self.count}" if self.generator else "case"
        return f"<check {self.name!r}: {kind}, {self.points:g} points, compare={self.compare!r}>"

    @builtins.property  # the field above is named ``property``, as the keyword of case()
    def is_generated(self) -> bool:
        return self.generator is not None

    def cases(self, seed: int | None = None) -> list[Inputs]:
        """The inputs of every case: the fixed ones, or ``count`` drawn with ``seed``.

        ``seed`` defaults to the check's own ``seed`` (what release uses for public checks).
        """
        if self.generator is None:
            assert self.inputs is not None
            return [values.roundtrip(self.inputs)]
        rng = np.random.default_rng(self.seed if seed is None else seed)
        return [
            _require_plain_inputs(
                self.generator(rng), f"the generator of check {self.name!r} (case {i})"
            )
            for i in range(self.count)
        ]


#: The kinds of exercise a course set uses (issue 11): formula given, conditions given, buggy code
#: given, or a piece of animation composed of earlier functions.
KINDS = ("warm-up", "derive", "debug", "build")
#: Longest diagnosis or reason, in characters: one sentence, not a lecture.
MAX_SENTENCE = 400


@dataclass(frozen=True)
class _Answer:
    """A function with the reference's signature, called as the function itself: usable
    wherever a mutant or variant function is."""

    function: Callable[..., Any] = field(compare=False)

    #: What an unnamed function is called.
    _unnamed = "an answer"

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.function(*args, **kwargs)

    @builtins.property
    def __name__(self) -> str:  # type: ignore[override]
        return getattr(self.function, "__name__", self._unnamed)

    @builtins.property
    def name(self) -> str:
        """The function's name (what ``validate`` reports)."""
        return self.__name__


@dataclass(frozen=True)
class Mistake(_Answer):
    """A usual wrong answer (same signature as the reference) and the sentence that names it.

    Calling a ``Mistake`` calls its function, so it can be used wherever a mutant function is.
    ``diagnosis`` is ``""`` for a plain function given in ``mutants=`` (no diagnosis).
    """

    diagnosis: str = ""
    _unnamed = "a mutant"

    def __repr__(self) -> str:
        return f"<mistake {self.name}: {self.diagnosis!r}>"


@dataclass(frozen=True)
class Variant(_Answer):
    """Another correct answer (same signature as the reference) and why it is correct."""

    reason: str = ""
    _unnamed = "a variant"

    def __repr__(self) -> str:
        return f"<variant {self.name}: {self.reason!r}>"


def _sentence(text: Any, what: str) -> str:
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"{what} must be a non-empty sentence (a string); got {text!r}.")
    text = " ".join(text.split())
    if len(text) > MAX_SENTENCE:
        raise ValueError(
            f"{what} must be one sentence of at most {MAX_SENTENCE} characters; "
            f"got {len(text)} characters."
        )
    return text


def _function_name(func: Any) -> str:
    return getattr(func, "__name__", type(func).__name__)


def mistake(func: Callable[..., Any], diagnosis: str) -> Mistake:
    """A usual mistake: a wrong answer ``func`` and the ``diagnosis`` that names it.

    Parameters
    ----------
    func : callable
        The wrong answer, with the same signature as the reference.
    diagnosis : str
        One sentence naming the mistake ("This is what you get when the end keys are duplicated
        instead of reflected."). Shown to a student whose failing result agrees with ``func``'s
        result on a failed check's inputs, within that check's tolerance. It must not give the
        answer away: ``validate`` rejects one that contains a number of a public expected value
        or code of the reference.
    """
    if isinstance(func, (Mistake, Variant)) or not callable(func):
        raise ValueError(
            f"mistake() needs the wrong answer as a function; got {type(func).__name__}."
        )
    return Mistake(func, _sentence(diagnosis, f"the diagnosis of mistake {_function_name(func)}"))


def variant(func: Callable[..., Any], reason: str) -> Variant:
    """Another correct answer ``func``, which ``validate`` proves gets full marks.

    Parameters
    ----------
    func : callable
        The other answer, with the same signature as the reference (typed ten-digit weights,
        another valid algorithm).
    reason : str
        One sentence saying why it is correct and how it differs from the reference.
    """
    if isinstance(func, (Mistake, Variant)) or not callable(func):
        raise ValueError(
            f"variant() needs the other answer as a function; got {type(func).__name__}."
        )
    return Variant(func, _sentence(reason, f"the reason of variant {_function_name(func)}"))


@dataclass(frozen=True)
class Exercise:
    """An exercise: the function ``name`` students write, with its public and hidden checks.

    ``mutants`` holds every declared wrong answer as a :class:`Mistake` (a plain function given
    in ``mutants=`` becomes one with an empty diagnosis); ``mistakes`` only the diagnosed ones.
    """

    name: str
    public: tuple[Check, ...] = ()
    hidden: tuple[Check, ...] = ()
    mutants: tuple[Mistake, ...] = field(default=(), compare=False)
    kind: str | None = None
    lesson: str | None = None
    variants: tuple[Variant, ...] = field(default=(), compare=False)
    library: str | None = None

    def __repr__(self) -> str:
        return (
            f"<exercise {self.name!r}: {len(self.public)} public checks "
            f"({self.public_points:g} points), {len(self.hidden)} hidden checks "
            f"({self.hidden_points:g} points)>"
        )

    @property
    def checks(self) -> tuple[Check, ...]:
        return self.public + self.hidden

    @property
    def mistakes(self) -> tuple[Mistake, ...]:
        """The mutants that carry a diagnosis."""
        return tuple(m for m in self.mutants if m.diagnosis)

    @property
    def points(self) -> float:
        return sum(check.points for check in self.checks)

    @property
    def public_points(self) -> float:
        return sum(check.points for check in self.public)

    @property
    def hidden_points(self) -> float:
        return sum(check.points for check in self.hidden)


def _require_name(name: Any, what: str) -> str:
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"{what} must be a non-empty string; got {name!r}.")
    return name


def _require_plain_inputs(inputs: Any, what: str) -> Inputs:
    """``inputs`` as the kernel gets them (:func:`values.roundtrip`), or a ValueError saying
    what in them is not plain data (or is nested too deeply, or too large, to travel)."""
    if not isinstance(inputs, dict) or not all(isinstance(k, str) for k in inputs):
        raise ValueError(
            f"{what} must give a dict of keyword arguments; got {type(inputs).__name__}."
        )
    try:
        plain = values.roundtrip(inputs)
        unsupported = _find_unsupported(plain)
    except values.EncodingError as exc:
        unsupported = str(exc)
    if unsupported:
        raise ValueError(
            f"{what} must hold only plain data (numbers, strings, lists, dicts, numpy arrays); "
            f"found {unsupported}."
        )
    return plain


def _find_unsupported(data: Any) -> str | None:
    """The type name of the first value without a plain form in ``data`` (decoded values)."""
    if isinstance(data, values.Unsupported):
        return data.type_name
    if isinstance(data, list):
        return next((found for item in data if (found := _find_unsupported(item))), None)
    if isinstance(data, dict):
        return next((f for item in data.values() if (f := _find_unsupported(item))), None)
    return None


def _check_options(
    name: str, points: Any, rtol: Any, atol: Any, compare: str, hint: Any, prop: Any
) -> float:
    if isinstance(points, bool) or not isinstance(points, (int, float)):
        raise ValueError(f"points of check {name!r} must be a number; got {points!r}.")
    if not math.isfinite(points) or points <= 0:
        raise ValueError(f"points of check {name!r} must be positive; got {points!r}.")
    for label, tolerance in (("rtol", rtol), ("atol", atol)):
        if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)):
            raise ValueError(f"{label} of check {name!r} must be a number; got {tolerance!r}.")
        if not math.isfinite(tolerance) or tolerance < 0:
            raise ValueError(f"{label} of check {name!r} must be >= 0; got {tolerance!r}.")
    if compare not in COMPARISONS:
        known = ", ".join(sorted(COMPARISONS))
        raise ValueError(f"compare of check {name!r} must be one of {known}; got {compare!r}.")
    if not isinstance(hint, str):
        raise ValueError(f"hint of check {name!r} must be a string; got {type(hint).__name__}.")
    if prop is not None and not callable(prop):
        raise ValueError(f"property of check {name!r} must be callable(inputs, result).")
    return float(points)


def case(
    name: str,
    inputs: Inputs,
    *,
    points: float = 1,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    compare: str = "allclose",
    hint: str = "",
    property: Property | None = None,
) -> Check:
    """A check on fixed inputs: the function is called as ``f(**inputs)``.

    Parameters
    ----------
    name : str
        What the check shows the student ("starts at p0").
    inputs : dict
        Keyword arguments, plain data only (numbers, strings, lists, dicts, numpy arrays).
    points : float
        What the check is worth.
    rtol, atol : float
        Tolerance of the comparison.
    compare : str
        A name in :data:`motionlib.grading.compare.COMPARISONS`.
    hint : str
        Shown to the student when the check fails.
    property : callable, optional
        Hidden checks only: ``property(inputs, result)`` returns a message when ``result`` is
        wrong, ``None`` when it is right; replaces the comparison with the reference.
    """
    _require_name(name, "the name of a check")
    points = _check_options(name, points, rtol, atol, compare, hint, property)
    plain = _require_plain_inputs(inputs, f"the inputs of check {name!r}")
    return Check(
        name, points, inputs=plain, rtol=float(rtol), atol=float(atol),
        compare=compare, hint=hint, property=property,
    )  # fmt: skip


def generated(
    name: str,
    generator: Generator,
    *,
    count: int = 10,
    points: float = 1,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    compare: str = "allclose",
    hint: str = "",
    property: Property | None = None,
    seed: int = 0,
) -> Check:
    """A check on ``count`` cases drawn by ``generator(rng)`` (a seeded numpy ``Generator``).

    Hidden generated checks draw with a seed recorded per student (a re-run gives the same
    inputs); a public one draws with ``seed`` once, at release. Points are earned in proportion
    to the cases passed. Other parameters as in :func:`case`.
    """
    _require_name(name, "the name of a check")
    points = _check_options(name, points, rtol, atol, compare, hint, property)
    if not callable(generator):
        raise ValueError(f"the generator of check {name!r} must be callable(rng).")
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_COUNT:
        raise ValueError(f"count of check {name!r} must be an integer in [1, {MAX_COUNT}].")
    return Check(
        name, points, generator=generator, count=count, rtol=float(rtol), atol=float(atol),
        compare=compare, hint=hint, property=property, seed=int(seed),
    )  # fmt: skip


# Where exercise() puts what it declares: the kernel's registry, or a loader's collection.
REGISTRY: dict[str, Exercise] = {}
_collections: list[list[Exercise]] = []


@contextlib.contextmanager
def collecting() -> Iterator[list[Exercise]]:
    """Collect the exercises declared inside the block (the notebook loader uses this)."""
    declared: list[Exercise] = []
    _collections.append(declared)
    try:
        yield declared
    finally:
        _collections.remove(declared)


def _lesson(lesson: Any, name: str) -> str | None:
    if lesson is None:
        return None
    if not isinstance(lesson, str):
        raise ValueError(
            f"lesson of {name!r} must be a string 'NN_topic.ipynb#Heading'; got {lesson!r}."
        )
    file, hash_sign, anchor = lesson.partition("#")
    if not file.endswith(".ipynb") or "/" in file or not hash_sign or not anchor.strip():
        raise ValueError(
            f"lesson of {name!r} must name a lesson notebook and a heading, as "
            f"'01_interpolation.ipynb#Catmull-Rom'; got {lesson!r}."
        )
    return f"{file}#{anchor.strip()}"


def _library(library: Any, name: str) -> str | None:
    if library is None:
        return None
    if not isinstance(library, str) or not library.strip():
        raise ValueError(
            f"library of {name!r} must be the body (Python statements) of an answer that calls "
            f"motionlib; got {library!r}."
        )
    body = textwrap.dedent(library).strip("\n")
    try:
        compile("def _library_answer():\n" + textwrap.indent(body, "    "), "<library>", "exec")
    except SyntaxError as exc:
        raise ValueError(
            f"library of {name!r} must be valid Python statements (a function body); "
            f"line {exc.lineno}: {exc.msg}."
        ) from None
    return body


def _mutants(mutants: Sequence[Any], name: str) -> tuple[Mistake, ...]:
    wrapped = []
    for item in mutants:
        if isinstance(item, Variant):
            raise ValueError(
                f"mutants of {name!r} are wrong answers; variant {item.name} is a correct one "
                "and belongs in variants=."
            )
        if isinstance(item, Mistake):
            wrapped.append(item)
        elif callable(item):
            wrapped.append(Mistake(item, ""))
        else:
            raise ValueError(
                f"mutants of {name!r} must be mistake(function, diagnosis) or functions; "
                f"got {type(item).__name__}."
            )
    diagnoses = [m.diagnosis for m in wrapped if m.diagnosis]
    repeated = sorted({d for d in diagnoses if diagnoses.count(d) > 1})
    if repeated:
        raise ValueError(
            f"each mistake of {name!r} needs its own diagnosis; repeated: {repeated[0]!r}."
        )
    return tuple(wrapped)


def _variants(variants: Sequence[Any], name: str) -> tuple[Variant, ...]:
    for item in variants:
        if not isinstance(item, Variant):
            raise ValueError(
                f"variants of {name!r} must be made with variant(function, reason); "
                f"got {type(item).__name__}."
            )
    return tuple(variants)


def exercise(
    name: str,
    *,
    kind: str | None = None,
    lesson: str | None = None,
    public: Sequence[Check] = (),
    hidden: Sequence[Check] = (),
    mutants: Sequence[Mistake | Callable[..., Any]] = (),
    variants: Sequence[Variant] = (),
    library: str | None = None,
) -> Exercise:
    """Declare the checks of the exercise whose function is ``name``.

    Parameters
    ----------
    name : str
        The function the student writes (the ``answer`` cell's exercise).
    kind : {"warm-up", "derive", "debug", "build"}, optional
        What the exercise asks: write a given formula, derive it from conditions, fix buggy
        code, or compose functions into a piece of animation. Required in the course's sets
        (``validate`` checks it).
    lesson : str, optional
        The lesson section the exercise needs, ``"NN_topic.ipynb#Heading"``. Required in the
        course's sets.
    public : list of Check
        Run by ``check(name)`` in the student's kernel and again by the grader.
    hidden : list of Check
        Run only by the grader, on inputs randomized per student.
    mutants : list of Mistake or callable
        Usual mistakes, made with :func:`mistake` (a wrong answer and its diagnosis), with the
        same signature as the reference. ``motionlib validate`` proves that each hidden check
        fails at least one of them. A plain function is accepted (no diagnosis).
    variants : list of Variant
        Other correct answers, made with :func:`variant`; ``validate`` proves each gets full
        marks.
    library : str, optional
        The body (statements, may ``import`` and ``return``) of an answer that merely calls
        motionlib's own implementation; ``validate`` proves it earns 0 points in the graded
        kernel. Omit when motionlib has no equivalent.
    """
    _require_name(name, "the name of an exercise")
    if not name.isidentifier():
        raise ValueError(f"the name of an exercise must be a Python identifier; got {name!r}.")
    if kind is not None and kind not in KINDS:
        raise ValueError(f"kind of {name!r} must be one of {', '.join(KINDS)}; got {kind!r}.")
    lesson = _lesson(lesson, name)
    library = _library(library, name)
    for label, given in (("public", public), ("hidden", hidden), ("mutants", mutants),
                         ("variants", variants)):  # fmt: skip
        if isinstance(given, (str, bytes)) or not isinstance(given, Sequence):
            raise ValueError(f"{label} of {name!r} must be a list; got {type(given).__name__}.")
    public, hidden = tuple(public), tuple(hidden)
    for label, checks in (("public", public), ("hidden", hidden)):
        for check in checks:
            if not isinstance(check, Check):
                raise ValueError(
                    f"{label} checks of {name!r} must be made with case() or generated(); "
                    f"got {type(check).__name__}."
                )
    for check in public:
        if check.property is not None:
            raise ValueError(
                f"public check {check.name!r} of {name!r} has a property; public checks ship to "
                "students as plain data, so a property check must be hidden."
            )
    names = [check.name for check in public + hidden]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"check names of {name!r} must be unique; repeated: {repeated}.")
    if not public + hidden:
        raise ValueError(f"exercise {name!r} needs at least one check.")
    declared = Exercise(
        name, public, hidden, _mutants(mutants, name), kind=kind, lesson=lesson,
        variants=_variants(variants, name), library=library,
    )  # fmt: skip
    if _collections:
        _collections[-1].append(declared)
    else:
        REGISTRY[name] = declared
    return declared


def case_seed(student_seed: int, exercise_name: str, check_name: str) -> int:
    """The seed of one hidden generated check for one student: a stable hash of the three."""
    text = f"{student_seed}/{exercise_name}/{check_name}".encode()
    return int.from_bytes(hashlib.sha256(text).digest()[:8], "little") >> 1
