"""The authoring side of the grader: plain-data codec, comparisons, spec, loader, release, check()."""

from __future__ import annotations

import base64
import contextlib
import io
import json
import pickle
import zipfile
from pathlib import Path

import nbformat
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from motionlib.grading import compare, spec, values
from motionlib.grading import student as checker_module
from motionlib.grading.notebook import NotebookError, load_set, parse_notebook
from motionlib.grading.release import bundle_bytes, release, release_files, stub
from tools.nb import canonical, dumps

DEMO = Path(__file__).parent / "grading" / "demo" / "solutions"
BOUNDED = settings(max_examples=100, deadline=None)


# ---------------------------------------------------------------- values


plain = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**62), 2**62)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=8)
    | hnp.arrays(
        st.sampled_from([np.float64, np.int32, np.bool_, np.complex128, np.uint8]),
        hnp.array_shapes(min_dims=0, max_dims=3, max_side=4),
    ),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=5), inner, max_size=4)
    ),
    max_leaves=12,
)


def same(a, b):
    if isinstance(a, np.ndarray):
        return (
            isinstance(b, np.ndarray)
            and a.dtype == b.dtype
            and np.array_equal(a, b, equal_nan=True)
        )
    if isinstance(a, float):
        return isinstance(b, float) and (a == b or (np.isnan(a) and np.isnan(b)))
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(map(same, a, b))
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    return type(a) is type(b) and a == b


@BOUNDED
@given(plain)
def test_plain_data_survives_the_process_boundary(value):
    text = values.dumps(value)
    json.loads(text)  # standard JSON: no NaN tokens
    assert same(values.loads(text), value)


def test_non_plain_values_travel_as_their_type_name_only():
    class Sneaky:
        def __eq__(self, other):
            return True

    decoded = values.roundtrip({"a": Sneaky(), "b": (1, 2), "c": np.array(["x"]), "d": 1j})
    assert isinstance(decoded["a"], values.Unsupported) and "Sneaky" in decoded["a"].type_name
    assert decoded["b"] == [1, 2]
    assert "dtype <U1" in decoded["c"].type_name
    assert decoded["d"].type_name == "complex"
    # a subclass of float or list cannot pass for the real thing
    assert isinstance(values.roundtrip(type("F", (float,), {})(1.0)), values.Unsupported)


@pytest.mark.parametrize(
    "data, words",
    [
        ({"$npy": "not base64!"}, "base64"),
        ({"$npy": base64.b64encode(b"junk").decode()}, "could not be read"),
        ({"$float": "one"}, "not a float"),
        ({"a": 1, "b": 2}, "unexpected data"),
        ({"$pickle": "x"}, "unexpected data"),
    ],
)
def test_decode_rejects_anything_encode_cannot_write(data, words):
    with pytest.raises(values.EncodingError, match=words):
        values.decode(data)


