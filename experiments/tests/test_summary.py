"""The 'what this shows' findings on hand-made figures, and a run with one mode only."""

import json

import pytest

import synthetic
from gabortrace_experiments import report, summary


def entry(mode, spp, rmse, time_s, flip=None):
    return {"name": f"{mode}_{spp}spp", "mode": mode, "spp": spp, "time_s": time_s,
            "metrics": {"all": {"rmse": rmse, "flip_hdr": flip}}}


def test_first_unfiltered_spp_at_or_below_the_cheapest_filtered_error():
    entries = [entry("unfiltered", 1, 0.4, 1.0), entry("unfiltered", 4, 0.2, 4.0),
               entry("unfiltered", 16, 0.1, 16.0), entry("filtered", 4, 0.05, 5.0),
               entry("filtered", 1, 0.2, 1.25)]
    t = summary.time_to_quality(entries, "rmse")
    # The cheapest filtered image is the 1 spp one even though it is listed last; equal
    # error counts as reached.
    assert (t["reference_spp"], t["target"], t["match_spp"]) == (1, 0.2, 4)
    assert t["time_ratio"] == pytest.approx(3.2)
    assert summary.sentence(t) == ("Unfiltered needs 4 spp (4 s) to reach the RMSE of filtered "
                                   "1 spp (1.25 s): 3.2× the render time.")
    assert summary.sentence(t, "far").startswith("In the far region, unfiltered needs 4 spp")


def test_never_reached_without_improvement_gives_no_extrapolation():
    entries = [entry("unfiltered", 1, 0.3, 1.0), entry("unfiltered", 4, 0.3, 4.0),
               entry("filtered", 1, 0.1, 1.2)]
    t = summary.time_to_quality(entries, "rmse")
    assert t["match"] is None and t["extrapolated_spp"] is None
    assert summary.sentence(t) == ("Unfiltered never reaches the RMSE of filtered 1 spp (0.1 in "
                                   "1.2 s): its best, 4 spp (4 s), has 0.3.")


def test_missing_figures_are_left_out_and_one_mode_gives_no_comparison():
    entries = [entry("unfiltered", 1, 0.3, 1.0, flip=None), entry("filtered", 1, 0.1, 1.0)]
    assert summary.time_to_quality(entries, "flip_hdr") is None
    only = [entry("unfiltered", 1, 0.3, 1.0)]
    findings = summary.findings(only)
    assert [f["kind"] for f in findings] == ["none"]
    assert findings[0]["sentence"] == ("This run has no filtered images, so there is no "
                                       "time-to-quality comparison.")


def test_run_with_unfiltered_images_only(tmp_path):
    synthetic.write_run(str(tmp_path), unfiltered_spp=(1,), filtered_spp=())
    results = report.run(str(tmp_path))
    assert results["findings"][0]["kind"] == "none"
    saved = json.loads((tmp_path / "results.json").read_text())
    assert saved["findings"] == results["findings"]
    assert (tmp_path / "report.html").is_file() and (tmp_path / "montage.png").is_file()


def test_split_findings_pair_unfiltered_and_filtered_at_each_spp():
    def image(mode, spp, texture, lighting):
        return {"name": f"{mode}_{spp}spp", "mode": mode, "spp": spp,
                "texture_lighting_split": {"all": {"texture_rmse": texture,
                                                   "lighting_rmse": lighting}}}
    images = [image("unfiltered", 1, 0.08, 0.3), image("unfiltered", 4, 0.03, 0.09),
              image("filtered", 4, 0.003, 0.085), image("filtered", 16, 0.002, 0.04),
              {"name": "unfiltered_64spp", "mode": "unfiltered", "spp": 64}]
    items = summary.split_findings(images)
    assert [i["spp"] for i in items] == [4]  # the only spp rendered both ways with a split
    assert items[0]["sentence"] == ("At 4 spp, the texture part of the error is 0.03 unfiltered "
                                    "against 0.003 filtered (10.0×); the lighting part 0.09 "
                                    "against 0.085.")
    assert summary.split_findings([{"name": "x", "spp": 1}]) == []
