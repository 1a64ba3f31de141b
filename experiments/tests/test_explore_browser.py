"""`gabortrace explore` in a real browser: Debian's chromium, headless, driven by Selenium
through chromedriver. The page loads with no console error, a slider moved with the keyboard
changes the noise (and what is on screen is the API's image for the new settings), the spectrum
peak turns with w0, the filtered view stays quiet where the unfiltered one aliases, the preview
renders, and the exported overlay renders with `gabortrace render --overlay`. CTest label
"browser"; skipped, with the reason, without chromium, chromedriver or the built binary."""

import io
import json
import math
import os
import shutil
import subprocess
import time
import urllib.request

import numpy as np
import pytest
from PIL import Image

pytestmark = pytest.mark.browser

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def gabortrace_exe():
    exe = os.environ.get("GABORTRACE_EXE") or os.path.join(ROOT, "build", "gabortrace")
    return exe if os.path.isfile(exe) and os.access(exe, os.X_OK) else None


def find(*names):
    for name in names:
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    exe = gabortrace_exe()
    if exe is None:
        pytest.skip("no built gabortrace (set GABORTRACE_EXE or build into build/)")
    work = tmp_path_factory.mktemp("explore")
    proc = subprocess.Popen([exe, "explore", "--port", "0", "--preview-spp", "4"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=work)
    line = proc.stdout.readline()
    if "http://" not in line:
        proc.kill()
        pytest.fail(f"no URL printed: {line!r} {proc.stderr.read()[-2000:]}")
    url = line.split("serving ")[1].split()[0]
    yield {"url": url, "exe": exe, "work": work}
    proc.send_signal(2)  # Ctrl-C: the server stops cleanly
    assert proc.wait(timeout=30) == 0


@pytest.fixture(scope="module")
def driver(server, tmp_path_factory):
    chromium = find("chromium", "chromium-browser")
    chromedriver = find("chromedriver")
    if chromium is None:
        pytest.skip("chromium is not installed (scripts/setup-deps chromium)")
    if chromedriver is None:
        pytest.skip("chromedriver is not installed (scripts/setup-deps chromium-driver)")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        pytest.skip("selenium is not installed (scripts/setup-python)")
    downloads = tmp_path_factory.mktemp("downloads")
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                "--force-device-scale-factor=1", "--window-size=1700,1400",
                "--disable-background-networking", "--no-first-run"):
        options.add_argument(arg)
    options.add_experimental_option("prefs", {"download.default_directory": str(downloads),
                                              "download.prompt_for_download": False})
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service(chromedriver), options=options)
    d.downloads = downloads
    d.get(server["url"])
    wait_for(d, "return explore.updates >= 1 && explore.previewSpp >= 1")
    yield d
    d.quit()


def wait_for(d, script, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if d.execute_script(script):
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for: {script}; page errors: "
                         f"{d.execute_script('return explore.errors')}")


def change(d, control_id, value):
    """Sets a control as a user would, and waits for the noise and spectrum to be redrawn."""
    before = d.execute_script("return explore.updates")
    d.execute_script("explore.set(arguments[0], arguments[1])", control_id, value)
    wait_for(d, f"return explore.updates > {before} && !document.querySelector('#status.error')")
    time.sleep(0.1)


def canvas_pixels(d, canvas_id):
    element = d.find_element("id", canvas_id)
    d.execute_script("arguments[0].scrollIntoView({block: 'center'})", element)
    png = element.screenshot_as_png
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.float64)


def api_image(server, d, path, extra):
    query = d.execute_script("return new URLSearchParams({...arguments[0]}).toString()",
                             extra)
    base = d.execute_script("return explore.query({})")
    with urllib.request.urlopen(f"{server['url']}{path.lstrip('/')}?{base}&{query}") as r:
        return np.asarray(Image.open(io.BytesIO(r.read())).convert("RGB"), dtype=np.float64)


