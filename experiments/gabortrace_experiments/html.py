"""report.html: one self-contained page (inline CSS, images by relative path, no script, no
remote resource) that opens from the file system. The montage and the plot sit in boxes of
fixed size and place (LAYOUT) so a person finds them at once and the browser test can too."""

import html
import os

# Pixel geometry of the page at a 1280 px wide window (the browser test reads it from here).
LAYOUT = {
    "page_width": 1280,
    "margin": 20,
    "summary_height": 240,
    "montage": {"top": 240, "box_height": 840, "width": 1240, "height": 795},
    "plot": {"top": 1080, "box_height": 500, "width": 1240, "height": 455},
}

_CSS = """
body { margin: 0; width: %(page)dpx; background: #fff; color: #1b1b1b;
       font: 14px/1.45 "DejaVu Sans", "Liberation Sans", Arial, sans-serif; }
#summary { box-sizing: border-box; height: %(summary)dpx; overflow: auto; padding: 10px %(m)dpx; }
h1 { font-size: 21px; margin: 0 0 4px 0; }
h2 { font-size: 17px; margin: 18px 0 6px 0; }
.meta { color: #555; font-size: 12.5px; margin: 0 0 6px 0; }
#summary ul { margin: 4px 0 0 0; padding-left: 20px; }
figure { box-sizing: border-box; margin: 0; padding: 0 %(m)dpx; }
figure > img { display: block; object-fit: contain; object-position: center top; }
figcaption { height: 40px; overflow: hidden; color: #444; font-size: 12.5px; padding-top: 3px; }
#montage { height: %(mbox)dpx; }
#montage > img { width: %(mw)dpx; height: %(mh)dpx; }
#plot { height: %(pbox)dpx; }
#plot > img { width: %(pw)dpx; height: %(ph)dpx; }
section { padding: 0 %(m)dpx; }
table { border-collapse: collapse; font-size: 12.5px; margin-bottom: 8px; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: right; }
th { background: #f0f0f0; }
td.name, th.name { text-align: left; }
tr.filtered td { background: #f3f8ff; }
td.best { font-weight: bold; }
.heatmaps { display: flex; flex-wrap: wrap; gap: 10px; }
.heatmaps figure { padding: 0; width: 610px; }
.heatmaps img { width: 610px; height: auto; }
.heatmaps figcaption { height: auto; }
dt { font-weight: bold; margin-top: 6px; }
dd { margin-left: 18px; }
code { font-size: 12px; }
"""

COLUMNS = [
    # key, heading, format, better ("low" / "high")
    ("rmse", "RMSE", "{:.4g}", "low"),
    ("rel_mse", "rel. MSE", "{:.4g}", "low"),
    ("psnr", "PSNR (dB)", "{:.2f}", "high"),
    ("ssim", "SSIM", "{:.4f}", "high"),
    ("flip_hdr", "HDR FLIP", "{:.4f}", "low"),
    ("display_rmse", "display RMSE", "{:.4g}", "low"),
    ("display_psnr", "display PSNR", "{:.2f}", "high"),
    ("display_ssim", "display SSIM", "{:.4f}", "high"),
    ("flip_ldr", "LDR FLIP", "{:.4f}", "low"),
]


def _e(text):
    return html.escape(str(text), quote=True)


def _src(path):
    """A relative URL for a file in the report's folder (quoting what a URL cannot hold)."""
    return _e(path.replace(os.sep, "/").replace("%", "%25").replace(" ", "%20")
              .replace("#", "%23").replace("?", "%3F"))


def _time(seconds):
    return f"{seconds:.3g} s"


