#!/usr/bin/env python3
"""Times the whole-command jobs of docs/benchmarks.md ("The build users get") in two builds of
Segue, side by side on the same generated data, and prints each job's wall time in both and
their ratio. The default pair is the build the README's commands make (build/ci) against the
release preset (build/release); it is a measurement, not a test.

    cmake --preset release && cmake --build --preset release --target segue segue_all_plugins
    /usr/bin/python3 tools/bench/compare_builds.py [--runs 3] [--markdown]

The data (seeded skeleton CSVs: one 108,000-frame clip, 49 clips of 1,226 frames, one
8,000-frame clip) are written by make_skeleton_clips.py into --data on the first run.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def make_data(folder):
    maker = [sys.executable, os.path.join(HERE, "make_skeleton_clips.py")]
    wanted = {
        os.path.join(folder, "long.csv"): ["--frames", "108000", "--name", "long", "--seed", "1"],
        os.path.join(folder, "corpus", "take_048.csv"):
            ["--frames", "1226", "--clips", "49", "--name", "take", "--seed", "2", "--out",
             os.path.join(folder, "corpus")],
        os.path.join(folder, "medium.csv"): ["--frames", "8000", "--name", "medium", "--seed", "3"],
    }
    for path, arguments in wanted.items():
        if os.path.exists(path):
            continue
        if "--out" not in arguments:
            arguments = arguments + ["--out", folder]
        print(f"writing {path} ...", file=sys.stderr)
        subprocess.run(maker + arguments, check=True)


def jobs(data, out):
    corpus = sorted(os.path.join(data, "corpus", name)
                    for name in os.listdir(os.path.join(data, "corpus")))
    long_clip = os.path.join(data, "long.csv")
    return [
        ("similarity, 108,000-frame clip, --overview 1000",
         ["similarity", long_clip, "--overview", "1000", "-q", "--out",
          os.path.join(out, "o.npy")]),
        ("the same with --loops",
         ["similarity", long_clip, "--overview", "1000", "--loops", "-q", "--out",
          os.path.join(out, "o.npy")]),
        ("graph, 49 clips (60,074 frames, all pairs)",
         ["graph", *corpus, "--out", os.path.join(out, "g.json")]),
        ("graph, 8,000-frame clip",
         ["graph", os.path.join(data, "medium.csv"), "--out", os.path.join(out, "g.json")]),
    ]


def wall_times(command, runs):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build", "ci"),
                        help="the build users get (default build/ci)")
    parser.add_argument("--reference", default=os.path.join(ROOT, "build", "release"),
                        help="the build to compare with (default build/release)")
    parser.add_argument("--data", default=os.path.join(tempfile.gettempdir(), "segue-bench-data"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--only", help="run only jobs whose name contains this text")
    parser.add_argument("--markdown", action="store_true")
    args = parser.parse_args()

    programs = []
    for build in (args.reference, args.build):
        program = os.path.join(build, "workbench", "cli", "segue")
        if not os.access(program, os.X_OK):
            sys.exit(f"{program}: not built (see this script's help)")
        programs.append(program)
    make_data(args.data)
    with tempfile.TemporaryDirectory() as out:
        rows = []
        for name, arguments in jobs(args.data, out):
            if args.only and args.only not in name:
                continue
            # Interleaved, so that a change in the machine's load falls on both builds.
            reference, build = [], []
            for _ in range(args.runs):
                reference += wall_times([programs[0], *arguments], 1)
                build += wall_times([programs[1], *arguments], 1)
            rows.append((name, min(reference), statistics.median(reference), min(build),
                         statistics.median(build)))
            print(f"{name}: reference {min(reference):.2f} s, build {min(build):.2f} s",
                  file=sys.stderr)
    ref_name = os.path.relpath(args.reference, ROOT)
    build_name = os.path.relpath(args.build, ROOT)
    if args.markdown:
        print(f"| job | `{ref_name}` min / median (s) | `{build_name}` min / median (s) | ratio (min) |")
        print("|---|---:|---:|---:|")
        for name, rmin, rmed, bmin, bmed in rows:
            print(f"| {name} | {rmin:.2f} / {rmed:.2f} | {bmin:.2f} / {bmed:.2f} | {bmin / rmin:.2f} |")
    else:
        for name, rmin, rmed, bmin, bmed in rows:
            print(f"{name:50s} {ref_name} {rmin:7.2f} s   {build_name} {bmin:7.2f} s   "
                  f"ratio {bmin / rmin:5.2f}")


if __name__ == "__main__":
    main()