def normal_spread(exr):
    """Standard deviation of the shading normal's x over the lower half of a render."""
    import OpenImageIO as oiio
    image = oiio.ImageBuf(str(exr))
    names = list(image.spec().channelnames)
    pixels = image.get_pixels(oiio.FLOAT)
    nx = pixels[pixels.shape[0] // 2:, :, names.index("N.X")]
    return float(nx.std())


def orientation(spectrum):
    """Orientation (mod pi) of the brightest bins of the measured (left) panel."""
    grey = spectrum.mean(axis=2)
    h = grey.shape[0]
    panel = grey[:, : (grey.shape[1] - 2) // 2]
    ys, xs = np.nonzero(panel >= panel.max() - 12)
    dx, dy = xs + 0.5 - panel.shape[1] / 2, ys + 0.5 - h / 2
    keep = dx * dx + dy * dy >= 16
    angle = np.arctan2(dy[keep], dx[keep])
    return 0.5 * math.atan2(np.sin(2 * angle).sum(), np.cos(2 * angle).sum())


def test_page_loads_without_console_errors(driver):
    severe = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == []
    assert driver.execute_script("return explore.errors") == []
    assert driver.execute_script("return explore.config.heightView") is True


def test_moving_a_slider_changes_the_image_to_the_apis(driver, server):
    before = canvas_pixels(driver, "noise")
    slider = driver.find_element("id", "a-slider")
    start = driver.execute_script("return explore.updates")
    from selenium.webdriver.common.keys import Keys
    slider.send_keys(Keys.ARROW_RIGHT * 60)  # a real keyboard interaction with the range input
    wait_for(driver, f"return explore.updates > {start} && !explore.inFlight.noise && !explore.inFlight.spectrum")
    time.sleep(0.3)
    wait_for(driver, "return !explore.inFlight.noise && !explore.inFlight.spectrum")
    after = canvas_pixels(driver, "noise")
    assert driver.execute_script("return explore.state.a") > 0.05
    assert abs(before.std() - after.std()) > 0.5 or np.abs(before - after).mean() > 10
    expected = api_image(server, driver, "/api/noise", {"res": 512, "scale": 1})
    assert after.shape == expected.shape
    assert np.abs(after - expected).mean() < 1.0  # the screen shows the API's image
    assert np.abs(before - expected).mean() > 10  # and the comparison can tell images apart


def test_spectrum_peak_turns_with_w0(driver):
    driver.execute_script("explore.set('type', 'anisotropic')")
    change(driver, "a", 0.03)
    change(driver, "F0", 0.2)
    found = []
    for w0 in (0.0, 1.2, 2.4):
        change(driver, "w0", w0)
        found.append(orientation(canvas_pixels(driver, "spectrum")))
        assert abs(math.remainder(found[-1] - w0, math.pi)) < 0.06, (w0, found)


def test_filtered_view_is_quiet_where_the_unfiltered_aliases(driver):
    change(driver, "zoom", 300)
    wait_for(driver, "return !explore.inFlight.unfiltered && !explore.inFlight.filtered")
    time.sleep(0.5)
    wait_for(driver, "return !explore.inFlight.unfiltered && !explore.inFlight.filtered")
    raw, filtered = canvas_pixels(driver, "unfiltered"), canvas_pixels(driver, "filtered")
    assert raw.std() > 20  # aliased noise at full contrast
    assert filtered.std() < 0.1 * raw.std()  # the filter averaged it to the mean grey
    assert abs(filtered.mean() - 127.5) < 8


def test_relief_slot_shows_its_controls_and_the_relief_to_scale(driver, server):
    relief_controls = "[...document.querySelectorAll('.only-relief')]"
    assert driver.execute_script(f"return {relief_controls}.every((e) => e.hidden)")
    change(driver, "slot", "normalTexture")
    assert driver.execute_script(f"return {relief_controls}.every((e) => !e.hidden)")
    caption = "document.getElementById('height-caption').textContent"
    change(driver, "reliefHeight", 0.05)
    wait_for(driver, f"return {caption}.includes('height 0.05 ')")
    time.sleep(0.3)
    flat = canvas_pixels(driver, "height")
    change(driver, "reliefHeight", 8)
    wait_for(driver, f"return {caption}.includes('height 8 ')")
    time.sleep(0.3)
    bumpy = canvas_pixels(driver, "height")
    # Lit relief to scale: 0.05 noise units per sigma is nearly flat, 8 is steep.
    assert bumpy.std() > flat.std() + 5, (flat.std(), bumpy.std())
    wait_for(driver, "return document.getElementById('relief-note').textContent.includes('RMS slope')")
    wait_for(driver, "return document.getElementById('overlay-json').textContent"
                     ".includes('\"height\": 8')")
    overlay = json.loads(driver.find_element("id", "overlay-json").get_attribute("textContent"))
    assert overlay["materials"][0]["normalTexture"] == {"noise": 0, "scale": 1}
    # The exported relief renders, its bumps in the ground's normals (the image's lower half).
    path = server["work"] / "relief-overlay.json"
    path.write_text(json.dumps(overlay))
    spreads = []
    for name, extra in (("plain", []), ("relief", ["--overlay", str(path)])):
        out = server["work"] / f"{name}.exr"
        result = subprocess.run([server["exe"], "render", *extra, "--res", "64", "36", "--spp",
                                 "1", "-q", "-o", str(out)],
                                capture_output=True, text=True, timeout=300)
        assert result.returncode == 0, result.stderr
        spreads.append(normal_spread(out))
    assert spreads[1] > spreads[0] + 0.02, spreads
    change(driver, "slot", "baseColorTexture")
    assert driver.execute_script(f"return {relief_controls}.every((e) => e.hidden)")


def test_smooth_window_changes_the_noise_and_is_exported(driver, server):
    truncated = canvas_pixels(driver, "noise")
    change(driver, "window", "smooth")
    smooth = canvas_pixels(driver, "noise")
    # The same impulses, tapered: a different image, matching the API's for the page's state.
    assert np.abs(smooth - truncated).mean() > 1
    assert np.abs(smooth - api_image(server, driver, "/api/noise", {"res": 512})).mean() < 1
    wait_for(driver, "return document.getElementById('overlay-json').textContent"
                     ".includes('\"window\": \"smooth\"')")
    change(driver, "window", "truncated")
    assert "window" not in driver.execute_script("return explore.query({})")


def test_preview_renders_and_the_exported_overlay_renders(driver, server):
    wait_for(driver, "return explore.previewSpp >= 1")
    preview = canvas_pixels(driver, "preview")
    assert preview.shape[:2] == (180, 320) and preview.std() > 5
    driver.find_element("id", "download-overlay").click()
    path = driver.downloads / "overlay.json"
    deadline = time.time() + 20
    while not path.exists() and time.time() < deadline:
        time.sleep(0.1)
    assert path.exists(), "the download did not arrive"
    overlay = json.loads(path.read_text())
    assert overlay["materials"][0]["material"] == "ground"
    out = server["work"] / "render.exr"
    result = subprocess.run([server["exe"], "render", "--overlay", str(path), "--res", "64", "36",
                             "--spp", "1", "-q", "-o", str(out)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert out.exists()
