#!/usr/bin/env python3
"""DistMotion (the motion-graph paper eq. 3) the way one would write it with numpy and scipy.

DistPose(i, j) is the sum over feature points of the Euclidean distance (scipy's cdist per
feature, summed); DistMotion(p, q) is the mean of DistPose(p + i, q + i) for i = 1 - N .. N, a
box filter along the diagonals, taken here from cumulative sums along each diagonal. Entries
whose window leaves either clip are NaN. Rows are processed in blocks (with a halo of N - 1
rows above and N below) so that large clips fit in memory.

Input: features as frames x (3K) float arrays, column k * 3 + axis (as bench_similarity
--dump writes them). This is the baseline that tools/bench/compare_similarity.py times.
"""

import argparse
import sys
import time

import numpy as np
from scipy.spatial.distance import cdist


def dist_pose(a, b):
    """DistPose for every pair of rows of a (n x 3K) and b (m x 3K), float64."""
    features = a.shape[1] // 3
    total = np.zeros((a.shape[0], b.shape[0]))
    for k in range(features):
        total += cdist(a[:, 3 * k:3 * k + 3], b[:, 3 * k:3 * k + 3])
    return total


def diagonal_box_mean(pose, window):
    """Mean of pose[i + t, j + t], t = 0 .. 2N - 1, for every (i, j) where it fits.

    Cumulative sums along the diagonals: S[i + 1, j + 1] = S[i, j] + pose[i, j]; the window sum is
    then a difference of two entries of S.
    """
    n, m = pose.shape
    span = 2 * window
    sums = np.zeros((n + 1, m + 1))
    for i in range(n):
        sums[i + 1, 1:] = sums[i, :-1] + pose[i]
    return (sums[span:, span:] - sums[:n - span + 1, :m - span + 1]) / span


def dist_motion_blocks(a, b, window, block_rows=2048):
    """Yields (first_row, rows) blocks of the n x m DistMotion matrix (float32, NaN outside)."""
    n, m = a.shape[0], b.shape[0]
    for first in range(0, n, block_rows):
        last = min(n, first + block_rows)  # rows [first, last) of the output
        out = np.full((last - first, m), np.nan, dtype=np.float32)
        # Defined rows p need frames p + 1 - N .. p + N of a.
        p0 = max(first, window - 1)
        p1 = min(last, n - window)
        if p1 > p0:
            pose = dist_pose(a[p0 - window + 1:p1 + window], b)
            out[p0 - first:p1 - first, window - 1:m - window] = diagonal_box_mean(pose, window)
        yield first, out


def dist_motion(a, b, window, block_rows=2048):
    """The whole n x m DistMotion matrix, float32."""
    result = np.empty((a.shape[0], b.shape[0]), dtype=np.float32)
    for first, rows in dist_motion_blocks(a, b, window, block_rows):
        result[first:first + rows.shape[0]] = rows
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", help="features of clip A (.npy, frames x 3K)")
    parser.add_argument("b", help="features of clip B (.npy, frames x 3K)")
    parser.add_argument("--window", type=int, default=5)
    parser.add_argument("--out", help="write the DistMotion matrix here (.npy)")
    args = parser.parse_args()
    a = np.load(args.a).astype(np.float64)
    b = np.load(args.b).astype(np.float64)
    start = time.perf_counter()
    if args.out:
        np.save(args.out, dist_motion(a, b, args.window))
    else:
        lowest = np.inf
        for _, rows in dist_motion_blocks(a, b, args.window):
            lowest = min(lowest, float(np.nanmin(rows)))
    seconds = time.perf_counter() - start
    pairs = a.shape[0] * b.shape[0]
    print(f"{pairs} pairs in {seconds:.3f} s: {pairs / seconds:.4g} pairs/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