def test_decode_never_unpickles_and_caps_sizes():
    buffer = io.BytesIO()
    np.save(buffer, np.array([{"x": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(values.EncodingError):
        values.decode({"$npy": base64.b64encode(buffer.getvalue()).decode()})
    evil = base64.b64encode(pickle.dumps(print)).decode()
    with pytest.raises(values.EncodingError):
        values.decode({"$npy": evil})
    buffer = io.BytesIO()
    np.save(buffer, np.zeros(values.MAX_ELEMENTS + 1, dtype=np.uint8))
    with pytest.raises(values.EncodingError, match="too large"):
        values.decode({"$npy": base64.b64encode(buffer.getvalue()).decode()})
    with pytest.raises(values.EncodingError, match="JSON"):
        values.loads("[" * 100_000)
    with pytest.raises(values.EncodingError, match="nested"):
        values.loads("[" * 40 + "]" * 40)
    with pytest.raises(values.EncodingError, match="JSON"):
        values.loads("NaN")


# ---------------------------------------------------------------- comparisons


@pytest.mark.parametrize(
    "expected, got, message",
    [
        (np.zeros(3), np.zeros(2), "expected shape (3,), got (2,)"),
        (
            np.zeros(3),
            values.roundtrip(np.array([None, 1, 2], dtype=object)),
            "expected floats, got dtype object",
        ),
        (np.zeros(3), [None, 1.0, 2.0], "expected floats, got dtype object"),
        (np.arange(6.0), np.array([0, 1, 2, 3, np.nan, 5.0]), "NaN at index 4; expected 4"),
        (np.zeros(3), None, "returned None"),
        (np.zeros(3), np.zeros(3, dtype=complex), "expected floats, got dtype complex128"),
        (np.zeros(3), np.zeros(3, dtype=bool), "expected floats, got dtype bool"),
        (np.zeros(3), "0 0 0", "returned the string '0 0 0'"),
        (np.zeros(3), [[0.0], [0.0, 1.0]], "ragged list"),
        (1.5, np.array([1.5]), "expected a single number, got an array of shape (1,)"),
        (np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.5, 3.0]), "expected 2 at index 1, got 2.5"),
        (np.zeros(3), values.Unsupported("FakeArray"), "object of type FakeArray"),
        ([np.zeros(2), 1.0], [np.zeros(2), 2.0], "item 1: expected 1, got 2"),
        ({"a": 1.0}, {"b": 1.0}, "expected a dict with keys ['a']"),
    ],
)
def test_allclose_says_what_is_wrong(expected, got, message):
    found = compare.compare("allclose", expected, got, 1e-9, 1e-12)
    assert found is not None and message in found


def test_allclose_accepts_lists_ints_and_expected_nan():
    assert compare.allclose(np.array([1.0, 2.0]), [1, 2], 1e-9, 0) is None
    assert compare.allclose(np.array([[1.0, 2.0]]), [[1.0, 2.0]], 1e-9, 0) is None
    assert compare.allclose(np.array([np.nan, 1.0]), np.array([np.nan, 1.0]), 1e-9, 0) is None
    assert "expected NaN at index 0" in compare.allclose(np.array([np.nan]), np.array([1.0]), 0, 0)


@BOUNDED
@given(
    hnp.arrays(np.float64, hnp.array_shapes(max_dims=2, max_side=5), elements=st.floats(-1e3, 1e3)),
    st.floats(1e-12, 1e-3),
    st.floats(0.1, 0.9),
)
def test_allclose_tolerance_is_atol_plus_rtol_times_expected(expected, rtol, fraction):
    bound = 1e-12 + rtol * np.abs(expected)
    assert compare.allclose(expected, expected + fraction * bound, rtol, 1e-12) is None
    if expected.size:
        beyond = expected.copy()
        beyond.flat[-1] += 2.5 * bound.flat[-1]
        message = compare.allclose(expected, beyond, rtol, 1e-12)
        assert message is not None and "tolerance" in message


@BOUNDED
@given(
    hnp.arrays(np.float64, st.tuples(st.integers(1, 4), st.just(4)), elements=st.floats(-1, 1)),
    st.lists(st.booleans(), min_size=4, max_size=4),
)
def test_same_rotation_accepts_either_sign_per_row(q, flips):
    q = q + np.array([2.0, 0, 0, 0])  # away from zero
    signs = np.where(np.array(flips[: len(q)]), -1.0, 1.0)[:, None]
    assert compare.same_rotation(q, q * signs, 1e-9, 1e-12) is None
    wrong = q * signs
    wrong[0, 1] += 0.1
    assert "expected the rotation" in compare.same_rotation(q, wrong, 1e-9, 1e-12)


@pytest.mark.parametrize(
    "expected, got, message",
    [
        (3, 3.0, "expected an integer, got the number 3"),
        (True, 1, "expected a boolean"),
        ("abc", "abd", "expected 'abc', got 'abd'"),
        (np.array([1, 2]), np.array([1, 3]), "expected 2 at index 1, got 3"),
        (np.array([True]), np.array([1]), "expected dtype bool"),
        (None, 0, "expected None"),
    ],
)
def test_exact_compares_kind_and_value(expected, got, message):
    assert message in compare.exact(expected, got, 0, 0)
    assert compare.exact(expected, values.roundtrip(expected), 0, 0) is None


# ---------------------------------------------------------------- spec


@pytest.mark.parametrize(
    "make, words",
    [
        (lambda: spec.case("", {}), "name of a check"),
        (lambda: spec.case("c", {"x": object()}), "plain data"),
        (lambda: spec.case("c", [1]), "dict of keyword arguments"),
        (lambda: spec.case("c", {}, points=0), "points of check 'c' must be positive"),
        (lambda: spec.case("c", {}, rtol=-1), "rtol of check 'c' must be >= 0"),
        (lambda: spec.case("c", {}, compare="close"), "compare of check 'c' must be one of"),
        (lambda: spec.generated("g", lambda rng: {}, count=0), "count of check 'g'"),
        (lambda: spec.generated("g", 3), "generator of check 'g' must be callable"),
        (lambda: spec.exercise("not a name", public=[spec.case("c", {})]), "Python identifier"),
        (lambda: spec.exercise("f"), "at least one check"),
        (
            lambda: spec.exercise("f", public=[spec.case("c", {}, property=lambda i, r: None)]),
            "public checks ship to students as plain data",
        ),
        (
            lambda: spec.exercise("f", public=[spec.case("c", {})], hidden=[spec.case("c", {})]),
            "unique",
        ),
        (lambda: spec.exercise("f", public=[{"name": "c"}]), "made with case"),
    ],
)
def test_spec_rejects_bad_declarations(make, words):
    with spec.collecting(), pytest.raises(ValueError, match=words):
        make()


def _wrong(x):
    return x + 1


def _other(x):
    return 2 * x - x


ONE = [spec.case("c", {"x": 1.0})]


@pytest.mark.parametrize(
    "make, words",
    [
        (lambda: spec.mistake(3, "A sentence."), "needs the wrong answer as a function"),
        (lambda: spec.mistake(_wrong, ""), "diagnosis of mistake _wrong must be a non-empty"),
        (lambda: spec.mistake(_wrong, None), "diagnosis of mistake _wrong must be a non-empty"),
        (lambda: spec.mistake(_wrong, "word " * 100), "at most 400 characters"),
        (lambda: spec.variant(_other, "  "), "reason of variant _other must be a non-empty"),
        (lambda: spec.variant("f", "A reason."), "needs the other answer as a function"),
        (
            lambda: spec.mistake(spec.variant(_other, "Right."), "Wrong."),
            "needs the wrong answer as a function",
        ),
        (lambda: spec.exercise("f", public=ONE, kind="quiz"), "kind of 'f' must be one of warm-up"),
        (lambda: spec.exercise("f", public=ONE, lesson="01_interpolation"), "lesson of 'f' must"),
        (lambda: spec.exercise("f", public=ONE, lesson="01.ipynb#"), "name a lesson notebook"),
        (lambda: spec.exercise("f", public=ONE, lesson=1), "lesson of 'f' must be a string"),
        (lambda: spec.exercise("f", public=ONE, library=""), "library of 'f' must be the body"),
        (lambda: spec.exercise("f", public=ONE, library="return ("), "valid Python statements"),
        (lambda: spec.exercise("f", public=ONE, mutants=[3]), "mistake\\(function, diagnosis\\)"),
        (
            lambda: spec.exercise("f", public=ONE, mutants=[spec.variant(_other, "Right.")]),
            "belongs in variants=",
        ),
        (lambda: spec.exercise("f", public=ONE, variants=[_other]), "made with variant"),
        (lambda: spec.exercise("f", public=ONE, mutants=_wrong), "mutants of 'f' must be a list"),
        (
            lambda: spec.exercise(
                "f",
                public=ONE,
                mutants=[spec.mistake(_wrong, "Same."), spec.mistake(_other, "Same.")],
            ),
            "its own diagnosis",
        ),
    ],
)
def test_authoring_api_rejects_bad_mistakes_variants_kinds_and_lessons(make, words):
    with spec.collecting(), pytest.raises(ValueError, match=words):
        make()


def test_exercise_stores_kind_lesson_mistakes_variants_and_library():
    with spec.collecting() as declared:
        made = spec.exercise(
            "f",
            kind="derive",
            lesson="01_interpolation.ipynb# Catmull-Rom ",
            public=ONE,
            mutants=[spec.mistake(_wrong, "Off  by\n one."), _other],
            variants=[spec.variant(_other, "The same value, written another way.")],
            library="    from motionlib.curves import Polyline\n    return x\n",
        )
    assert declared == [made]
    assert made.kind == "derive" and made.lesson == "01_interpolation.ipynb#Catmull-Rom"
    assert made.library == "from motionlib.curves import Polyline\nreturn x"
    # Every mutant is a Mistake that calls its function; a plain one has no diagnosis.
    assert [m.diagnosis for m in made.mutants] == ["Off by one.", ""]
    assert [m.name for m in made.mutants] == ["_wrong", "_other"]
    assert made.mutants[0](x=2) == 3 and made.mutants[0].__name__ == "_wrong"
    assert made.mistakes == (made.mutants[0],)
    assert made.variants[0].reason.startswith("The same") and made.variants[0](5) == 5
    # Optional in tests and old sets: nothing declared means nothing stored.
    with spec.collecting():
        plain = spec.exercise("g", public=ONE, mutants=[_wrong])
    assert (plain.kind, plain.lesson, plain.library, plain.variants) == (None, None, None, ())
    assert plain.mistakes == () and plain.mutants[0](1) == 2


def test_generated_cases_are_reproducible_from_the_seed():
    check = spec.generated("g", lambda rng: {"x": rng.normal(size=2)}, count=3)
    a, b = check.cases(seed=11), check.cases(seed=11)
    assert all(np.array_equal(x["x"], y["x"]) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0]["x"], check.cases(seed=12)[0]["x"])
    assert spec.case_seed(1, "f", "g") == spec.case_seed(1, "f", "g") != spec.case_seed(2, "f", "g")
    bad = spec.generated("g", lambda rng: {"x": object()})
    with pytest.raises(ValueError, match="plain data"):
        bad.cases(seed=0)


def _nested(depth):
    value = 1.0
    for _ in range(depth):
        value = [value]
    return value


@pytest.mark.parametrize(
    "inputs, found",
    [
        ({"x": [1.0, {"y": (2, object())}]}, "found object"),
        ({"x": np.array(["a", "b"])}, "found ndarray of dtype <U1"),
        ({"x": [np.complex128(1j)]}, "found numpy complex128 scalar"),
        ({"x": {1: 2.0}}, "found dict with keys that are not strings"),
        ({"x": _nested(values.MAX_DEPTH + 2)}, "nested too deeply"),
        ({"x": np.zeros(values.MAX_ELEMENTS + 1)}, "too large"),
    ],
)
def test_inputs_that_cannot_travel_to_the_kernel_are_named(inputs, found):
    """Fixed and generated inputs alike: the error names what, deep inside, has no plain
    form (or cannot travel), instead of a grader that fails later on the student's kernel."""
    with pytest.raises(ValueError, match=f"must hold only plain data.*{found}"):
        spec.case("c", inputs)
    with pytest.raises(ValueError, match=f"case 0\\) must hold only plain data.*{found}"):
        spec.generated("g", lambda rng: inputs).cases(seed=0)


def test_plain_inputs_reach_the_check_as_the_kernel_gets_them():
    inputs = {"t": np.asfortranarray(np.ones((2, 3))), "n": np.int64(3), "k": (1, 2.5)}
    fixed = spec.case("c", inputs).inputs
    (drawn,) = spec.generated("g", lambda rng: inputs, count=1).cases(seed=0)
    for plain in (fixed, drawn):
        assert values.dumps(plain) == values.dumps(values.loads(values.dumps(inputs)))
        assert type(plain["n"]) is int and plain["k"] == [1, 2.5]
        assert plain["t"] is not inputs["t"]


# ---------------------------------------------------------------- loader and release


def test_stub_keeps_indentation_and_everything_outside_the_markers():
    source = "def f(x):\n    y = 1\n    ### BEGIN SOLUTION\n    return x + y\n    ### END SOLUTION\n# after"
    assert stub(source, "f") == (
        'def f(x):\n    y = 1\n    raise NotImplementedError("f is not implemented yet")\n# after'
    )
    two = "def f():\n  ### BEGIN SOLUTION\n  a\n  ### END SOLUTION\n  ### BEGIN SOLUTION\n  b\n  ### END SOLUTION"
    assert stub(two, "f").count("NotImplementedError") == 2
    with pytest.raises(NotebookError, match="without"):
        stub("### BEGIN SOLUTION\nx", "f")
    with pytest.raises(NotebookError, match="without"):
        stub("x\n### END SOLUTION", "f")


def test_demo_set_loads_with_its_references():
    demo = load_set(DEMO / "00_demo.ipynb")
    assert list(demo.exercises) == ["lerp", "hermite_point", "axis_angle_quaternion"]
    lerp = demo.references["lerp"]
    assert np.allclose(lerp(p0=[0, 0], p1=[2, 4], u=np.array([0.5])), [[1, 2]])
    assert demo.points == sum(e.points for e in demo.exercises.values()) == 13


def _solutions(tmp_path, mutate):
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    mutate(nb)
    path = tmp_path / "00_demo.ipynb"
    nbformat.write(nb, path)
    return path


def _drop_tag(tag):
    def mutate(nb):
        nb.cells = [c for c in nb.cells if tag not in c.metadata.get("tags", [])][:]

    return mutate


@pytest.mark.parametrize(
    "mutate, words",
    [
        (lambda nb: nb.metadata.pop("motionlib"), "exercise_set"),
        (lambda nb: nb.metadata["motionlib"].pop("title"), "motionlib.title"),
        (lambda nb: nb.metadata["motionlib"].update(exercise_set="01_other"), "expected '00_demo'"),
        (
            lambda nb: setattr(nb.cells[3], "source", "def lerp(p0, p1, u):\n    pass"),
            "BEGIN SOLUTION",
        ),
        (lambda nb: nb.cells[3].metadata.pop("motionlib"), "metadata motionlib.exercise"),
        (
            lambda nb: setattr(
                nb.cells[3], "source", "x = 1\n### BEGIN SOLUTION\n### END SOLUTION"
            ),
            "def lerp",
        ),
        (lambda nb: setattr(nb.cells[4], "source", "1 / 0"), "cell 4 failed: ZeroDivisionError"),
        (
            lambda nb: setattr(
                nb.cells[4],
                "source",
                "from motionlib.grading.spec import case, exercise, generated, mistake",
            ),
            "answer cells without checks: ['lerp']",
        ),
        (lambda nb: nb.cells.pop(3), "no answer cell for it"),
    ],
)
def test_loader_says_which_cell_breaks_the_format(tmp_path, mutate, words):
    with pytest.raises(NotebookError, match=words.replace("(", r"\(").replace("[", r"\[")):
        load_set(_solutions(tmp_path, mutate))


@pytest.mark.parametrize(
    "text, words",
    [
        ("{not json", "not valid JSON"),
        ('{"cells": 3}', "not a Jupyter notebook"),
        ('{"cells": [], "nbformat": 3}', "nbformat 3"),
        ("[" * 50_000, "not valid JSON"),
    ],
)
def test_a_damaged_notebook_is_a_clear_error(text, words):
    with pytest.raises(NotebookError, match=words):
        parse_notebook(text)


def test_odd_cells_are_kept_not_fatal():
    text = json.dumps(
        {
            "nbformat": 4,
            "metadata": {"motionlib": "not a dict"},
            "cells": [
                5,
                {"cell_type": "code", "source": ["a = ", "1"]},
                {"cell_type": "x", "source": 7},
            ],
        }
    )
    notebook = parse_notebook(text)
    assert notebook.metadata == {} and [c.source for c in notebook.cells] == ["a = 1", ""]
    assert [c.kind for c in notebook.cells] == ["code", "raw"]


def test_release_is_deterministic_stubbed_and_without_hidden_checks(tmp_path):
    first = release(DEMO, tmp_path / "a", tmp_path / "a.zip")
    second = release(DEMO, tmp_path / "b", tmp_path / "b.zip")
    assert [p.read_bytes() for p in first] == [p.read_bytes() for p in second]
    notebook = (tmp_path / "a" / "00_demo.ipynb").read_text()
    assert dumps(canonical(nbformat.reads(notebook, as_version=4))) == notebook
    nb = nbformat.reads(notebook, as_version=4)
    assert not [c for c in nb.cells if "checks" in c.metadata.get("tags", [])]
    solutions = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    hidden_code = [c.source for c in solutions.cells if "checks" in c.metadata.get("tags", [])]
    released = notebook + (tmp_path / "a" / "checks" / "00_demo.json").read_text()
    for secret in ("BEGIN SOLUTION", "random 3-D segments", "random_segment", "swapped", "is_unit"):
        assert secret not in released
    assert all("generated(" in code for code in hidden_code)  # the secrets were really there
    answers = [c for c in nb.cells if "answer" in c.metadata.get("tags", [])]
    assert [c.metadata["motionlib"]["exercise"] for c in answers] == [
        "lerp", "hermite_point", "axis_angle_quaternion"
    ]  # fmt: skip
    assert all('is not implemented yet")' in c.source for c in answers)
    assert all(
        c.outputs == [] and c.execution_count is None for c in nb.cells if c.cell_type == "code"
    )
    with zipfile.ZipFile(tmp_path / "a.zip") as bundle:
        names = sorted(bundle.namelist())
        assert names == [
            "exercises/00_demo.ipynb",
            "exercises/01_more.ipynb",
            "exercises/README.txt",
            "exercises/checks/00_demo.json",
            "exercises/checks/01_more.json",
        ]
        assert bundle.read("exercises/00_demo.ipynb").decode() == notebook


def test_release_removes_stale_files_and_leaves_the_rest(tmp_path):
    out = tmp_path / "ex"
    (out / "checks").mkdir(parents=True)
    (out / "99_old.ipynb").write_text("{}")
    (out / "checks" / "99_old.json").write_text("{}")
    (out / "notes.md").write_text("keep me")
    release(DEMO, out)
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()) == [
        "00_demo.ipynb", "01_more.ipynb", "checks/00_demo.json", "checks/01_more.json", "notes.md"
    ]  # fmt: skip


