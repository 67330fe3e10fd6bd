#!/usr/bin/env python3
"""Times Segue's DistMotion engine against the numpy/scipy baseline on the same data.

Both sides compute the N x N DistMotion matrix (window 5, five feature points) between two
seeded random-walk clips of each size. The clips come from `bench_similarity --dump`, so both
read identical features; for the smallest size the two matrices are also compared entry by
entry. The C++ side is the Google Benchmark case BM_TiledOverviewCross (tiles folded into a
min-pooled overview); the numpy side consumes its row blocks the same way.

Run from the repository root with a Python that has numpy and scipy, after a Release build:
  cmake --preset release -B build/<name>-release -DSEGUE_BUILD_TESTS=OFF
  cmake --build build/<name>-release --target bench_similarity
  python3 tools/bench/compare_similarity.py --build build/<name>-release
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import similarity_numpy  # noqa: E402


def machine():
    model, cores = "unknown", os.cpu_count()
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    return model, cores


def cpp_rates(bench, sizes):
    pattern = "BM_TiledOverviewCross/(" + "|".join(str(s) for s in sizes) + ")/"
    run = subprocess.run([bench, "--benchmark_filter=" + pattern, "--benchmark_format=json"],
                         capture_output=True, text=True, check=True)
    rates = {}
    for entry in json.loads(run.stdout)["benchmarks"]:
        size = int(entry["name"].split("/")[1])
        # Times are in ms; CPU time is the whole process's (all threads).
        rates[size] = (entry["real_time"] / 1000.0, entry["cpu_time"] / 1000.0)
    return rates


def numpy_seconds(a, b, window):
    """Wall and process CPU seconds of the numpy/scipy baseline."""
    start, start_cpu = time.perf_counter(), time.process_time()
    lowest = np.inf
    for _, rows in similarity_numpy.dist_motion_blocks(a, b, window):
        lowest = min(lowest, float(np.nanmin(rows)))
    return time.perf_counter() - start, time.process_time() - start_cpu


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build/similarity-release",
                        help="Release build folder holding benchmarks/analysis/bench_similarity")
    parser.add_argument("--sizes", default="2000,10000,30000", help="clip lengths in frames")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    bench = os.path.join(args.build, "benchmarks", "analysis", "bench_similarity")
    if not os.path.exists(bench):
        sys.exit(f"{bench} not found: build the bench_similarity target first")

    model, cores = machine()
    print(f"machine: {model}, {cores} cores; window N = 5, 5 feature points", flush=True)
    with tempfile.TemporaryDirectory() as folder:
        subprocess.run([bench, "--dump=" + folder, "--frames=" + args.sizes], check=True)
        clips = {s: (np.load(os.path.join(folder, f"a_{s}.npy")).astype(np.float64),
                     np.load(os.path.join(folder, f"b_{s}.npy")).astype(np.float64))
                 for s in sizes}
        smallest = min(sizes)
        reference = os.path.join(folder, f"distmotion_{smallest}.npy")
        if os.path.exists(reference):
            ours = np.load(reference)
            theirs = similarity_numpy.dist_motion(*clips[smallest], 5)
            same_nan = np.array_equal(np.isnan(ours), np.isnan(theirs))
            defined = ~np.isnan(theirs)
            relative = np.abs(ours[defined] - theirs[defined]) / np.abs(theirs[defined])
            print(f"{smallest} frames: same undefined band: {same_nan}; "
                  f"largest relative difference {relative.max():.2e}", flush=True)

        numpy_times = {}
        for s in sizes:
            numpy_times[s] = numpy_seconds(*clips[s], 5)
            print(f"numpy/scipy {s} frames: {numpy_times[s][0]:.2f} s wall, "
                  f"{numpy_times[s][1]:.2f} s CPU", flush=True)
        rates = cpp_rates(bench, sizes)

    load = os.getloadavg()[0]
    print(f"load average during the run: {load:.1f} on {cores} cores "
          "(wall times stretch when the machine is shared; CPU times do not)")
    rows = []
    for s in sizes:
        pairs = s * s
        (numpy_wall, numpy_cpu), (cpp_wall, cpp_cpu) = numpy_times[s], rates[s]
        rows.append((s, pairs, numpy_wall, pairs / numpy_wall, pairs / numpy_cpu, cpp_wall,
                     pairs / cpp_wall, pairs / cpp_cpu, numpy_wall / cpp_wall,
                     numpy_cpu / cpp_cpu))
    header = ["frames", "frame pairs", "numpy s", "numpy pairs/s", "numpy pairs/CPU-s",
              "Segue s", "Segue pairs/s", "Segue pairs/CPU-s", "ratio (wall)", "ratio (CPU)"]
    formats = ["{:,}", "{:.3g}", "{:.2f}", "{:.3g}", "{:.3g}", "{:.3f}", "{:.3g}", "{:.3g}",
               "{:.0f}x", "{:.0f}x"]
    cells = [[f.format(v) for f, v in zip(formats, r)] for r in rows]
    if args.markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "---:|" * len(header))
        for c in cells:
            print("| " + " | ".join(c) + " |")
    else:
        widths = [max(len(h), *(len(c[i]) for c in cells)) for i, h in enumerate(header)]
        print("  ".join(h.rjust(w) for h, w in zip(header, widths)))
        for c in cells:
            print("  ".join(v.rjust(w) for v, w in zip(c, widths)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