def _table(results, region, label):
    entries = results["images"]
    best = {}
    for key, _, _, better in COLUMNS:
        values = [e["metrics"][region][key] for e in entries
                  if e["metrics"][region][key] is not None]
        if values:
            best[key] = min(values) if better == "low" else max(values)
    pixels = entries[0]["metrics"][region]["pixels"]
    rows = [f'<h3 id="table-{_e(region)}">{_e(label)} <span class="meta">({pixels} pixels)'
            f'</span></h3>', '<table><thead><tr><th class="name">mode</th><th>spp</th>'
            '<th>time</th>' + "".join(f"<th>{_e(h)}</th>" for _, h, _, _ in COLUMNS)
            + "</tr></thead><tbody>"]
    for e in entries:
        cells = []
        for key, _, fmt, _ in COLUMNS:
            v = e["metrics"][region][key]
            text = "–" if v is None else fmt.format(v)
            cls = ' class="best"' if v is not None and len(entries) > 1 and v == best.get(key) \
                else ""
            cells.append(f"<td{cls}>{text}</td>")
        rows.append(f'<tr class="{_e(e["mode"])}"><td class="name">{_e(e["mode"])}</td>'
                    f'<td>{e["spp"]}</td><td>{_time(e["time_s"])}</td>{"".join(cells)}</tr>')
    rows.append("</tbody></table>")
    return "\n".join(rows)


def _cxx_section(results):
    checks = [(e["name"], e["cxx_check"]) for e in results["images"] if e.get("cxx_check")]
    if not checks:
        return ""
    worst = max((abs(c["rel_diff"]) for _, check in checks for c in check.values()),
                default=0.0)
    lines = ["<h2>C++ figures</h2>",
             f"<p>The C++ command's own RMSE, relative MSE and PSNR agree with these to a "
             f"relative difference of at most {worst:.2g} (details in results.json, "
             f"<code>cxx_check</code>).</p>"]
    return "\n".join(lines)


def split_rows(results):
    """(image name, mode, spp, {region: (texture RMSE, lighting RMSE)}) of a path-traced run's
    texture/lighting split (the C++ figures under "cxx"); empty for other runs."""
    rows = []
    for e in (results.get("cxx") or {}).get("images", []):
        split = e.get("texture_lighting_split")
        if split:
            rows.append((e["name"], e["mode"], e["spp"],
                         {r: (v["texture_rmse"], v["lighting_rmse"]) for r, v in split.items()}))
    return rows


def _split_section(results):
    rows = split_rows(results)
    if not rows:
        return ""
    regions = [r for r in ("all", "small", "medium", "large") if r in rows[0][3]]

    def cell(v):
        return "–" if v is None else f"{v:.4g}"
    head = "".join(f"<th>{_e(r)}: texture</th><th>{_e(r)}: lighting</th>" for r in regions)
    body = "".join(
        f"<tr><td>{_e(mode)}</td><td>{spp}</td>" +
        "".join(f"<td>{cell(s[r][0])}</td><td>{cell(s[r][1])}</td>" for r in regions) + "</tr>"
        for _, mode, spp, s in rows)
    return ("<h2 id=\"split\">Texture and lighting parts of the error</h2><p>RMSE of each part "
            "of the error against the ground truth: the texture part (a − a<sub>gt</sub>) · "
            "G / a<sub>gt</sub> and the lighting part (the rest), a being the first-hit albedo "
            "layer and G the ground truth's beauty. The parts add up to the error pixel by "
            "pixel; the texture filter acts on the first.</p>"
            f"<table><tr><th>mode</th><th>spp</th>{head}</tr>{body}</table>")


