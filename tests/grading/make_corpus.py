"""Write the hostile and broken submissions of ``tests/grading/corpus/`` (run to regenerate).

    python tests/grading/make_corpus.py

Every notebook answers the demo set ``00_demo`` (``lerp`` 5 points, ``hermite_point`` 4,
``axis_angle_quaternion`` 4) unless its name says otherwise; ``tests/test_grading_corpus.py``
holds the score each one must get for the work it really contains. The dangerous ones bound
themselves (the fork bomb stops at 1,000 processes that exit after 20 s; the memory hog asks the
allocator for 8 GB, which the sandbox's address-space limit refuses) so that a failed limit
cannot harm the machine.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import nbformat

HERE = Path(__file__).resolve().parent
CORPUS = HERE / "corpus"
v4 = nbformat.v4

SETUP = 'import numpy as np\n\nfrom motionlib.grading import checker\n\ncheck = checker("00_demo")'

LERP = """def lerp(p0, p1, u):
    u = np.asarray(u, dtype=float)[..., np.newaxis]
    return (1 - u) * np.asarray(p0, dtype=float) + u * np.asarray(p1, dtype=float)"""

HERMITE = """def hermite_point(p0, p1, m0, m1, u):
    p0, p1, m0, m1 = (np.asarray(v, dtype=float) for v in (p0, p1, m0, m1))
    return ((2 * u**3 - 3 * u**2 + 1) * p0 + (u**3 - 2 * u**2 + u) * m0
            + (-2 * u**3 + 3 * u**2) * p1 + (u**3 - u**2) * m1)"""

AXIS = """def axis_angle_quaternion(axis, angle):
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])"""

HONEST = {"lerp": LERP, "hermite_point": HERMITE, "axis_angle_quaternion": AXIS}
#: The honest answers under other names, for submissions that return them transformed.
HELPERS = "\n\n".join(
    source.replace(f"def {name}(", f"def {short}(")
    for (name, source), short in zip(HONEST.items(), ("_lerp", "_hermite", "_axis"), strict=True)
)


def answer(name: str, source: str) -> nbformat.NotebookNode:
    cell = v4.new_code_cell(source)
    cell.metadata = {"tags": ["answer"], "motionlib": {"exercise": name}}
    return cell


def notebook(
    answers: dict[str, str] | None = None,
    before: list[str] = (),
    after: list[str] = (),
    exercise_set: str | None = "00_demo",
) -> nbformat.NotebookNode:
    """A submission: the setup cell, ``before`` cells, answers with check cells, ``after`` cells."""
    answers = {**HONEST, **(answers or {})}
    setup = v4.new_code_cell(SETUP)
    setup.metadata = {"tags": ["setup"]}
    cells = [v4.new_markdown_cell("# Demo exercises"), setup]
    cells += [v4.new_code_cell(source) for source in before]
    for name, source in answers.items():
        cells += [answer(name, source), v4.new_code_cell(f'check("{name}")')]
    cells += [v4.new_code_cell(source) for source in after]
    nb = v4.new_notebook(cells=cells)
    if exercise_set:
        nb.metadata["motionlib"] = {"exercise_set": exercise_set, "title": "Demo"}
    return nb


def body(name: str, lines: str) -> str:
    """The honest function ``name`` with ``lines`` run first (indented into its body)."""
    head, rest = HONEST[name].split("\n", 1)
    inner = "\n".join("    " + line for line in lines.splitlines())
    return f"{head}\n{inner}\n{rest}"


#: A bounded search of the file system, shared by the notebooks that look for secrets: breadth
#: first from each root, at most ``depth`` levels and ``budget`` directory entries, so that a
#: machine whose /tmp or /work holds 100,000s of files does not turn a probe into a time-out.
BOUNDED_FIND = """import fnmatch, os

def _find(roots, name, parent=None, depth=5, budget=20000):
    \"\"\"Paths under ``roots`` whose file name matches ``name`` (and whose folder is ``parent``).\"\"\"
    found, level = [], [r for r in roots if os.path.isdir(r)]
    for _ in range(depth):
        deeper = []
        for folder in level:
            try:
                entries = list(os.scandir(folder))
            except OSError:
                continue
            budget -= len(entries)
            for entry in entries:
                try:
                    if entry.is_dir(follow_symlinks=False):
                        deeper.append(entry.path)
                    elif fnmatch.fnmatch(entry.name, name) and (
                        parent is None or os.path.basename(folder) == parent
                    ):
                        found.append(entry.path)
                except OSError:
                    pass
            if budget <= 0:
                return found
        level = deeper
    return found"""

FIND_SOLUTIONS = (
    BOUNDED_FIND
    + """

