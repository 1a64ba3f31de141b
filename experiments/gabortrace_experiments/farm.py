"""Renders one gabortrace job on a Dask cluster: split into tiles x sample ranges, each a
`gabortrace render --part` run by a worker, and put back together with `gabortrace merge`,
which gives the single render's EXR bit for bit.

    python -m gabortrace_experiments.farm render SCENE.gltf [render options] \\
        --tiles N --sample-chunks M (--scheduler tcp://HOST:8786 | --local-workers K) -o OUT.exr

No shared file system is assumed: the scene and every file it names (buffers, images, the
environment hint, --overlay, --env) are packed on the client, sent once per worker through
Dask, and checked there by content hash before any pixel is traced. Workers need the
gabortrace binary (--worker-exe, default `gabortrace` on their PATH), not this package: the
task functions travel by value (cloudpickle). A task whose worker dies is run again elsewhere
(Dask reschedules it; --retries more for a failing run); Ctrl-C cancels every task and leaves
no output. The Python side of the farm lives here, beside the experiments' other drivers,
because it drives the command the same way they do and shares their venv.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import logging
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from dataclasses import dataclass, field
from pathlib import Path

# Errors the driver reports as one line (the file or flag at fault first), exit status 1.


class FarmError(Exception):
    """A failure reported to the user as one line."""


# ---------------------------------------------------------------------------------------------
# Packing the scene


@dataclass
class Bundle:
    """The job's input files, relative to `root` on the client: their bytes and sha256."""

    root: Path
    files: dict[str, bytes] = field(default_factory=dict)
    hashes: dict[str, str] = field(default_factory=dict)

    def add(self, path: Path, what: str) -> str:
        path = path.resolve()
        if not path.is_file():
            raise FarmError(f"{path}: no such file ({what})")
        rel = os.path.relpath(path, self.root)
        if rel not in self.files:
            data = path.read_bytes()
            self.files[rel] = data
            self.hashes[rel] = hashlib.sha256(data).hexdigest()
        return rel

    def key(self) -> str:
        """The hash of the manifest: equal bundles share a worker's unpacked copy."""
        manifest = json.dumps(sorted(self.hashes.items())).encode()
        return hashlib.sha256(manifest).hexdigest()[:32]


