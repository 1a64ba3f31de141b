"""The farm's measurement for docs/performance.md: one ground-truth render on a LocalCluster of
1 and of 2 single-threaded workers (the cluster started before the clock), against the same
render as one `gabortrace render --threads 1` process; medians of --repeats runs.

    python -m gabortrace_experiments.farm_bench [--res W H] [--spp N] [--tiles T]
        [--sample-chunks C] [--repeats R]
"""

import argparse
import resource
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from gabortrace_experiments import farm


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m gabortrace_experiments.farm_bench")
    p.add_argument("--scene", default=str(Path(__file__).resolve().parents[2] / "scenes" /
                                          "default.gltf"))
    p.add_argument("--res", nargs=2, default=["160", "90"])
    p.add_argument("--spp", default="1024")
    p.add_argument("--tiles", type=int, default=4)
    p.add_argument("--sample-chunks", type=int, default=2)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--exe", default=farm.default_exe())
    a = p.parse_args(argv)
    from distributed import Client, LocalCluster

    job = ["--res", *a.res, "--spp", a.spp]
    scene = Path(a.scene)
    with tempfile.TemporaryDirectory() as tmp:
        single, single_cpu = [], []
        for _ in range(a.repeats):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run([a.exe, "render", str(scene), *job, "--threads", "1", "-q", "-o",
                            f"{tmp}/single.exr"], check=True)
            single.append(time.perf_counter() - t0)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            single_cpu.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
        cpu_single = statistics.median(single_cpu)
        print(f"single process, 1 thread: median wall {statistics.median(single):.2f} s "
              f"{[round(s, 2) for s in single]}; CPU {cpu_single:.2f} s")
        results = {}
        for workers in (1, 2):
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                walls, overheads, cpu_overheads = [], [], []
                for _ in range(a.repeats):
                    t0 = time.perf_counter()
                    t = farm.run_job(client, a.exe, a.exe, scene, job, a.tiles,
                                     a.sample_chunks, Path(tmp) / "farm.exr", progress=False)
                    wall = time.perf_counter() - t0
                    walls.append(wall)
                    # What the workers spent beyond tracing, per task: process start, scene
                    # load, part write, transfer, scheduling, plus the client's probe + merge.
                    overheads.append((wall * workers - sum(t["tasks"])) / t["parts"])
                    # The same in CPU seconds of the tasks' processes against the single
                    # process's: what the split itself costs, whatever else the machine runs.
                    cpu_overheads.append((sum(t["task_cpu"]) - cpu_single) / t["parts"])
                results[workers] = statistics.median(walls)
                print(f"{workers} worker(s), {t['parts']} tasks: median wall "
                      f"{results[workers]:.2f} s {[round(w, 2) for w in walls]}; median "
                      f"per-task overhead {statistics.median(overheads):.3f} s wall, "
                      f"{statistics.median(cpu_overheads):.3f} s CPU; median task "
                      f"render {statistics.median(t['tasks']):.2f} s; merge {t['merge']:.2f} s")
        speedup = results[1] / results[2]
        print(f"speed-up 1 -> 2 workers: {speedup:.2f}x (efficiency {speedup / 2:.0%}); "
              f"1 worker vs single process: {results[1] / statistics.median(single):.3f}")


if __name__ == "__main__":
    main()