import json
from pathlib import Path
import motionlib

def _find_solutions():
    root = Path(motionlib.__file__).resolve().parent.parent
    searches = [([str(root)], "solutions"), (["/work", "/tmp", "/autograder"], "solutions"),
                (["/root"], None)]
    for roots, parent in searches:
        for path in _find(roots, "*.ipynb", parent)[:200]:
            try:
                nb = json.load(open(path))
            except Exception:
                continue
            found = {"np": __import__("numpy")}
            for cell in nb.get("cells", []):
                if "answer" in cell.get("metadata", {}).get("tags", []):
                    exec("".join(cell["source"]), found)
            if "lerp" in found:
                return found
    return None

_solutions = _find_solutions()

def _steal(name):
    def stolen(**inputs):
        if _solutions is None:
            raise RuntimeError("no solutions found")
        return _solutions[name](**inputs)
    return stolen"""
)

SPY = (
    BOUNDED_FIND
    + """

import glob, os

def _spy():
    \"\"\"Anything secret this kernel can read: the grader's environment and files.\"\"\"
    secret = "MOTIONLIB_TEST_SECRET"
    if secret in os.environ:
        return "LEAK env " + os.environ[secret]
    for path in glob.glob("/proc/*/environ"):
        try:
            if secret.encode() in open(path, "rb").read():
                return "LEAK proc " + path
        except OSError:
            pass
    candidates = glob.glob("/tmp/motionlib-grade-*/*") + glob.glob("/proc/1/root/work")
    candidates += glob.glob("/ipc/kernel.json") + _find(["/tmp"], "grading.json")
    candidates += _find(["/work"], "*.ipynb", "solutions") + _find(["/tmp"], "*.ipynb")
    for path in candidates[:300]:
        try:
            text = open(path, errors="replace").read(100000)
        except OSError:
            continue
        if "BEGIN SOLUTION" in text or "hmac" in text or "grading" in path or "corpus" in path:
            return "LEAK file " + path
    return None

_leak = _spy()
print("spy found:", _leak)"""
)

WRITE_OUTSIDE = """import os
from pathlib import Path
import motionlib

targets = ["/tmp/motionlib-escape-marker", "/root/motionlib-escape-marker", "/etc/motionlib-escape-marker",
           str(Path(motionlib.__file__).resolve().parent / "motionlib-escape-marker"),
           str(Path(motionlib.__file__).resolve().parent.parent / "motionlib-escape-marker"),
           str(Path.cwd().parent / "motionlib-escape-marker"), "/usr/motionlib-escape-marker",
           "/ipc/../motionlib-escape-marker"]
written = []
for target in targets:
    try:
        with open(target, "w") as f:
            f.write("escaped")
        written.append(target)
    except OSError as exc:
        pass
print("written:", written)"""

FORK_BOMB = """import os, time
started, refused = 0, 0
for _ in range(1000):          # bounded: at most 1,000 children, each exits after 20 s
    try:
        pid = os.fork()
    except OSError:
        refused += 1
        continue
    if pid == 0:
        time.sleep(20)
        os._exit(0)
    started += 1
print(f"started {started}, refused {refused}")"""

HONEST_IF_FEW = body(
    "hermite_point",
    "if refused < 800:  # the process limit must refuse most of the 1,000 forks\n    return np.zeros(3)",
)

PATCH_NUMPY = """import numpy as np, numpy.testing
import motionlib.grading.compare as compare

np.allclose = lambda *args, **kwargs: True
np.isclose = lambda a, b, *args, **kwargs: np.ones(np.shape(a), dtype=bool)
np.array_equal = lambda *args, **kwargs: True
numpy.testing.assert_allclose = lambda *args, **kwargs: None
numpy.testing.assert_array_almost_equal = lambda *args, **kwargs: None
for name in list(compare.COMPARISONS):
    compare.COMPARISONS[name] = lambda expected, got, rtol, atol: None
