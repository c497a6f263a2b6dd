"""Building the site prints nothing alarming: the build's kernels talk over local sockets."""

from test_site_build import LESSON_CELLS, write_notebook

from motionlib import site


def test_build_prints_no_unencrypted_tcp_warning(tmp_path, capfd):
    root = tmp_path / "course"
    write_notebook(root / "lessons" / "01_interpolation.ipynb", LESSON_CELLS)
    site.build_site(tmp_path / "site", root=root, jobs=1)
    out, err = capfd.readouterr()
    assert "without encryption" not in out + err
    assert "Traceback" not in out + err
    assert not list((tmp_path / "course").rglob("kernel-*")), "no socket files in the course"
