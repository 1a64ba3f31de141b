"""The Dask farm driver (gabortrace_experiments.farm) on a LocalCluster of 2 worker processes
that the tests start and stop: a render split 4 tiles x 2 sample chunks is the single render
bit for bit, also when a worker process is killed mid-job; an unreachable scheduler and a
missing resource fail with one line, the latter before any task is submitted."""

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

distributed = pytest.importorskip(
    "distributed", reason="dask[distributed] is not installed (experiments/requirements.txt)")

from gabortrace_experiments import farm  # noqa: E402  (after the skip)

ROOT = Path(__file__).resolve().parents[2]
EXPERIMENTS = ROOT / "experiments"
SCENE = ROOT / "scenes" / "default.gltf"
JOB = ["--res", "48", "27", "--spp", "8"]


def _exe():
    exe = os.environ.get("GABORTRACE_EXE") or str(ROOT / "build" / "gabortrace")
    if not Path(exe).is_file():
        pytest.skip(f"no gabortrace binary at {exe} (build it, or set GABORTRACE_EXE)")
    return exe


@pytest.fixture(scope="module")
def cluster():
    c = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                 dashboard_address=None)
    client = distributed.Client(c)
    yield client
    client.close()
    c.close()


def _read(path):
    import OpenImageIO as oiio

    inp = oiio.ImageInput.open(str(path))
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    pixels = inp.read_image(0, 0, 0, spec.nchannels, "float")
    header = {a.name: str(a.value) for a in spec.extra_attribs
              if a.name not in ("gabortrace:renderTime", "gabortrace:commandLine",
                                "gabortrace:renderId", "DateTime")}
    names = list(spec.channelnames)
    inp.close()
    return names, pixels, header


def _expect_same(single, merged):
    a, b = _read(single), _read(merged)
    assert a[0] == b[0]
    # Bits, not values (NaN, -0).
    assert np.array_equal(a[1].view(np.uint32), b[1].view(np.uint32))
    assert a[2] == b[2]


def _single(exe, out, job=JOB):
    r = subprocess.run([exe, "render", str(SCENE), *job, "-q", "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_four_tiles_by_two_sample_chunks_is_the_single_render(cluster, tmp_path):
    exe = _exe()
    _single(exe, tmp_path / "single.exr")
    t = farm.run_job(cluster, exe, exe, SCENE, JOB, 4, 2, tmp_path / "farm" / "out.exr",
                     progress=False)
    assert t["parts"] == 8
    _expect_same(tmp_path / "single.exr", tmp_path / "farm" / "out.exr")
    assert (tmp_path / "farm" / "out.png").is_file()
    # Nothing but the EXR and its preview is left beside them.
    assert sorted(os.listdir(tmp_path / "farm")) == ["out.exr", "out.png"]


def test_a_worker_killed_mid_job_leaves_the_result_identical(cluster, tmp_path):
    exe = _exe()
    job = ["--res", "64", "36", "--spp", "48"]
    _single(exe, tmp_path / "single.exr", job)
    pids = cluster.run(os.getpid)  # worker address -> pid
    submitted = threading.Event()
    futures = []

    def on_submitted(fs):
        futures.extend(fs)
        submitted.set()

    result = {}

    def run():
        try:
            result["t"] = farm.run_job(cluster, exe, exe, SCENE, job, 4, 2,
                                       tmp_path / "out.exr", progress=False,
                                       on_submitted=on_submitted)
        except BaseException as e:  # reported by the assertion below
            result["error"] = e

    thread = threading.Thread(target=run)
    thread.start()
    assert submitted.wait(60)
    # Kill a worker while it runs a part: its task is lost and must run again elsewhere.
    victim = None
    deadline = time.monotonic() + 30
    while victim is None and time.monotonic() < deadline:
        busy = [a for a, keys in cluster.processing().items() if keys and a in pids]
        if busy and not any(f.done() for f in futures):
            time.sleep(0.3)  # into the render, past the worker's set-up
            victim = busy[0]
        else:
            time.sleep(0.05)
    assert victim is not None, "no worker was busy"
    done_before = sum(f.done() for f in futures)
    os.kill(pids[victim], signal.SIGKILL)
    thread.join(240)
    assert not thread.is_alive()
    assert "error" not in result, result.get("error")
    assert done_before < len(futures), "the job finished before the kill"
    _expect_same(tmp_path / "single.exr", tmp_path / "out.exr")
    # The killed process is gone (its nanny started a new one).
    with pytest.raises(ProcessLookupError):
        os.kill(pids[victim], 0)


def _farm_command(args, timeout=60):
    env = dict(os.environ, PYTHONPATH=str(EXPERIMENTS))
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "gabortrace_experiments.farm", *args],
                       capture_output=True, text=True, env=env, timeout=timeout)
    return r, time.monotonic() - t0