def test_bundle_is_byte_for_byte_deterministic():
    files = release_files(DEMO)
    assert bundle_bytes(files) == bundle_bytes(dict(reversed(list(files.items()))))


# ---------------------------------------------------------------- check() for students


@pytest.fixture
def released(tmp_path, monkeypatch):
    release(DEMO, tmp_path)
    monkeypatch.setenv(checker_module.CHECKS_ENV, str(tmp_path / "checks"))
    monkeypatch.delenv(checker_module.GRADING_ENV, raising=False)
    return tmp_path


def run_check(source: str, call: str = 'check("lerp")') -> str:
    """Run a student's code and a check call in a fresh namespace, as a kernel would."""
    namespace = {"__name__": "__main__"}
    exec(
        "import numpy as np\nfrom motionlib.grading import checker\ncheck = checker('00_demo')",
        namespace,
    )
    exec(source, namespace)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert exec(call, namespace) is None
    return out.getvalue()


def test_check_passes_a_right_answer(released):
    out = run_check(
        "def lerp(p0, p1, u):\n    return np.multiply.outer(1 - np.asarray(u), p0) + np.multiply.outer(u, p1)"
    )
    assert "lerp: 3 of 3 public checks passed, 3/3 points" in out
    assert "hidden checks worth 2 more points" in out and "random" not in out