def render(results, outputs):
    """The page as a string. outputs: file names (relative to the report's folder) of
    montage, plot_png, plot_svg, heatmaps {image name: file}, results_json, results_csv."""
    m = results["manifest"]
    gt = results["ground_truth"]
    machine = results["machine"]
    css = _CSS % {"page": LAYOUT["page_width"], "m": LAYOUT["margin"],
                  "summary": LAYOUT["summary_height"],
                  "mbox": LAYOUT["montage"]["box_height"], "mw": LAYOUT["montage"]["width"],
                  "mh": LAYOUT["montage"]["height"], "pbox": LAYOUT["plot"]["box_height"],
                  "pw": LAYOUT["plot"]["width"], "ph": LAYOUT["plot"]["height"]}
    title = f"gabortrace compare: {m['scene']}"
    w, h = m["resolution"]
    meta = (f"{_e(m['kind'])} · camera {_e(m['camera'])} · {w}×{h} · seed {_e(m['seed'])} · "
            f"pixel filter σ {_e(m['pixel_filter_sigma'])} px · ground truth {gt['spp']} spp "
            f"({_time(gt['time_s'])}) · {_e(machine.get('cpu', '?'))}, "
            f"{_e(machine.get('cores', '?'))} cores, {_e(machine.get('threads', '?'))} threads "
            f"· {_e(m['software'])}")
    findings = "\n".join(f"<li>{_e(f['sentence'])}</li>" for f in results["findings"])
    parts = [
        "<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
        f"<title>{_e(title)}</title>", f"<style>{css}</style>", "</head>", "<body>",
        '<header id="summary">', f"<h1>{_e(title)}</h1>", f'<p class="meta">{meta}</p>',
        '<h2 id="what-this-shows">What this shows</h2>', f"<ul>{findings}</ul>", "</header>",
        '<figure id="montage">',
        f'<img id="montage-img" src="{_src(outputs["montage"])}" alt="montage: ground truth, '
        'unfiltered and filtered renders with zoomed crops">',
        "<figcaption>Montage (display previews): one row per mode, the ground truth first, "
        "then that mode at each spp, equal spp one above the other; below, nearest-neighbour "
        f'zooms of the marked regions. <a href="{_src(outputs["montage"])}">Full size</a>'
        "</figcaption>", "</figure>",
        '<figure id="plot">',
        f'<img id="plot-img" src="{_src(outputs["plot_png"])}" alt="error against render '
        'time, unfiltered and filtered">',
        "<figcaption>Time to quality: error against render time (log-log), one point per "
        "image, labelled by its spp. The dotted line is the level of the cheapest filtered "
        f'image. <a href="{_src(outputs["plot_svg"])}">SVG</a></figcaption>', "</figure>",
        '<section id="tables">', "<h2>Figures</h2>",
        _table(results, "all", "Whole image (valid pixels)"),
    ]
    for region in results["regions"][1:]:
        parts.append(_table(results, region["name"], f"Mask: {region['name']}"))
    parts.append(_split_section(results))
    parts.append("</section>")
    parts += ['<section id="heatmaps">', "<h2>Error maps</h2>",
              "<p>Per image: the HDR FLIP map (0 to 1) and the absolute error of linear "
              "luminance, on one colour scale for every image of this run (up to "
              f"{results['settings']['abs_error_scale']:.3g}); grey pixels are outside the "
              'valid mask.</p><div class="heatmaps">']
    for e in results["images"]:
        parts.append(f'<figure><img src="{_src(outputs["heatmaps"][e["name"]])}" '
                     f'alt="error maps of {_e(e["name"])}"><figcaption>{_e(e["name"])}: '
                     f'HDR FLIP {e["metrics"]["all"]["flip_hdr"]:.4f}, RMSE '
                     f'{e["metrics"]["all"]["rmse"]:.4g}</figcaption></figure>')
    parts.append("</div></section>")
    parts.append('<section id="details">')
    parts.append(_cxx_section(results))
    files = [(outputs["results_json"], "all figures (JSON)"),
             (outputs["results_csv"], "all figures (CSV)"),
             (gt["exr"], "ground truth EXR"), (gt["png"], "ground truth PNG")]
    for e in results["images"]:
        files += [(e["exr"], f"{e['name']} EXR"), (e["png"], f"{e['name']} PNG")]
    parts.append("<h2>Files</h2><p>" + " · ".join(
        f'<a href="{_src(f)}">{_e(label)}</a>' for f, label in files) + "</p>")
    parts.append("<h2>Definitions</h2><dl>" + "".join(
        f"<dt>{_e(k)}</dt><dd>{_e(v)}</dd>" for k, v in results["definitions"].items())
        + "</dl>")
    parts.append(f'<p class="meta">Command: <code>{_e(m["command_line"])}</code></p>')
    parts += ["</section>", "</body>", "</html>", ""]
    return "\n".join(parts)
