"""The grader parses student code from several threads at once and always gets the same tree."""

import ast
import threading

from motionlib.grading._parse import parse
from motionlib.grading.redefined import _definition

# A deep expression: the kind of source that made CPython 3.11's parser fail across threads.
DEEP = "def lerp(p0, p1, u):\n    return " + "(" * 150 + "u" + ")" * 150 + "\n" + "x = 1\n" * 50


def test_parse_from_many_threads_gives_one_answer():
    expected = ast.dump(ast.parse(DEEP))
    results, errors = [], []

    def work():
        try:
            for _ in range(40):
                results.append(ast.dump(parse(DEEP)))
                results.append(_definition(DEEP, "lerp") is not None)
        except Exception as exc:  # the failure this guards against is a SystemError
            errors.append(exc)

    threads = [threading.Thread(target=work) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert results.count(expected) == 8 * 40 and results.count(True) == 8 * 40


def test_a_collision_with_another_threads_parse_is_retried(monkeypatch):
    calls = []
    real = ast.parse

    def flaky(source, *args, **kwargs):
        calls.append(source)
        if len(calls) <= 2:
            raise SystemError("AST constructor recursion depth mismatch (before=42, after=53)")
        return real(source, *args, **kwargs)

    monkeypatch.setattr(ast, "parse", flaky)
    assert ast.dump(parse("x = 1")) == ast.dump(real("x = 1"))
    assert len(calls) == 3


def test_a_parse_that_keeps_colliding_costs_only_the_redefinition_note(monkeypatch):
    def always(source, *args, **kwargs):
        raise SystemError("AST constructor recursion depth mismatch")

    monkeypatch.setattr(ast, "parse", always)
    assert _definition(DEEP, "lerp") is None
