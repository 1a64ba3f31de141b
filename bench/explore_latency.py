#!/usr/bin/env python3
"""Latency of `gabortrace explore` (issue #18's budget): from a parameter change to the new
512x512 noise and its spectrum, measured through the HTTP API (this script as the client,
doing what the page does: the noise and the spectrum of the same parameters, requested at once) and in the
browser (headless chromium via Selenium: the page's own performance.now() from the change to
the spectrum drawn); and from a change to the first look-dev frame of the default scene.

    .venv/bin/python bench/explore_latency.py [--exe build/gabortrace] [--changes 60]
        [--screenshots docs/images]

Prints a Markdown table. A benchmark: nothing here asserts a time. The machine's load average
is printed with the figures, since the server shares its cores with whatever else runs.
"""

import argparse
import concurrent.futures
import os
import statistics
import subprocess
import sys
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def percentile(values, p):
    s = sorted(values)
    k = min(len(s) - 1, max(0, round(p / 100 * (len(s) - 1))))
    return s[k]


def summary(name, ms):
    return (f"| {name} | {len(ms)} | {statistics.median(ms):.0f} | {percentile(ms, 95):.0f} | "
            f"{max(ms):.0f} |")


def get(url):
    with urllib.request.urlopen(url, timeout=120) as r:
        return r.read(), dict(r.headers)


def start_server(exe):
    proc = subprocess.Popen([exe, "explore", "--port", "0"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    if "http://" not in line:
        proc.kill()
        sys.exit(f"no URL from {exe}: {line!r}")
    return proc, line.split("serving ")[1].split()[0]


def change(i):
    """The i-th parameter change: a slider step through seeds, orientations and frequencies."""
    kinds = [("anisotropic", f"w0={0.1 * i}"), ("isotropic", f"F0={0.04 + 0.001 * (i % 40)}")]
    kind, field = kinds[i % 2]
    return f"type={kind}&{field}&seed={1 + i}&impulses=64&res=512&scale=1"


def api_latency(url, n):
    total, noise_server, spectrum_server, sequential = [], [], [], []
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=1)
    for i in range(n):
        q = change(i)
        t0 = time.perf_counter()
        # As the page does: both at once (the server renders the raster once).
        spectrum = pool.submit(get, f"{url}api/spectrum?{q}&channel=bench-spectrum")
        _, h1 = get(f"{url}api/noise?{q}&channel=bench-noise")
        _, h2 = spectrum.result()
        total.append((time.perf_counter() - t0) * 1000)
        # The page before: the spectrum once the noise had come (the raster from the cache).
        q = change(i + n)
        t0 = time.perf_counter()
        get(f"{url}api/noise?{q}&channel=bench-noise")
        get(f"{url}api/spectrum?{q}&channel=bench-spectrum")
        sequential.append((time.perf_counter() - t0) * 1000)
        noise_server.append(float(h1["X-Milliseconds"]))
        spectrum_server.append(float(h2["X-Milliseconds"]))
    return total, noise_server, spectrum_server, sequential


def preview_latency(url, n):
    client, server = [], []
    for i in range(n):
        t0 = time.perf_counter()
        _, h = get(f"{url}api/preview?type=anisotropic&w0={0.2 * i}&seed={100 + i}&spp=0")
        client.append((time.perf_counter() - t0) * 1000)
        server.append(float(h["X-First-Frame-Ms"]))
        time.sleep(0.3)  # let the refinement run a little, as while a user looks
    return client, server


def browser(url, n, screenshots):
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        print("(no selenium: browser figures skipped)", file=sys.stderr)
        return None
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                "--force-device-scale-factor=1", "--window-size=1640,1240", "--hide-scrollbars"):
        options.add_argument(arg)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    try:
        d.get(url)
        wait(d, "return explore.updates >= 1 && explore.previewSpp >= 1")
        if screenshots:
            shoot(d, screenshots)
            d.get(url)
            wait(d, "return explore.updates >= 1")
            shoot_relief(d, screenshots)
            d.get(url)
            wait(d, "return explore.updates >= 1")
        d.execute_script("explore.set('type', 'anisotropic')")
        wait(d, "return !explore.inFlight.noise && !explore.inFlight.spectrum")
        start = d.execute_script("return explore.timings.length")
        for i in range(n):
            before = d.execute_script("return explore.updates")
            d.execute_script("explore.set('w0', arguments[0])", 0.05 * (i + 1))
            wait(d, f"return explore.updates > {before}")
            time.sleep(0.15)  # one change at a time, as a user steps a slider
        return (d.execute_script("return explore.timings")[start:],
                d.execute_script("return explore.phases")[start:])
    finally:
        d.quit()


