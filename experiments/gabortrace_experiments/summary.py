"""The 'what this shows' findings, computed from the figures: which unfiltered sample count
(and render time) first reaches the error of the cheapest filtered image."""

import math

METRIC_LABELS = {"rmse": "RMSE", "flip_hdr": "HDR FLIP", "flip_ldr": "LDR FLIP"}


def _value(entry, region, metric):
    figures = entry["metrics"].get(region)
    if figures is None:
        return None
    return figures.get(metric)


def _fmt_time(seconds):
    return f"{seconds:.0f} s" if seconds >= 100 else f"{seconds:.3g} s"


def _fmt(value):
    return f"{value:.4g}"


def time_to_quality(entries, metric, region="all"):
    """Finds the unfiltered image with the fewest spp whose `metric` (lower is better) over
    `region` is at most that of the filtered image with the fewest spp. When none does and
    the last two unfiltered points improve, extrapolates a power law through them."""
    filtered = sorted((e for e in entries if e["mode"] == "filtered"
                       and _value(e, region, metric) is not None), key=lambda e: e["spp"])
    unfiltered = sorted((e for e in entries if e["mode"] == "unfiltered"
                         and _value(e, region, metric) is not None), key=lambda e: e["spp"])
    if not filtered or not unfiltered:
        return None
    ref = filtered[0]
    target = _value(ref, region, metric)
    result = {"metric": metric, "region": region, "reference": ref["name"],
              "reference_spp": ref["spp"], "reference_time_s": ref["time_s"], "target": target,
              "match": None, "match_spp": None, "match_time_s": None, "time_ratio": None,
              "extrapolated_spp": None, "extrapolated_time_s": None,
              "best_unfiltered": unfiltered[-1]["name"],
              "best_unfiltered_spp": unfiltered[-1]["spp"],
              "best_unfiltered_time_s": unfiltered[-1]["time_s"],
              "best_unfiltered_value": _value(unfiltered[-1], region, metric)}
    for e in unfiltered:
        if _value(e, region, metric) <= target:
            result.update(match=e["name"], match_spp=e["spp"], match_time_s=e["time_s"])
            if ref["time_s"] > 0:
                result["time_ratio"] = e["time_s"] / ref["time_s"]
            return result
    if len(unfiltered) >= 2:
        a, b = unfiltered[-2], unfiltered[-1]
        va, vb = _value(a, region, metric), _value(b, region, metric)
        if 0 < vb < va and target > 0 and b["spp"] > a["spp"]:
            slope = math.log(vb / va) / math.log(b["spp"] / a["spp"])
            spp = b["spp"] * (target / vb) ** (1.0 / slope)
            result["extrapolated_spp"] = spp
            result["slope"] = slope
            result["extrapolated_time_s"] = b["time_s"] * spp / b["spp"]
    return result


def sentence(t, region_label=None):
    """One plain sentence for a time_to_quality result."""
    label = METRIC_LABELS.get(t["metric"], t["metric"])
    where = f"In the {region_label} region, u" if region_label else "U"
    ref = f"filtered {t['reference_spp']} spp ({_fmt_time(t['reference_time_s'])})"
    if t["match"] is None:
        best = f"{t['best_unfiltered_spp']} spp ({_fmt_time(t['best_unfiltered_time_s'])})"
        text = (f"{where}nfiltered never reaches the {label} of filtered {t['reference_spp']} "
                f"spp ({_fmt(t['target'])} in {_fmt_time(t['reference_time_s'])}): its best, "
                f"{best}, has {_fmt(t['best_unfiltered_value'])}")
        if t["extrapolated_spp"] is not None:
            text += (f"; extrapolating its last two points (error ∝ spp^{t['slope']:.2f}), it "
                     f"would need about {t['extrapolated_spp']:.0f} spp "
                     f"(about {_fmt_time(t['extrapolated_time_s'])})")
        return text + "."
    text = (f"{where}nfiltered needs {t['match_spp']} spp ({_fmt_time(t['match_time_s'])}) "
            f"to reach the {label} of {ref}")
    if t["time_ratio"] is not None:
        text += f": {t['time_ratio']:.1f}× the render time"
    return text + "."


def same_spp_ratios(entries, metric="rmse", region="all"):
    """At every spp rendered both ways: unfiltered error / filtered error."""
    out = []
    by_mode = {m: {e["spp"]: e for e in entries if e["mode"] == m}
               for m in ("unfiltered", "filtered")}
    for spp in sorted(set(by_mode["unfiltered"]) & set(by_mode["filtered"])):
        u = _value(by_mode["unfiltered"][spp], region, metric)
        f = _value(by_mode["filtered"][spp], region, metric)
        if u is not None and f is not None and f > 0:
            out.append({"spp": spp, "unfiltered": u, "filtered": f, "ratio": u / f})
    return out


def findings(entries, far_region=None):
    """The structured findings and their sentences, in the order the report shows them."""
    items = []
    for metric in ("rmse", "flip_hdr"):
        t = time_to_quality(entries, metric)
        if t is not None:
            items.append({"kind": "time_to_quality", **t, "sentence": sentence(t)})
    if far_region is not None:
        t = time_to_quality(entries, "rmse", far_region)
        if t is not None:
            items.append({"kind": "time_to_quality", **t, "sentence": sentence(t, far_region)})
    for r in same_spp_ratios(entries):
        items.append({"kind": "same_spp", "metric": "rmse", "region": "all", **r,
                      "sentence": (f"At {r['spp']} spp, the unfiltered RMSE is "
                                   f"{r['ratio']:.1f}× the filtered one "
                                   f"({_fmt(r['unfiltered'])} against {_fmt(r['filtered'])}).")})
    if not items:
        modes = {e["mode"] for e in entries}
        missing = [m for m in ("unfiltered", "filtered") if m not in modes]
        items.append({"kind": "none", "sentence": "This run has no " + " and no ".join(missing)
                      + " images, so there is no time-to-quality comparison."
                      if missing else "No figures to compare."})
    return items


def split_findings(cxx_images, region="all"):
    """At every spp rendered both ways in a path-traced run: the texture and the lighting parts
    of the error (the C++ texture_lighting_split), unfiltered against filtered."""
    by_mode = {m: {e.get("spp"): e["texture_lighting_split"][region] for e in cxx_images
                   if region in e.get("texture_lighting_split", {}) and e.get("mode") == m}
               for m in ("unfiltered", "filtered")}
    items = []
    for spp in sorted(set(by_mode["unfiltered"]) & set(by_mode["filtered"])):
        u, f = by_mode["unfiltered"][spp], by_mode["filtered"][spp]
        if None in (u["texture_rmse"], f["texture_rmse"], u["lighting_rmse"], f["lighting_rmse"]):
            continue
        ratio = u["texture_rmse"] / f["texture_rmse"] if f["texture_rmse"] > 0 else float("inf")
        items.append({"kind": "texture_lighting_split", "spp": spp, "region": region,
                      "unfiltered": u, "filtered": f,
                      "sentence": (f"At {spp} spp, the texture part of the error is "
                                   f"{_fmt(u['texture_rmse'])} unfiltered against "
                                   f"{_fmt(f['texture_rmse'])} filtered ({ratio:.1f}×); the "
                                   f"lighting part {_fmt(u['lighting_rmse'])} against "
                                   f"{_fmt(f['lighting_rmse'])}.")})
    return items
