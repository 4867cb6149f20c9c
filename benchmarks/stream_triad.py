#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""A STREAM-like triad a = b + s c with numpy, run as 1 and as 2 simultaneous
processes, to measure how much memory bandwidth a second rank adds.

Usage: /usr/bin/python3 benchmarks/stream_triad.py [--mib 400] [--repeats 20]

Each process times `repeats` triads on arrays of `mib` MiB each (far beyond
the caches) and reports the best and the median bandwidth, counting 24 bytes
per element (read b, read c, write a; numpy's temporaries are avoided with
out=). Prints the single-process bandwidth, the sum over the two
simultaneous processes, and their ratio (the bound on a memory-bound 2-rank
speed-up).
"""

import argparse
import multiprocessing
import time

import numpy as np


def triad(mib, repeats, start, queue):
    n = mib * 1024 * 1024 // 8
    a = np.zeros(n)
    b = np.random.rand(n)
    c = np.random.rand(n)
    s = 1.5
    np.multiply(c, s, out=a)
    np.add(a, b, out=a)
    start.wait()
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        np.multiply(c, s, out=a)  # a = s c (reads c, writes a)
        np.add(a, b, out=a)  # a += b (reads a and b, writes a)
        t1 = time.perf_counter()
        # two passes: 16 + 24 bytes per element actually moved
        rates.append(40 * n / (t1 - t0) / 1e9)
    queue.put((max(rates), float(np.median(rates))))


def measure(processes, mib, repeats):
    start = multiprocessing.Barrier(processes)
    queue = multiprocessing.Queue()
    workers = [multiprocessing.Process(target=triad, args=(mib, repeats, start, queue)) for _ in range(processes)]
    for w in workers:
        w.start()
    results = [queue.get() for _ in workers]
    for w in workers:
        w.join()
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mib", type=int, default=400)
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    one = measure(1, args.mib, args.repeats)
    two = measure(2, args.mib, args.repeats)
    best1, median1 = one[0]
    best2 = sum(r[0] for r in two)
    median2 = sum(r[1] for r in two)
    print(f"1 process : best {best1:6.2f} GB/s, median {median1:6.2f} GB/s")
    print(f"2 processes: best {best2:6.2f} GB/s, median {median2:6.2f} GB/s (sum over both)")
    print(f"ratio 2/1  : best {best2 / best1:5.2f}, median {median2 / median1:5.2f}")


if __name__ == "__main__":
    main()
