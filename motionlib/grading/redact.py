"""What a student may read about a hidden check: never its inputs or expected values.

The grader's messages about a failed case are written for the instructor (``grading.json``
keeps them whole): "expected 0.5 at index 3, got 0.7" names an expected value, a property's
message may quote the inputs, and the student's own exception text or returned string can echo
the hidden inputs back. For a hidden check the reports a student reads (``feedback.md``,
``results.json``, Gradescope's output) show instead

- the grader's own messages that carry no value ("not implemented yet", "took longer than
  10 s (interrupted)", "not run: ...", "no result came back", the kernel's end);
- an exception as its type and the student's line, without its text
  ("raised TypeError (in lerp, line 4)");
- a wrong shape or dtype as the comparison says it ("expected shape (3,), got (2,)": shapes
  follow from the statement, not from the drawn values);
- anything else as one sentence that says what kind of failure it was, with no value.
"""

from __future__ import annotations

import re

from .grader import CheckOutcome

#: Messages of the grader itself, free of inputs and values, shown as they are.
VALUE_FREE = (
    "not implemented yet",
    "took longer than ",
    "not run: ",
    "no result came back",
    "no function named ",
    "returned more than ",
    "the kernel ",
    "printed more than ",
    "did not stop within ",
    "stopped after repeated calls",
    "sent a message larger than ",
)
#: Comparison messages about the result's kind or shape only, shown as they are.
SHAPE_ONLY = tuple(
    re.compile(pattern)
    for pattern in (
        r"expected shape \([\d, ]*\), got \([\d, ]*\)",
        r"expected floats, got dtype [\w<>|]+",
        r"expected a single number, got an array of shape \([\d, ]*\)",
        r"returned None(; expected (a single number|an array of shape \([\d, ]*\)))?",
        r"expected \d+ items, got \d+",
        r"expected dtype \w+, got dtype \w+",
    )
)
PREFIX = re.compile(r"^((item \d+|\['[A-Za-z_][\w]*'\]): )+")
RAISED = re.compile(r"^raised ([A-Za-z_][\w.]*)")
WHERE = re.compile(r"\((in [A-Za-z_][\w.<>]*, line \d+)\)$")

WRONG_VALUE = "wrong values (a hidden check does not show its inputs or expected values)"
WRONG_PROPERTY = (
    "the result does not have the property this hidden check tests (its inputs are not shown)"
)
WRONG_KIND = "the result is not of the kind expected (a hidden check does not show its values)"


def hidden_message(message: str, is_property: bool = False) -> str:
    """``message`` about a failed case of a hidden check, without inputs or values."""
    text = " ".join(str(message).split())
    if text.startswith(VALUE_FREE):
        return text
    raised = RAISED.match(text)
    if raised:
        where = WHERE.search(text)
        return f"raised {raised.group(1)}" + (f" ({where.group(1)})" if where else "")
    prefix = PREFIX.match(text)
    head, rest = (prefix.group(0), text[prefix.end() :]) if prefix else ("", text)
    if any(pattern.fullmatch(rest) for pattern in SHAPE_ONLY):
        return head + rest
    if is_property:
        return WRONG_PROPERTY
    if rest.startswith(("returned ", "expected a ", "expected an ", "the result could not")):
        return WRONG_KIND
    return WRONG_VALUE


def student_summary(check: CheckOutcome) -> str:
    """What the student reads for ``check``: its summary, redacted when the check is hidden."""
    if not check.hidden or check.passed == check.cases:
        return check.summary
    first = check.messages[0] if check.messages else "failed"
    first = hidden_message(first, check.compare == "property")
    if check.cases == 1:
        return first
    return f"{check.cases - check.passed} of {check.cases} cases failed; first: {first}"
