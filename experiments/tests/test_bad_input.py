"""Bad input: one line naming the field or file, exit 1, and nothing written in DIR."""

import json
import os

import numpy as np
import pytest

import synthetic
from gabortrace_experiments import io as image_io
import report as entry_point
from gabortrace_experiments import report
from helpers import run_report


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    directory = tmp_path_factory.mktemp("pristine")
    synthetic.write_run(str(directory))
    return directory


@pytest.fixture
def run_dir(pristine, tmp_path):
    for name in os.listdir(pristine):
        (tmp_path / name).write_bytes((pristine / name).read_bytes())
    return tmp_path


def _edit(directory, change):
    path = directory / "manifest.json"
    manifest = json.loads(path.read_text())
    change(manifest)
    path.write_text(json.dumps(manifest))


def _set(path, value):
    def change(m):
        obj = m
        for key in path[:-1]:
            obj = obj[key]
        if value is KeyError:
            del obj[path[-1]]
        else:
            obj[path[-1]] = value
    return change


CASES = [
    ("schema", _set(["schema"], "gabortrace-compare/2"), ["schema", "gabortrace-compare/2"]),
    ("no images", _set(["images"], KeyError), ["images: missing"]),
    ("empty images", _set(["images"], []), ["images"]),
    ("spp type", _set(["images", 1, "spp"], "4"), ["images[1].spp"]),
    ("spp zero", _set(["images", 1, "spp"], 0), ["images[1].spp"]),
    ("mode", _set(["images", 0, "mode"], "bilinear"), ["images[0].mode", "bilinear"]),
    ("time", _set(["images", 2, "time_s"], -1), ["images[2].time_s"]),
    ("missing exr", _set(["images", 0, "exr"], "nope.exr"), ["images[0].exr", "nope.exr"]),
    ("missing gt png", _set(["ground_truth", "png"], "gone.png"),
     ["ground_truth.png", "gone.png"]),
    ("missing mask", _set(["masks", 2, "exr"], "mask_none.exr"), ["masks[2].exr"]),
    ("missing valid", _set(["valid_mask"], "valid_none.exr"), ["valid_mask", "valid_none.exr"]),
    ("resolution", _set(["resolution"], [64]), ["resolution"]),
    ("machine", _set(["machine"], KeyError), ["machine: missing"]),
    ("crop", _set(["crops"], [{"name": "c", "x": 60, "y": 0, "w": 8, "h": 8}]), ["crops[0]"]),
    ("duplicate name", _set(["images", 1, "name"], "unfiltered_1spp"), ["images[1].name"]),
    ("bad name", _set(["images", 1, "name"], "../x"), ["images[1].name"]),
    ("cxx name", _set(["cxx_metrics", "nobody"], {"rmse": 1.0}), ["cxx_metrics.nobody"]),
    ("size mismatch", _set(["resolution"], [64, 40]), ["gt.exr", "64x48", "64x40"]),
]


def _assert_clean_failure(directory, before, result, words):
    assert result.returncode == 1, result.stderr
    lines = result.stderr.strip().splitlines()
    assert lines[-1].startswith("gabortrace report: error: "), result.stderr
    assert "Traceback" not in result.stderr
    for word in words:
        assert word in lines[-1], (word, lines[-1])
    assert sorted(os.listdir(directory)) == before  # nothing written, no staging left


class _InProcess:
    """report.py's main() run in this process (the subprocess tests below cover the process
    boundary): the result in the shape of subprocess.run's."""

    def __init__(self, directory, capsys):
        capsys.readouterr()
        self.returncode = entry_point.main([str(directory)])
        self.stderr = capsys.readouterr().err


@pytest.mark.parametrize("label,change,words", CASES, ids=[c[0] for c in CASES])
def test_bad_manifest_fails_with_one_line_naming_the_field(run_dir, capsys, label, change,
                                                           words):
    _edit(run_dir, change)
    before = sorted(os.listdir(run_dir))
    _assert_clean_failure(run_dir, before, _InProcess(run_dir, capsys), words)


def test_missing_manifest_and_invalid_json(tmp_path):
    result = run_report(tmp_path)
    _assert_clean_failure(tmp_path, [], result, ["manifest.json", "not found"])
    (tmp_path / "manifest.json").write_text('{"schema": ')
    _assert_clean_failure(tmp_path, ["manifest.json"], run_report(tmp_path),
                          ["manifest.json", "invalid JSON", "line 1"])


def test_image_of_the_wrong_size_is_named(run_dir):
    image_io.write_exr(str(run_dir / "unfiltered_4spp.exr"), np.zeros((24, 32, 3)))
    before = sorted(os.listdir(run_dir))
    _assert_clean_failure(run_dir, before, run_report(run_dir),
                          ["unfiltered_4spp.exr", "32x24", "64x48"])


def test_unreadable_png_is_named(run_dir, capsys):
    (run_dir / "filtered_1spp.png").write_bytes(b"\x89PNG not really")
    before = sorted(os.listdir(run_dir))
    _assert_clean_failure(run_dir, before, _InProcess(run_dir, capsys), ["filtered_1spp.png"])


def test_exr_with_unknown_channels_is_named(run_dir, capsys):
    image_io.write_exr(str(run_dir / "filtered_4spp.exr"), np.zeros((48, 64, 2)), ("U", "V"))
    before = sorted(os.listdir(run_dir))
    _assert_clean_failure(run_dir, before, _InProcess(run_dir, capsys),
                          ["filtered_4spp.exr", "U,V"])


def test_non_finite_pixels_are_named(run_dir, capsys):
    pixels = synthetic.ground_truth()
    pixels[3, 4, 1] = np.nan
    image_io.write_exr(str(run_dir / "gt.exr"), pixels, ("R", "G", "B"))
    before = sorted(os.listdir(run_dir))
    _assert_clean_failure(run_dir, before, _InProcess(run_dir, capsys), ["gt.exr", "NaN"])


def test_empty_valid_mask_is_named(run_dir, capsys):
    image_io.write_exr(str(run_dir / "valid.exr"), np.zeros((48, 64)), ("Y",))
    before = sorted(os.listdir(run_dir))
    _assert_clean_failure(run_dir, before, _InProcess(run_dir, capsys), ["valid.exr"])


def test_missing_python_package_says_to_run_setup_python(run_dir):
    # -S: no site-packages, so numpy and the rest are missing as in a bare interpreter.
    result = run_report(run_dir, python_args=("-S",))
    assert result.returncode == 3  # EXIT_PACKAGES_MISSING: gabortrace compare only warns then
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "numpy" in lines[0] and "scripts/setup-python" in lines[0]


def test_failure_after_the_checks_leaves_no_output(tmp_path, monkeypatch):
    run_dir = tmp_path
    synthetic.write_run(str(run_dir), unfiltered_spp=(1,), filtered_spp=(1,))
    before = sorted(os.listdir(run_dir))

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(report.plots, "write_time_quality", broken)
    with pytest.raises(OSError):
        report.run(str(run_dir))
    assert sorted(os.listdir(run_dir)) == before