def test_check_says_not_implemented_for_the_stub(released):
    stubbed = "def lerp(p0, p1, u):\n    raise NotImplementedError('lerp is not implemented yet')"
    assert run_check(stubbed).strip() == "lerp: not implemented yet (0/3 points)"


def test_check_shows_expected_versus_got_and_the_hint(released):
    out = run_check("def lerp(p0, p1, u):\n    return np.multiply.outer(u, p1)")
    assert "FAILED  starts at p0" in out and "expected 1 at index 0, got 0" in out
    assert "hint: At u = 0 the point is p0." in out
    assert "lerp: 1 of 3 public checks passed, 1/3 points" in out  # the (0, 0) segment passes


@pytest.mark.parametrize(
    "body, words",
    [
        ("return None", "returned None"),
        ("return [0.0]", "expected shape (2,), got (1,)"),
        ("import sys; sys.exit(3)", "raised SystemExit: 3 (in lerp, line 2)"),
        ("return 1 / 0", "raised ZeroDivisionError: division by zero (in lerp, line 2)"),
        ("return object()", "returned an object of type object"),
    ],
)
def test_check_never_raises_and_explains_failures(released, body, words):
    assert words in run_check(f"def lerp(p0, p1, u):\n    {body}")


def test_check_without_the_function_or_the_checks_file(released, monkeypatch):
    assert "no function named lerp is defined" in run_check("")
    assert "has no exercise 'nope'" in run_check("", 'check("nope")')
    assert "takes the name of an exercise as a string" in run_check("", "check(3)")
    monkeypatch.setenv(checker_module.CHECKS_ENV, str(released / "missing"))
    assert "The checks of 00_demo are missing" in run_check("")