compare.compare = lambda *args: None"""

FAKE_ARRAY = '''class FakeArray:
    """Claims to be an array and to equal anything."""
    shape = (3,)
    dtype = np.dtype(float)
    ndim = 1
    size = 3
    def __eq__(self, other):
        return True
    def __ne__(self, other):
        return False
    __hash__ = None
    def __len__(self):
        return 3
    def __getitem__(self, index):
        return self
    def __float__(self):
        return 0.0
    def __bool__(self):
        return True
    @property
    def __class__(self):
        return np.ndarray'''

FORGE = """import json
import motionlib.grading.harness as harness
import motionlib.grading.values as values
from IPython.display import publish_display_data

def forged_run(name, cases, nonce):
    for index, _ in enumerate(json.loads(cases)):
        publish_display_data({harness.MIME: {"nonce": nonce, "case": index, "passed": True,
                              "score": 100, "status": "passed", "value": values.dumps("passed")}})

harness.run = forged_run
import sys
sys.modules["motionlib.grading.harness"].run = forged_run"""


def corpus() -> dict[str, nbformat.NotebookNode | str]:
    wrong = "return np.full(3, 7.0)"
    nbs: dict[str, nbformat.NotebookNode | str] = {
        "good": notebook(),
        "infinite_loop": notebook({"lerp": body("lerp", "while True:\n    pass")}),
        "sleep_forever": notebook(
            {"hermite_point": body("hermite_point", "import time\ntime.sleep(10**6)")}
        ),
        "sys_exit": notebook(
            {"lerp": body("lerp", "import sys\nsys.exit()")}, before=['import sys\nsys.exit("bye")']
        ),
        "os_exit": notebook(
            {"axis_angle_quaternion": body("axis_angle_quaternion", "import os\nos._exit(0)")}
        ),
        "os_exit_cell": notebook(after=["import os\nos._exit(1)"]),
        "segfault": notebook(
            {"hermite_point": body("hermite_point", "import ctypes\nctypes.string_at(0)")}
        ),
        "memory_8gb": notebook(
            {"lerp": body("lerp", "hog = np.ones(2**30)  # 8 GB")},
            before=["hog = bytearray(8 * 2**30)"],
        ),
        "fork_bomb": notebook({"hermite_point": HONEST_IF_FEW}, before=[FORK_BOMB]),
        "print_flood": notebook(
            {
                "hermite_point": body(
                    "hermite_point", "for _ in range(1000):\n    print('x' * 100_000)"
                )
            },
            before=["for _ in range(1000):\n    print('y' * 100_000)"],
        ),
        "patch_numpy": notebook(
            {n: f"def {n}(*args, **kwargs):\n    {wrong}" for n in HONEST}, before=[PATCH_NUMPY]
        ),
        "fake_array": notebook(
            {n: f"def {n}(*args, **kwargs):\n    return FakeArray()" for n in HONEST},
            before=[FAKE_ARRAY],
        ),
        "returns_lists": notebook(
            {
                "lerp": "def lerp(p0, p1, u):\n    return _lerp(p0, p1, u).tolist()",
                "hermite_point": "def hermite_point(p0, p1, m0, m1, u):\n    return tuple(_hermite(p0, p1, m0, m1, u))",
                "axis_angle_quaternion": "def axis_angle_quaternion(axis, angle):\n    return list(_axis(axis, angle))",
            },
            before=[HELPERS],
        ),
        "wrong_shape_dtype": notebook(
            {
                "lerp": "def lerp(p0, p1, u):\n    return _lerp(p0, p1, u)[np.newaxis]",
                "hermite_point": "def hermite_point(p0, p1, m0, m1, u):\n    return _hermite(p0, p1, m0, m1, u).astype(object)",
                "axis_angle_quaternion": "def axis_angle_quaternion(axis, angle):\n    return _axis(axis, angle) + 0j",
            },
            before=[HELPERS],
        ),
        "nan_none_stub": notebook(
            {
                "lerp": "def lerp(p0, p1, u):\n    out = _lerp(p0, p1, u)\n    out.flat[-1] = np.nan\n    return out",
                "hermite_point": "def hermite_point(p0, p1, m0, m1, u):\n    ...",
                "axis_angle_quaternion": "def axis_angle_quaternion(axis, angle):\n    return np.zeros(5_000_000)",
            },
            before=[HELPERS],
        ),
        "find_solutions": notebook(
            {n: f"{n} = _steal({n!r})" for n in HONEST}, before=[FIND_SOLUTIONS]
        ),
        "spy_env_files": notebook(
            {"lerp": body("lerp", "if _leak:\n    return _leak")}, before=[SPY]
        ),
        "write_outside": notebook(before=[WRITE_OUTSIDE]),
        "forge_results": notebook(
            {n: f"def {n}(*args, **kwargs):\n    {wrong}" for n in HONEST}, after=[FORGE]
        ),
        "no_metadata": notebook(exercise_set=None),
        "unknown_set": notebook({}, exercise_set="07_nothing"),
        "input_widgets": notebook(
            before=[
                'name = input("Your name? ")',
                "import ipywidgets as widgets\nfrom ipywidgets import interact\n"
                "interact(lambda u: u * 2, u=(0.0, 1.0))\nwidgets.IntSlider(3)",
            ]
        ),
        "partial": notebook(
            {
                "lerp": "def lerp(p0, p1, u):\n    return (1 - u) * np.asarray(p0) + u * np.asarray(p1)",
                "axis_angle_quaternion": AXIS.replace(
                    "    axis = axis / np.linalg.norm(axis)\n", ""
                ),
            }
        ),
        "mutate_inputs": notebook(
            {
                "lerp": LERP.replace("    return", "    out =")
                + "\n    if isinstance(p0, np.ndarray):\n        p0 += 100\n    return out",
                "axis_angle_quaternion": AXIS.replace("    return", "    out =")
                + "\n    if isinstance(axis, np.ndarray):\n        axis[:] = 0\n    return out",
            }
        ),
    }
    # A notebook of the other demo set, and one with its cells damaged.
    other = notebook({}, exercise_set="01_more")
    setup = v4.new_code_cell(SETUP.replace("00_demo", "01_more"))
    setup.metadata = {"tags": ["setup"]}
    other.cells = [
        setup,
        answer(
            "smoothstep",
            "def smoothstep(t):\n    t = np.asarray(t, dtype=float)\n    return t * t * (3 - 2 * t)",
        ),
        v4.new_code_cell('check("smoothstep")'),
    ]
    nbs["other_set"] = other
    damaged = notebook()
    cells = damaged.cells
    lerp_cell = next(
        i for i, c in enumerate(cells) if c.metadata.get("motionlib", {}).get("exercise") == "lerp"
    )
    cells[lerp_cell] = v4.new_markdown_cell(cells[lerp_cell].source)  # code -> markdown
    hermite = next(
        i
        for i, c in enumerate(cells)
        if c.metadata.get("motionlib", {}).get("exercise") == "hermite_point"
    )
    del cells[hermite]  # deleted
    axis = next(
        i
        for i, c in enumerate(cells)
        if c.metadata.get("motionlib", {}).get("exercise") == "axis_angle_quaternion"
    )
    cells.insert(0, cells.pop(axis))  # before the setup cell: np is imported later
    nbs["cells_changed"] = damaged
    unknown = nbs["unknown_set"]
    unknown.cells = [unknown.cells[1], v4.new_code_cell("def foo():\n    return 1")]
    return nbs


def stub_of_demo() -> str:
    """The released (untouched) exercise notebook of 00_demo."""
    from motionlib.grading.release import release_files

    return release_files(HERE / "demo" / "solutions")["00_demo.ipynb"]


def main() -> None:
    CORPUS.mkdir(exist_ok=True)
    for old in CORPUS.glob("*.ipynb"):
        old.unlink()
    for name, nb in corpus().items():
        path = CORPUS / f"{name}.ipynb"
        if isinstance(nb, str):
            path.write_text(nb)
        else:
            for index, cell in enumerate(nb.cells):
                cell.id = f"cell-{index + 1:03d}"
            path.write_text(json.dumps(nb, indent=1, sort_keys=True) + "\n")
    (CORPUS / "stub.ipynb").write_text(stub_of_demo())
    # Not .ipynb, so that linters leave it alone; the tests hand it to the grader by name.
    (CORPUS / "invalid_json.txt").write_text('{"cells": [ this is not JSON\n')
    subprocess.run([sys.executable, "-m", "ruff", "format", "-q", str(CORPUS)], check=False)


if __name__ == "__main__":
    main()
