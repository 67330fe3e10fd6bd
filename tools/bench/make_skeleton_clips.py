#!/usr/bin/env python3
"""Writes seeded skeleton-only clips (Kinect v2 style CSV, Kinect v1 joints) for whole-command
benchmarks: a person repeating an arm-and-leg motion with its own period, slow drift and
sensor jitter, so that self-loops and transitions exist as in real captures.

    make_skeleton_clips.py --out DIR --frames 108000 --name long
    make_skeleton_clips.py --out DIR --clips 49 --frames 1226 --name corpus

Needs numpy (Debian's /usr/bin/python3 has it).
"""
import argparse
import os

import numpy as np

# Kinect v1 joints and a rest pose in Kinect space (metres; +x left, +y up, +z forward).
JOINTS = [
    ("HipCenter", (0.00, 0.00, 2.60)), ("Spine", (0.00, 0.10, 2.60)),
    ("ShoulderCenter", (0.00, 0.45, 2.60)), ("Head", (0.00, 0.65, 2.60)),
    ("ShoulderLeft", (0.18, 0.40, 2.60)), ("ElbowLeft", (0.25, 0.15, 2.60)),
    ("WristLeft", (0.28, -0.08, 2.58)), ("HandLeft", (0.29, -0.15, 2.57)),
    ("ShoulderRight", (-0.18, 0.40, 2.60)), ("ElbowRight", (-0.25, 0.15, 2.60)),
    ("WristRight", (-0.28, -0.08, 2.58)), ("HandRight", (-0.29, -0.15, 2.57)),
    ("HipLeft", (0.10, -0.05, 2.60)), ("KneeLeft", (0.11, -0.45, 2.62)),
    ("AnkleLeft", (0.11, -0.85, 2.64)), ("FootLeft", (0.11, -0.90, 2.55)),
    ("HipRight", (-0.10, -0.05, 2.60)), ("KneeRight", (-0.11, -0.45, 2.62)),
    ("AnkleRight", (-0.11, -0.85, 2.64)), ("FootRight", (-0.11, -0.90, 2.55)),
]
# Which joints swing and how much (metres): the hands and elbows most, the feet a little.
SWING = {"ElbowLeft": 0.15, "WristLeft": 0.30, "HandLeft": 0.35, "ElbowRight": 0.15,
         "WristRight": 0.30, "HandRight": 0.35, "KneeLeft": 0.05, "AnkleLeft": 0.08,
         "FootLeft": 0.10, "KneeRight": 0.05, "AnkleRight": 0.08, "FootRight": 0.10,
         "Head": 0.02}


def clip(frames, fps, rng):
    t = np.arange(frames) / fps
    period = rng.uniform(1.2, 3.0)
    # The phase advances with a slowly varying rate: repetitions are similar, never identical.
    rate = 1.0 + 0.05 * np.sin(2 * np.pi * t / rng.uniform(20.0, 60.0))
    phase = 2 * np.pi * np.cumsum(rate) / (fps * period)
    rest = np.array([p for _, p in JOINTS])
    positions = np.repeat(rest[None, :, :], frames, axis=0)
    for j, (name, _) in enumerate(JOINTS):
        amplitude = SWING.get(name, 0.0)
        if amplitude == 0.0:
            continue
        side = 1.0 if name.endswith("Left") else -1.0
        positions[:, j, 0] += side * 0.5 * amplitude * np.sin(phase)
        positions[:, j, 1] += amplitude * (1.0 - np.cos(phase))
        positions[:, j, 2] -= 0.3 * amplitude * np.sin(2 * phase)
    # The whole body wanders a little in front of the sensor; the sensor jitters.
    drift = np.cumsum(rng.normal(0.0, 0.0005, size=(frames, 1, 3)), axis=0)
    positions += drift + rng.normal(0.0, 0.004, size=positions.shape)
    return t, positions


def write_csv(path, t, positions):
    header = ["time"] + [f"{name}_{axis}" for name, _ in JOINTS for axis in "XYZ"]
    table = np.concatenate([t[:, None], positions.reshape(len(t), -1)], axis=1)
    np.savetxt(path, table, delimiter=",", header=",".join(header), comments="",
               fmt=["%.6f"] + ["%.5f"] * positions[0].size)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="folder for the CSV files")
    parser.add_argument("--frames", type=int, required=True, help="frames per clip")
    parser.add_argument("--clips", type=int, default=1)
    parser.add_argument("--name", default="clip")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    for k in range(args.clips):
        t, positions = clip(args.frames, args.fps, rng)
        suffix = f"_{k:03d}" if args.clips > 1 else ""
        write_csv(os.path.join(args.out, f"{args.name}{suffix}.csv"), t, positions)


if __name__ == "__main__":
    main()