def wait(d, script, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if d.execute_script(script):
            return
        time.sleep(0.02)
    raise RuntimeError(f"timed out: {script}")


def shoot_relief(d, folder):
    """The relief slot: its controls, the height view to scale, the look-dev ground bumped."""
    d.execute_script("explore.set('slot', 'normalTexture')")
    for control, value in (("reliefHeight", 3), ("F0", 0.1)):
        before = d.execute_script("return explore.updates")
        d.execute_script("explore.set(arguments[0], arguments[1])", control, value)
        wait(d, f"return explore.updates > {before}")
    wait(d, "return document.getElementById('height-caption').textContent.includes('height 3 ')")
    wait(d, "return explore.previewSpp >= 4 || explore.previewSpp >= explore.config.lookdev.maxSpp",
         timeout=120)
    time.sleep(1.0)
    d.save_screenshot(os.path.join(folder, "explore-relief.png"))


def shoot(d, folder):
    os.makedirs(folder, exist_ok=True)
    wait(d, "return explore.previewSpp >= 4 || explore.previewSpp >= explore.config.lookdev.maxSpp")
    time.sleep(1.0)
    d.save_screenshot(os.path.join(folder, "explore-page.png"))
    d.execute_script("explore.set('type', 'anisotropic'); explore.set('colormap', 'deep')")
    for control, value in (("a", 0.03), ("F0", 0.12), ("w0", 0.5), ("zoom", 40), ("tilt", 70)):
        before = d.execute_script("return explore.updates")
        d.execute_script("explore.set(arguments[0], arguments[1])", control, value)
        wait(d, f"return explore.updates > {before}")
    wait(d, "return !explore.inFlight.unfiltered && !explore.inFlight.filtered && "
            "!explore.inFlight.preview")
    time.sleep(3.0)
    d.save_screenshot(os.path.join(folder, "explore-filtering.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "gabortrace"))
    ap.add_argument("--changes", type=int, default=60)
    ap.add_argument("--screenshots", help="also save screenshots of the page into this folder")
    args = ap.parse_args()
    proc, url = start_server(args.exe)
    try:
        get(f"{url}api/noise?res=512")  # first request: page-ins, TBB's threads
        load = os.getloadavg()
        total, noise_ms, spectrum_ms, sequential = api_latency(url, args.changes)
        preview_client, preview_server = preview_latency(url, max(args.changes // 4, 5))
        page = browser(url, max(args.changes // 2, 10), args.screenshots)
        load_after = os.getloadavg()
    finally:
        proc.send_signal(2)
        proc.wait(timeout=30)
    print(f"load average {load[0]:.2f} before, {load_after[0]:.2f} after; "
          f"{os.cpu_count()} cores\n")
    print("| from a change to | changes | median ms | p95 ms | max ms |")
    print("|---|---|---|---|---|")
    print(summary("noise + spectrum, HTTP client (512x512, 64 impulses)", total))
    print(summary("  the noise request, server side", noise_ms))
    print(summary("  the spectrum request, server side (waits for the raster)", spectrum_ms))
    print(summary("noise, then spectrum, HTTP client (alternating with the above)", sequential))
    if page:
        timings, phases = page
        print(summary("noise + spectrum on screen, browser (performance.now())", timings))
        for key, what in (("wait", "change to the request (the frame's turn, the main thread)"),
                          ("noise", "noise request (f32)"), ("colour", "colouring on the page"),
                          ("spectrum", "spectrum (sent with the noise) still to come"),
                          ("draw", "spectrum decoded and drawn")):
            print(summary(f"  of which {what}", [p[key] for p in phases]))
    print(summary("first look-dev frame, HTTP client (320x180, 1 spp)", preview_client))
    print(summary("  server side (change to frame published)", preview_server))


if __name__ == "__main__":
    main()