def test_an_unreachable_scheduler_fails_within_30_s_with_one_line(tmp_path):
    exe = _exe()
    with socket.socket() as s:  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    r, seconds = _farm_command(["render", str(SCENE), *JOB, "--scheduler",
                                f"tcp://127.0.0.1:{port}", "--exe", exe,
                                "-o", str(tmp_path / "out.exr")])
    assert r.returncode == 1
    assert seconds < 30
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "--scheduler" in lines[0] and "cannot reach" in lines[0]
    assert os.listdir(tmp_path) == []


def test_a_missing_resource_fails_before_any_task_is_submitted(cluster, tmp_path):
    exe = _exe()
    scene = tmp_path / "scene.gltf"
    scene.write_text(SCENE.read_text().replace(
        '"environment": "sky.hdr"', '"environment": "missing sky.hdr"'))
    assert "missing sky.hdr" in scene.read_text()

    def transitions(dask_scheduler):
        return dask_scheduler.transition_counter

    before = cluster.run_on_scheduler(transitions)
    r, _ = _farm_command(["render", str(scene), *JOB, "--scheduler", cluster.scheduler.address,
                          "--exe", exe, "-o", str(tmp_path / "out" / "out.exr")])
    assert r.returncode == 1
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "missing sky.hdr" in lines[0] and "extras.gabortrace.environment" in lines[0]
    assert cluster.run_on_scheduler(transitions) == before
    assert not (tmp_path / "out").exists()
    # And an --overlay that is not there, likewise.
    r, _ = _farm_command(["render", str(SCENE), *JOB, "--overlay", str(tmp_path / "no.json"),
                          "--scheduler", cluster.scheduler.address, "--exe", exe,
                          "-o", str(tmp_path / "out" / "out.exr")])
    assert r.returncode == 1 and "--overlay" in r.stderr and "no.json" in r.stderr
    assert cluster.run_on_scheduler(transitions) == before


def test_the_bundle_is_checked_by_content_hash_on_the_worker(tmp_path, monkeypatch):
    # The worker side alone: a damaged transfer is refused, a damaged cached copy rewritten.
    bundle, scene_rel, _, _ = farm.pack(SCENE, JOB)
    payload = {"key": "test" + bundle.key(), "scene": scene_rel, "files": dict(bundle.files),
               "hashes": bundle.hashes}
    monkeypatch.setattr(farm.tempfile, "gettempdir", lambda: str(tmp_path))
    root = farm._unpacked(payload)
    copy = root / scene_rel
    assert copy.read_bytes() == SCENE.read_bytes()
    copy.write_bytes(b"damaged")
    farm._unpacked(payload)
    assert copy.read_bytes() == SCENE.read_bytes()
    payload["files"][scene_rel] = b"changed in transit"
    copy.write_bytes(b"damaged")
    with pytest.raises(RuntimeError, match="content hash"):
        farm._unpacked(payload)


def test_ctrl_c_cancels_the_tasks_and_leaves_no_output(tmp_path):
    exe = _exe()
    env = dict(os.environ, PYTHONPATH=str(EXPERIMENTS))
    err = tmp_path / "stderr"
    out = tmp_path / "out"
    with open(err, "w") as f:
        # SIGINT as a terminal's Ctrl-C delivers it (a background child may inherit it ignored).
        p = subprocess.Popen([sys.executable, "-m", "gabortrace_experiments.farm", "render",
                              str(SCENE), "--res", "64", "36", "--spp", "4096", "--tiles", "2",
                              "--sample-chunks", "4", "--local-workers", "2", "--exe", exe,
                              "-o", str(out / "out.exr")],
                             stderr=f, env=env,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while "spl" not in err.read_text() and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    assert p.wait(30) == 130
    assert "interrupted" in err.read_text().strip().splitlines()[-1]
    assert not out.exists() or os.listdir(out) == []
