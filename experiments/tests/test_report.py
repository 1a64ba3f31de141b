"""A whole report run on a synthetic manifest: every output, every field, the summary
sentence, and a report.html that only points at files that exist and at nothing remote."""

import csv
import json
import os
from html.parser import HTMLParser

import numpy as np
import pytest

import synthetic
from gabortrace_experiments import io as image_io
from gabortrace_experiments import metrics
from helpers import run_report

REGIONS = ["all", "near", "middle", "far"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    directory = tmp_path_factory.mktemp("synthetic")
    manifest = synthetic.write_run(str(directory))
    result = run_report(directory)
    assert result.returncode == 0, result.stderr
    with open(directory / "results.json", encoding="utf-8") as f:
        results = json.load(f)
    return directory, manifest, results, result.stderr


def test_progress_has_a_line_per_stage_on_stderr(run):
    _, _, _, stderr = run
    lines = stderr.strip().splitlines()
    assert all(line.startswith("gabortrace report: ") for line in lines)
    text = "\n".join(lines)
    for stage in ("reading", "metrics 1/6", "metrics 6/6", "heat maps", "montage",
                  "time-to-quality plot", "results.json", "report.html", "done"):
        assert stage in text, stage


def test_results_json_has_every_field(run):
    directory, manifest, results, _ = run
    assert results["schema"] == "gabortrace-compare-results/1"
    assert results["machine"] == manifest["machine"]
    for key in ("kind", "scene", "camera", "resolution", "seed", "pixel_filter_sigma",
                "command_line", "software"):
        assert results["manifest"][key] == manifest[key], key
    assert results["ground_truth"]["spp"] == 256
    assert results["ground_truth"]["time_s"] == 2.56
    assert [r["name"] for r in results["regions"]] == REGIONS
    assert results["regions"][0]["pixels"] == (synthetic.HEIGHT - synthetic.SKY_ROWS) * \
        synthetic.WIDTH
    assert [e["name"] for e in results["images"]] == [im["name"] for im in manifest["images"]]
    for e, im in zip(results["images"], manifest["images"]):
        assert (e["mode"], e["spp"], e["time_s"]) == (im["mode"], im["spp"], im["time_s"])
        for region in REGIONS:
            figures = e["metrics"][region]
            assert set(figures) == set(metrics.FIGURES)
            assert all(isinstance(figures[k], (int, float)) for k in metrics.FIGURES), region
        for key in ("rmse", "rel_mse", "psnr"):
            assert abs(e["cxx_check"][key]["rel_diff"]) < 1e-5
    settings = results["settings"]
    assert settings["psnr_cap_db"] == 100.0
    assert settings["ssim"]["window"] == 11 and settings["ssim"]["sigma"] == 1.5
    assert set(results["versions"]) >= {"python", "numpy", "matplotlib", "OpenImageIO",
                                        "flip-evaluator"}
    for name in ("montage", "plot_png", "plot_svg", "results_json", "results_csv"):
        assert (directory / results["outputs"][name]).is_file(), name
    for name, heat in results["outputs"]["heatmaps"].items():
        assert (directory / heat).is_file(), name


def test_figures_follow_the_synthetic_errors(run):
    _, _, results, _ = run
    by_name = {e["name"]: e["metrics"]["all"] for e in results["images"]}
    # The sky band (+2 in every test image) is outside the valid mask: RMSE is the pattern's.
    assert by_name["unfiltered_1spp"]["rmse"] == pytest.approx(0.2, rel=0.01)
    assert by_name["unfiltered_16spp"]["rmse"] == pytest.approx(0.05, rel=0.01)
    assert by_name["filtered_1spp"]["rmse"] == pytest.approx(0.06, rel=0.01)
    spps = synthetic.UNFILTERED_SPP
    rmse = [by_name[f"unfiltered_{s}spp"]["rmse"] for s in spps]
    ssim = [by_name[f"unfiltered_{s}spp"]["ssim"] for s in spps]
    assert rmse == sorted(rmse, reverse=True)
    assert ssim == sorted(ssim)


def test_summary_sentence_names_the_spp_where_unfiltered_reaches_filtered_1spp(run):
    _, _, results, _ = run
    first = results["findings"][0]
    assert first["metric"] == "rmse" and first["region"] == "all"
    assert first["sentence"] == ("Unfiltered needs 16 spp (0.16 s) to reach the RMSE of "
                                 "filtered 1 spp (0.013 s): 12.3× the render time.")
    # The same finding, worked out here from the figures in results.json.
    by = {(e["mode"], e["spp"]): e["metrics"]["all"] for e in results["images"]}
    for finding in results["findings"]:
        if finding["kind"] != "time_to_quality":
            continue
        metric, region = finding["metric"], finding["region"]
        target = next(e for e in results["images"] if e["mode"] == "filtered"
                      and e["spp"] == 1)["metrics"][region][metric]
        reached = [s for s in synthetic.UNFILTERED_SPP
                   if next(e for e in results["images"] if e["mode"] == "unfiltered"
                           and e["spp"] == s)["metrics"][region][metric] <= target]
        assert finding["match_spp"] == (min(reached) if reached else None), finding
    assert any(f["kind"] == "same_spp" and f["spp"] == 1 and
               f["ratio"] == pytest.approx(by[("unfiltered", 1)]["rmse"]
                                           / by[("filtered", 1)]["rmse"])
               for f in results["findings"])


def test_results_csv_has_a_row_per_image_and_region_with_every_figure(run):
    directory, manifest, results, _ = run
    with open(directory / "results.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(manifest["images"]) * len(REGIONS)
    for row in rows:
        e = next(e for e in results["images"] if e["name"] == row["image"])
        for key in metrics.FIGURES:
            assert float(row[key]) == pytest.approx(e["metrics"][row["region"]][key]), key
        assert row["cpu"] == "test cpu" and row["threads"] == "2"
        assert float(row["time_s"]) == e["time_s"] and int(row["spp"]) == e["spp"]


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.urls = []
        self.tags = []
        self.ids = set()

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        for name, value in attrs:
            if name in ("src", "href", "srcset", "poster", "data"):
                self.urls.append(value)
            if name == "id":
                self.ids.add(value)


def test_report_html_references_only_existing_local_files(run):
    directory, _, results, _ = run
    text = (directory / "report.html").read_text(encoding="utf-8")
    assert "http://" not in text and "https://" not in text
    assert "url(" not in text and "@import" not in text
    parser = _Links()
    parser.feed(text)
    assert "script" not in parser.tags and "link" not in parser.tags
    assert {"summary", "montage", "plot", "tables", "heatmaps"} <= parser.ids
    assert len(parser.urls) >= 4 + 2 * len(results["images"])
    for url in parser.urls:
        assert ":" not in url and not url.startswith("/"), url
        assert (directory / url.replace("%20", " ")).is_file(), url
    for finding in results["findings"]:
        assert finding["sentence"].replace("&", "&amp;") in text


def test_figure_files_are_real_images(run):
    directory, _, results, _ = run
    for name in [results["outputs"]["montage"], results["outputs"]["plot_png"],
                 *results["outputs"]["heatmaps"].values()]:
        pixels = image_io.read_display(str(directory / name))
        assert pixels.shape[0] > 100 and pixels.shape[1] > 100, name
        assert pixels.std() > 0.05, name  # not blank
    svg = (directory / results["outputs"]["plot_svg"]).read_text(encoding="utf-8")
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg


def test_no_staging_folder_is_left_behind(run):
    directory, _, _, _ = run
    assert not [n for n in os.listdir(directory) if n.startswith(".")]


def test_crops_from_the_manifest_are_used(tmp_path):
    crops = [{"name": "corner", "x": 40, "y": 30, "w": 16, "h": 12}]
    synthetic.write_run(str(tmp_path), crops=crops, cxx=False, unfiltered_spp=(1, 4),
                        filtered_spp=(1,))
    result = run_report(tmp_path)
    assert result.returncode == 0, result.stderr
    results = json.loads((tmp_path / "results.json").read_text())
    assert results["crops"] == crops
    assert "cxx_check" not in results["images"][0]
    # Two unfiltered points that never reach filtered 1 spp: the power law through them.
    finding = results["findings"][0]
    assert finding["match"] is None
    assert finding["slope"] == pytest.approx(-0.5, abs=0.01)  # RMS 0.2 / sqrt(spp)
    assert finding["extrapolated_spp"] == pytest.approx((0.2 / 0.06) ** 2, rel=0.03)
    assert "about 11 spp" in finding["sentence"]


def test_plane_run_with_signed_grey_images_and_no_masks(tmp_path):
    rng = np.random.default_rng(5)
    w, h = 40, 24
    gt = np.cumsum(np.cumsum(rng.normal(size=(h, w)), axis=0), axis=1) * 0.05
    gt -= gt.mean()  # signed, as raw noise values are

    def save(name, y):
        image_io.write_exr(str(tmp_path / f"{name}.exr"), y, ("Y",))
        image_io.write_png(str(tmp_path / f"{name}.png"), np.clip(0.5 + 0.25 * y, 0, 1))

    save("gt", gt)
    lowest = float(gt.min())
    images = []
    for mode, spp, amp in (("unfiltered", 1, 0.5), ("unfiltered", 8, 0.2), ("filtered", 1, 0.05)):
        name = f"{mode}_{spp}"
        y = gt + amp * np.where(np.sin(np.arange(w) * 2.9) >= 0, 1.0, -1.0)[np.newaxis, :]
        lowest = min(lowest, float(y.min()))
        save(name, y)
        images.append({"name": name, "mode": mode, "spp": spp, "exr": f"{name}.exr",
                       "png": f"{name}.png", "time_s": 0.5 * spp})
    manifest = {"schema": "gabortrace-compare/1", "kind": "plane", "scene": "plane",
                "camera": "grazing", "resolution": [w, h], "seed": 3, "pixel_filter_sigma": 0.5,
                "command_line": "gabortrace plane --compare", "software": "test",
                "machine": {"cpu": "c", "cores": 1, "threads": 1},
                "ground_truth": {"name": "gt", "exr": "gt.exr", "png": "gt.png", "spp": 64,
                                 "time_s": 32.0}, "images": images}
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    result = run_report(tmp_path)
    assert result.returncode == 0, result.stderr
    results = json.loads((tmp_path / "results.json").read_text())
    assert lowest < 0
    assert results["settings"]["hdr_flip_offset"] == pytest.approx(-lowest, rel=1e-5)
    assert [r["name"] for r in results["regions"]] == ["all"]
    rmse = {e["name"]: e["metrics"]["all"]["rmse"] for e in results["images"]}
    assert rmse["unfiltered_1"] == pytest.approx(0.5, rel=1e-5)
    assert rmse["filtered_1"] == pytest.approx(0.05, rel=1e-4)
    assert results["findings"][0]["match"] is None  # 8 spp (0.2) never reaches 0.05
    assert "never reaches the RMSE of filtered 1 spp" in results["findings"][0]["sentence"]
    assert results["crops"] == []


def test_results_json_keeps_the_cxx_figures_under_cxx(tmp_path):
    # The C++ command writes its own results.json before the report runs; the report's file
    # keeps it whole under "cxx", and a second report run keeps it again.
    synthetic.write_run(str(tmp_path))
    cxx = {"schema": "gabortrace-compare-cxx/1", "images": [{"name": "unfiltered_1spp",
                                                             "rmse": {"all": 0.5}}]}
    (tmp_path / "results.json").write_text(json.dumps(cxx), encoding="utf-8")
    for _ in range(2):
        result = run_report(tmp_path)
        assert result.returncode == 0, result.stderr
        with open(tmp_path / "results.json", encoding="utf-8") as f:
            results = json.load(f)
        assert results["schema"] == "gabortrace-compare-results/1"
        assert results["cxx"] == cxx


def test_results_json_has_no_cxx_without_a_cxx_file(run):
    _, _, results, _ = run
    assert "cxx" not in results
