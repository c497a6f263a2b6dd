"""Every declared mistake of every course set, handed in, is named in that student's feedback.md.

Round k of a set answers each exercise with its k-th declared mistake (the reference where an
exercise has fewer), so that a handful of submissions per set covers every mistake. The graded
kernels here may import all of motionlib: the mistakes are the instructor's code, written beside
checks that use the library; what the graded kernel may import is tested in
tests/test_grading_sandbox.py.
"""

import dataclasses
import re
from pathlib import Path

import nbformat
import pytest

from motionlib.grading.grader import grade_all
from motionlib.grading.kernel import Limits
from motionlib.grading.library import SUBPACKAGES
from motionlib.grading.notebook import load_sets
from motionlib.grading.reports import write_reports
from motionlib.grading.submissions import Submission

ROOT = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.slow
MARKDOWN_ESCAPE = re.compile(r"\\([\\`*_{}\[\]<>|#])")

ANSWER = """from motionlib.grading import spec as _spec

_namespace = dict(globals())
exec({answers!r}, _namespace)  # every reference: a mistake may call another exercise's answer
with _spec.collecting() as _declared:
    exec({checks!r}, _namespace)
{name} = next(e for e in _declared if e.name == {name!r}).mutants[{index}].function
"""


def _cells_by_exercise(nb):
    """{exercise: (answer cell, checks cell source)} of a solutions notebook."""
    found, current = {}, None
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        if "answer" in tags:
            current = cell.metadata["motionlib"]["exercise"]
            found[current] = [cell, ""]
        elif "checks" in tags and current is not None:
            found[current][1] += cell.source + "\n"
    return found


def _rounds(exercise_set):
    """Submissions answering with mistakes, and {submission id: {exercise: diagnosis}}."""
    diagnosed = {
        name: [i for i, m in enumerate(e.mutants) if m.diagnosis]
        for name, e in exercise_set.exercises.items()
    }
    rounds = max(len(d) for d in diagnosed.values())
    submissions, wanted = [], {}
    for k in range(rounds):
        nb = nbformat.reads(exercise_set.path.read_text(), as_version=4)
        cells = _cells_by_exercise(nb)
        answers = "\n\n".join(cell.source for cell, _ in cells.values())
        sid = f"{exercise_set.name}-round{k}"
        wanted[sid] = {}
        for name, indices in diagnosed.items():
            if k >= len(indices):
                continue
            cell, checks = cells[name]
            cell.source = ANSWER.format(answers=answers, checks=checks, name=name, index=indices[k])
            wanted[sid][name] = exercise_set.exercises[name].mutants[indices[k]].diagnosis
        submissions.append(Submission(sid, sid, nbformat.writes(nb).encode()))
    return submissions, wanted


@pytest.fixture(scope="module")
def course_sets():
    sets = load_sets(ROOT / "solutions")
    return {n: dataclasses.replace(s, modules=tuple(SUBPACKAGES)) for n, s in sets.items()}


def test_every_declared_mistake_is_named_in_feedback_md(course_sets, tmp_path):
    submissions, wanted = [], {}
    for exercise_set in course_sets.values():
        more, expected = _rounds(exercise_set)
        submissions += more
        wanted.update(expected)
    assert sum(len(w) for w in wanted.values()) >= 3 * sum(
        len(s.exercises) for s in course_sets.values()
    )
    batch = grade_all(submissions, course_sets, Limits(call_timeout=30.0), jobs=2)
    write_reports(batch, tmp_path)
    missing = []
    for result in batch.results:
        assert result.status == "graded", (result.id, result.message)
        text = (tmp_path / "students" / result.id / "feedback.md").read_text()
        text = MARKDOWN_ESCAPE.sub(r"\1", text)  # feedback.md escapes [, ], *, _ and the like
        for exercise, diagnosis in wanted[result.id].items():
            if diagnosis not in text:
                missing.append(f"{result.id} {exercise}: {diagnosis}")
    assert not missing, "\n".join(missing)