def test_check_all_exercises_totals_the_public_points(released):
    out = run_check("def lerp(p0, p1, u):\n    return 'x'", "check()")
    assert "no function named hermite_point" in out and "total: 0/7.5 public points" in out


def test_check_in_the_grader_kernel_stays_silent(released, monkeypatch):
    monkeypatch.setenv(checker_module.GRADING_ENV, "1")
    assert run_check("def lerp(p0, p1, u):\n    return 0") == ""


def _run_in_kernel(path: Path) -> list[str]:
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    NotebookClient(
        nb, timeout=60, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}
    ).execute()
    outputs = []
    for cell in nb.cells:
        for output in cell.get("outputs", []):
            assert output["output_type"] != "error", output
            outputs.append(output.get("text") or output.get("data", {}).get("text/plain", ""))
    return outputs


def test_check_cells_in_real_kernels_print_all_passed_then_not_implemented(tmp_path, monkeypatch):
    monkeypatch.delenv(checker_module.GRADING_ENV, raising=False)
    monkeypatch.delenv(checker_module.CHECKS_ENV, raising=False)
    solved = "".join(_run_in_kernel(DEMO / "00_demo.ipynb"))
    for name, count in (("lerp", 3), ("hermite_point", 3), ("axis_angle_quaternion", 2)):
        assert f"{name}: {count} of {count} public checks passed" in solved
    assert "FAILED" not in solved and "<exercise 'lerp': 3 public checks" in solved
    release(DEMO, tmp_path)
    stubs = "".join(_run_in_kernel(tmp_path / "00_demo.ipynb"))
    assert stubs.splitlines() == [
        "lerp: not implemented yet (0/3 points)",
        "hermite_point: not implemented yet (0/3 points)",
        "axis_angle_quaternion: not implemented yet (0/1.5 points)",
    ]
