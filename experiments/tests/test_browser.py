"""The report in a real browser: Debian's chromium, headless, takes a screenshot of
report.html opened from the file system, and the montage and the plot must be where the page
puts them (html.LAYOUT), matching the image files. CTest label "browser"; skipped without
chromium."""

import os
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

import synthetic
from gabortrace_experiments import html, report
from gabortrace_experiments import io as image_io

pytestmark = pytest.mark.browser

WINDOW = (1280, 2000)


def find_chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def screenshot(page, out_png, workdir):
    chromium = find_chromium()
    if chromium is None:
        pytest.skip("chromium is not installed (scripts/setup-deps chromium)")
    profile = os.path.join(workdir, "chromium-profile")
    os.makedirs(profile)
    args = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
            "--no-first-run", "--disable-background-networking", "--disable-component-update",
            "--disable-sync", "--hide-scrollbars", "--force-device-scale-factor=1",
            f"--user-data-dir={profile}", f"--screenshot={out_png}",
            f"--window-size={WINDOW[0]},{WINDOW[1]}", "file://" + os.path.abspath(page)]
    env = dict(os.environ, HOME=workdir)
    result = subprocess.run(args, capture_output=True, text=True, timeout=180, env=env)
    assert result.returncode == 0 and os.path.isfile(out_png), result.stderr[-2000:]
    return image_io.read_display(out_png)


def blocks(grey, size=8):
    """Block means: compares pictures independently of the browser's resampling filter."""
    h, w = (grey.shape[0] // size) * size, (grey.shape[1] // size) * size
    return grey[:h, :w].reshape(h // size, size, w // size, size).mean(axis=(1, 3))


def grey(rgb):
    return rgb @ np.array([0.2126, 0.7152, 0.0722])


def shown_rect(image_path, box):
    """Where object-fit: contain, object-position: center top puts an image in its box."""
    with Image.open(image_path) as im:
        width, height = im.size
    scale = min(box["width"] / width, box["height"] / height)
    shown_w, shown_h = round(width * scale), round(height * scale)
    left = html.LAYOUT["margin"] + (box["width"] - shown_w) // 2
    return left, box["top"], shown_w, shown_h


def expected_pixels(image_path, size):
    with Image.open(image_path) as im:
        shown = im.convert("RGB").resize(size, Image.Resampling.BOX)
    return np.asarray(shown, dtype=np.float64) / 255.0


@pytest.fixture(scope="module")
def shot(tmp_path_factory):
    directory = tmp_path_factory.mktemp("browser")
    synthetic.write_run(str(directory))
    report.run(str(directory))
    work = tmp_path_factory.mktemp("chromium")
    pixels = screenshot(str(directory / "report.html"), str(work / "report.png"), str(work))
    return directory, pixels


def test_screenshot_is_the_whole_window_and_not_blank(shot):
    _, pixels = shot
    assert pixels.shape[:2] == (WINDOW[1], WINDOW[0])
    g = grey(pixels)
    assert g.std() > 0.1
    assert np.mean(g < 0.9) > 0.05  # a good share of the page is not white background


@pytest.mark.parametrize("name,box", [("montage.png", "montage"), ("time_quality.png", "plot")])
def test_montage_and_plot_are_shown_in_their_boxes(shot, name, box):
    directory, pixels = shot
    left, top, w, h = shown_rect(directory / name, html.LAYOUT[box])
    region = pixels[top:top + h, left:left + w]
    assert region.shape[:2] == (h, w)
    assert grey(region).std() > 0.05  # not uniform
    expected = expected_pixels(directory / name, (w, h))
    a, b = blocks(grey(region)).ravel(), blocks(grey(expected)).ravel()
    correlation = float(np.corrcoef(a, b)[0, 1])
    assert correlation > 0.9, f"{name} on screen correlates {correlation:.3f} with the file"


def test_the_montage_is_not_the_plot(shot):
    # Guards the test above: the comparison must tell the two images apart.
    directory, pixels = shot
    left, top, w, h = shown_rect(directory / "montage.png", html.LAYOUT["montage"])
    region = pixels[top:top + h, left:left + w]
    plot = expected_pixels(directory / "time_quality.png", (w, h))
    a, b = blocks(grey(region)).ravel(), blocks(grey(plot)).ravel()
    assert float(np.corrcoef(a, b)[0, 1]) < 0.5