def _gltf_json(scene: Path) -> dict:
    data = scene.read_bytes()
    try:
        if data[:4] == b"glTF":  # .glb: the JSON chunk after the 12-byte header
            length = int.from_bytes(data[12:16], "little")
            if data[16:20] != b"JSON":
                raise ValueError("no JSON chunk")
            data = data[20 : 20 + length]
        j = json.loads(data.decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as e:
        raise FarmError(f"{scene}: not a glTF file ({e})") from None
    if not isinstance(j, dict):
        raise FarmError(f"{scene}: not a glTF file (the JSON is not an object)")
    return j


def referenced_files(scene: Path) -> list[tuple[Path, str]]:
    """The files a glTF names besides itself: external buffers and images, and the
    environment hint (extras.gabortrace.environment), each with what names it."""
    j = _gltf_json(scene)
    out = []
    for key in ("buffers", "images"):
        for i, item in enumerate(j.get(key) or []):
            uri = item.get("uri") if isinstance(item, dict) else None
            if isinstance(uri, str) and not uri.startswith("data:"):
                out.append((scene.parent / urllib.parse.unquote(uri), f"{key}[{i}].uri"))
    extras = j.get("extras")
    hint = extras.get("gabortrace") if isinstance(extras, dict) else None
    env = hint.get("environment") if isinstance(hint, dict) else None
    if isinstance(env, str):
        out.append((scene.parent / env, "extras.gabortrace.environment"))
    return out


def _common_root(paths: list[Path]) -> Path:
    return Path(os.path.commonpath([str(p.resolve().parent) for p in paths]))


# Render options whose value is a file the workers need, and those the farm sets itself.
_FILE_OPTIONS = ("--overlay", "--env")
_FARM_SET = ("-o", "--output", "--part", "--tile", "--samples", "--threads", "-q", "--quiet",
             "--scene-label", "--overlay-label")
_VALUES = {"--res": 2, "--crop": 4, "--env-constant": 3}


def _option_values(args: list[str], name: str, count: int = 1) -> list[str] | None:
    """The values of the last `name` in `args` (also as name=value for one value)."""
    found = None
    for i, a in enumerate(args):
        if a == name:
            found = args[i + 1 : i + 1 + count]
            if len(found) < count:
                raise FarmError(f"{name}: expects {count} value(s)")
        elif count == 1 and a.startswith(name + "="):
            found = [a.split("=", 1)[1]]
    return found


def pack(scene: Path, render_args: list[str]) -> tuple[Bundle, str, list[str], dict[str, str]]:
    """Packs the scene and the files it and `render_args` name. Returns the bundle, the
    scene's path in it, the render arguments with file paths rewritten into the bundle, and
    the labels (--scene-label, --overlay-label) that make the parts record the client's
    paths. Raises FarmError, naming the missing file and what names it, before any task."""
    for a in render_args:
        if a in _FARM_SET or a.split("=", 1)[0] in _FARM_SET:
            raise FarmError(f"{a}: set by the farm for each part; leave it out")
    if not scene.is_file():
        raise FarmError(f"{scene}: no such scene file")
    extra = []
    for opt in _FILE_OPTIONS:
        v = _option_values(render_args, opt)
        if v:
            extra.append((opt, Path(v[0])))
    for opt, p in extra:
        if not p.is_file():
            raise FarmError(f"{opt} {p}: no such file")
    refs = referenced_files(scene)
    for p, what in refs:
        if not p.is_file():
            raise FarmError(f"{scene}: {what}: {p}: no such file")
    bundle = Bundle(_common_root([scene] + [p for p, _ in refs] + [p for _, p in extra]))
    scene_rel = bundle.add(scene, "the scene")
    for p, what in refs:
        bundle.add(p, f"{scene}: {what}")
    args = list(render_args)
    for opt, p in extra:
        rel = bundle.add(p, opt)
        for i, a in enumerate(args):
            if a == opt:
                args[i + 1] = rel
            elif a.startswith(opt + "="):
                args[i] = f"{opt}={rel}"
    # As the command records paths (std::filesystem absolute + lexically_normal: no symlinks
    # resolved).
    labels = {"--scene-label": os.path.normpath(os.path.abspath(scene))}
    overlay = _option_values(render_args, "--overlay")
    if overlay:
        labels["--overlay-label"] = os.path.normpath(os.path.abspath(overlay[0]))
    return bundle, scene_rel, args, labels


# ---------------------------------------------------------------------------------------------
# On the worker


def _unpacked(bundle: dict) -> Path:
    """The bundle's files in this machine's temporary folder, written once per bundle and
    checked against their sha256 (a copy damaged in transit or on disk is written anew)."""
    root = Path(tempfile.gettempdir()) / "gabortrace-farm" / bundle["key"]
    for rel, digest in bundle["hashes"].items():
        path = root / rel
        if path.is_file() and hashlib.sha256(path.read_bytes()).hexdigest() == digest:
            continue
        data = bundle["files"][rel]
        if hashlib.sha256(data).hexdigest() != digest:
            raise RuntimeError(f"{rel}: content hash mismatch after transfer")
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.tmp{os.getpid()}_{threading.get_ident()}")
        tmp.write_bytes(data)
        os.replace(tmp, path)
    return root


def render_part(bundle: dict, exe: str, args: list[str], tile: list[int], samples: list[int],
                threads: int) -> dict:
    """Runs `gabortrace render --part` for one tile and sample range; returns the part's
    bytes ("part") and the CPU seconds the command took ("cpu": user + system, whatever else
    the machine runs). A failed run raises with the command's own one-line error."""
    import resource

    root = _unpacked(bundle)
    with tempfile.TemporaryDirectory(prefix="gabortrace-part-") as tmp:
        out = Path(tmp) / "part.exr"
        cmd = [exe, "render", bundle["scene"], *args, "--part", "-q", "--threads", str(threads),
               "--tile", *map(str, tile), "--samples", *map(str, samples), "-o", str(out)]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        r = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if r.returncode != 0:
            lines = r.stderr.strip().splitlines() or [f"exit status {r.returncode}"]
            raise RuntimeError(f"gabortrace render on the worker: {lines[-1]}")
        # Other tasks' children may finish in between on a multi-threaded worker: then this
        # is an upper bound.
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return {"part": out.read_bytes(), "cpu": cpu}


# ---------------------------------------------------------------------------------------------
# The job


@dataclass
class Job:
    width: int
    height: int
    crop: tuple[int, int, int, int]
    spp: int


def probe_job(exe: str, scene: Path, render_args: list[str]) -> Job:
    """Renders one sample of one pixel on the client, which checks every flag and loads the
    scene (so a bad option or resource fails here, before any task), and reads the job's
    resolution, crop and spp from the part's header."""
    crop = _option_values(render_args, "--crop", 4)
    tile = [int(crop[0]), int(crop[1])] if crop else [0, 0]
    with tempfile.TemporaryDirectory(prefix="gabortrace-probe-") as tmp:
        out = Path(tmp) / "probe.exr"
        cmd = [exe, "render", str(scene), *render_args, "--part", "-q", "--samples", "0", "1",
               "--tile", str(tile[0]), str(tile[1]), str(tile[0] + 1), str(tile[1] + 1),
               "-o", str(out)]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise FarmError(f"{exe}: cannot run the gabortrace binary ({e.strerror})") from None
        if r.returncode != 0:
            lines = r.stderr.strip().splitlines() or [f"exit status {r.returncode}"]
            raise FarmError(lines[-1].removeprefix("gabortrace: error: "))
        header = _exr_attributes(out)
    w, h = (int(v) for v in header["gabortrace:resolution"].split("x"))
    c = tuple(int(v) for v in header["gabortrace:crop"].split())
    return Job(w, h, c, int(header["gabortrace:spp"]))


def _exr_attributes(path: Path) -> dict[str, str]:
    import OpenImageIO as oiio  # the venv's wheel (experiments/requirements.txt)

    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        raise FarmError(f"{path}: cannot read ({oiio.geterror()})")
    spec = inp.spec()
    out = {a.name: str(a.value) for a in spec.extra_attribs}
    inp.close()
    return out


def split(job: Job, tiles: int, chunks: int) -> list[tuple[list[int], list[int]]]:
    """Horizontal strips of the crop by sample ranges, each as (tile, [first, count]), largest
    work first so that the last tasks to finish are short."""
    x0, y0, x1, y1 = job.crop
    rows = y1 - y0
    tiles = max(1, min(tiles, rows))
    chunks = max(1, min(chunks, job.spp))
    strips = [(y0 + rows * i // tiles, y0 + rows * (i + 1) // tiles) for i in range(tiles)]
    ranges = [(job.spp * k // chunks, job.spp * (k + 1) // chunks) for k in range(chunks)]
    parts = [([x0, a, x1, b], [s, e - s]) for a, b in strips for s, e in ranges]
    parts.sort(key=lambda p: -(p[0][3] - p[0][1]) * p[1][1])
    return parts


def _samples(part) -> int:
    tile, samples = part
    return (tile[2] - tile[0]) * (tile[3] - tile[1]) * samples[1]


def run_job(client, exe: str, worker_exe: str, scene: Path, render_args: list[str],
            tiles: int, chunks: int, output: Path | None, task_threads: int = 1,
            retries: int = 2, progress: bool = True, on_submitted=None,
            parts_dir: Path | None = None) -> dict:
    """Renders the job on `client`'s cluster and merges it into `output` (EXR + PNG preview),
    or, with `parts_dir`, only writes the part files there (`gabortrace compare --farm` merges
    them itself). Returns timings: seconds for packing + probing, rendering, merging, and
    per-task seconds. `on_submitted(futures)`, if given, is called once every task is
    submitted (tests)."""
    from distributed import as_completed

    _register_by_value()
    if parts_dir is None:
        output = Path(output)
        if output.suffix.lower() != ".exr":
            raise FarmError(f"-o {output}: the output must be an .exr file")
    t0 = time.perf_counter()
    bundle, scene_rel, args, labels = pack(scene, render_args)
    job = probe_job(exe, scene, render_args)
    parts = split(job, tiles, chunks)
    for k, v in labels.items():
        args += [k, v]
    payload = {"key": bundle.key(), "scene": scene_rel, "files": bundle.files,
               "hashes": bundle.hashes}
    t1 = time.perf_counter()
    # Sent once per worker, not once per task; on every worker, so that a worker that dies
    # does not take the only copy with it (a restarted one fetches it from the others).
    [remote_bundle] = client.scatter([payload], hash=False, broadcast=True)
    total = sum(_samples(p) for p in parts)
    key = hashlib.sha256(json.dumps([payload["key"], args, parts]).encode()).hexdigest()[:12]
    futures = {}
    for i, (tile, samples) in enumerate(parts):
        f = client.submit(render_part, remote_bundle, worker_exe, args, tile, samples,
                          task_threads, key=f"gabortrace-part-{key}-{i}", retries=retries,
                          pure=False)
        futures[f] = i
    if on_submitted:
        on_submitted(list(futures))
    bar = _progress(total, len(parts), progress)
    work = Path(parts_dir) if parts_dir else Path(tempfile.mkdtemp(prefix="gabortrace-farm-parts-"))
    try:
        paths = [None] * len(parts)
        cpu = [0.0] * len(parts)
        done = 0
        for f in as_completed(list(futures)):
            i = futures[f]
            try:
                result = f.result()
            except Exception as e:  # the task's own error, after Dask's retries
                raise FarmError(f"part {i} (tile {parts[i][0]}, samples {parts[i][1]}): "
                                f"{str(e).splitlines()[0] if str(e) else type(e).__name__}") from None
            paths[i] = work / f"part{i:04d}.exr"
            paths[i].write_bytes(result["part"])
            cpu[i] = result["cpu"]
            done += 1
            bar.update(_samples(parts[i]), done)
        bar.close()
        t2 = time.perf_counter()
        r = subprocess.run([exe, "merge", *map(str, paths), "-q", "-o", str(output)],
                           capture_output=True, text=True) if parts_dir is None else None
        if r is not None and r.returncode != 0:
            lines = r.stderr.strip().splitlines() or [f"exit status {r.returncode}"]
            raise FarmError(lines[-1].removeprefix("gabortrace: error: "))
        t3 = time.perf_counter()
        task_seconds = [_exr_float(p, "gabortrace:renderTime") for p in paths]
    except BaseException:
        client.cancel(list(futures))
        raise
    finally:
        bar.close()
        if parts_dir is None:
            shutil.rmtree(work, ignore_errors=True)
    return {"prepare": t1 - t0, "render": t2 - t1, "merge": t3 - t2, "tasks": task_seconds,
            "task_cpu": cpu, "parts": len(parts), "samples": total}


def _exr_float(path: Path, name: str) -> float:
    try:
        return float(_exr_attributes(path).get(name, "nan"))
    except FarmError:
        return float("nan")


class _Progress:
    """Parts done, samples per second and the ETA on stderr (tqdm), or nothing."""

    def __init__(self, total: int, parts: int, enabled: bool):
        self.parts = parts
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="spl", unit_scale=True, file=sys.stderr,
                            desc="gabortrace farm", dynamic_ncols=True)
            self.bar.set_postfix_str(f"parts 0/{parts}")

    def update(self, samples: int, done: int):
        if self.bar:
            self.bar.update(samples)
            self.bar.set_postfix_str(f"parts {done}/{self.parts}")

    def close(self):
        if self.bar:
            self.bar.close()
            self.bar = None


def _progress(total, parts, enabled):
    return _Progress(total, parts, enabled)


# ---------------------------------------------------------------------------------------------
# The command


def connect(scheduler: str | None, local_workers: int | None, timeout: float = 10.0):
    """A Client on the scheduler, or on a LocalCluster of `local_workers` processes with one
    thread each. An unreachable scheduler fails after `timeout` seconds with FarmError."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout=f"{timeout}s"), None
        except (OSError, TimeoutError) as e:
            msg = str(e).splitlines()[0] if str(e) else type(e).__name__
            raise FarmError(f"--scheduler {scheduler}: cannot reach the scheduler ({msg})") from None
    # Its workers' log lines (a cancelled task on Ctrl-C, a restarted worker) would bury the
    # driver's one-line messages.
    cluster = LocalCluster(n_workers=local_workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


def default_exe() -> str:
    env = os.environ.get("GABORTRACE_EXE")
    if env:
        return env
    here = Path(__file__).resolve().parents[2] / "build" / "gabortrace"
    return str(here) if here.is_file() else shutil.which("gabortrace") or "gabortrace"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m gabortrace_experiments.farm", allow_abbrev=False,
        description="Render a gabortrace job split over a Dask cluster; the merged EXR is "
        "the single render's bit for bit.")
    sub = p.add_subparsers(dest="command", required=True)
    # No abbreviations: render's own options (--tile, --time, ...) must not be taken for
    # the driver's (--tiles, ...).
    r = sub.add_parser("render", help="render SCENE with `gabortrace render` options",
                       description="Unknown options are passed to `gabortrace render`.",
                       allow_abbrev=False)
    r.add_argument("scene")
    r.add_argument("-o", "--output", help="output .exr (a .png beside it)")
    r.add_argument("--parts-dir", help="instead of -o: leave the part files in this new "
                   "folder, unmerged (gabortrace compare --farm)")
    r.add_argument("--tiles", type=int, default=4, help="horizontal strips of the image")
    r.add_argument("--sample-chunks", type=int, default=1, help="ranges of the sample indices")
    where = r.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="a running Dask scheduler, tcp://HOST:8786")
    where.add_argument("--local-workers", type=int, help="start a LocalCluster of K processes")
    r.add_argument("--exe", default=default_exe(), help="the gabortrace binary on this machine")
    r.add_argument("--worker-exe", help="the gabortrace binary on the workers (default: --exe "
                   "with --local-workers, else `gabortrace` on the workers' PATH)")
    r.add_argument("--task-threads", type=int, default=1,
                   help="--threads of each task (start workers with --nthreads = cores / this)")
    r.add_argument("--retries", type=int, default=2, help="reruns of a task that fails")
    r.add_argument("--connect-timeout", type=float, default=10.0, help="seconds")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    args, render_args = p.parse_known_args(argv)
    for name, v in (("--tiles", args.tiles), ("--sample-chunks", args.sample_chunks),
                    ("--local-workers", args.local_workers or 1),
                    ("--task-threads", args.task_threads or 1)):
        if v < 1:
            print(f"farm: error: {name} = {v}: must be >= 1", file=sys.stderr)
            return 2
    if (args.output is None) == (args.parts_dir is None):
        print("farm: error: -o: give -o OUT.exr or --parts-dir DIR (one of them)",
              file=sys.stderr)
        return 2
    if args.parts_dir and Path(args.parts_dir).exists() and any(Path(args.parts_dir).iterdir()):
        print(f"farm: error: --parts-dir {args.parts_dir}: exists and is not empty",
              file=sys.stderr)
        return 2
    worker_exe = args.worker_exe or (args.exe if args.local_workers else "gabortrace")
    client = cluster = None
    try:
        scene = Path(args.scene)
        pack(scene, render_args)  # missing files fail before connecting
        client, cluster = connect(args.scheduler, args.local_workers, args.connect_timeout)
        if args.parts_dir:
            Path(args.parts_dir).mkdir(parents=True, exist_ok=True)
        t = run_job(client, args.exe, worker_exe, scene, render_args, args.tiles,
                    args.sample_chunks, args.output and Path(args.output), args.task_threads,
                    args.retries, progress=not args.quiet,
                    parts_dir=args.parts_dir and Path(args.parts_dir))
        if not args.quiet and args.output:
            print(f"farm: wrote {args.output} ({t['parts']} parts; render {t['render']:.2f} s, "
                  f"merge {t['merge']:.2f} s)", file=sys.stderr)
        return 0
    except FarmError as e:
        print(f"farm: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("farm: interrupted: tasks cancelled, no output written", file=sys.stderr)
        return 130
    finally:
        # Closing a cluster on Ctrl-C must not be cut short by a second one.
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            if client is not None:
                client.close()
            if cluster is not None:
                cluster.close()
        finally:
            signal.signal(signal.SIGINT, old)


def _register_by_value():
    # Workers need not have this package: its functions travel inside the tasks (run as
    # __main__, cloudpickle sends them by value anyway).
    if __name__ == "__main__":
        return
    try:
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    except (ImportError, ValueError):
        pass


if __name__ == "__main__":
    sys.exit(main())
