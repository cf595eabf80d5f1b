#!/usr/bin/env python3
"""Medians over the rounds of several bench/server/cached.sh outputs, pooled.

    python3 bench/server/pool_cached.py run1.txt run2.txt ...

Reads the per-run rows each output prints (tile, depth, bytes, server, req/s, p99, p50, errors,
CPU us per request, wrk CPU %), and prints per tile and server the median over all of them,
and for each planet-server build its ratios against nginx's best configuration (the variant of
the highest pooled median req/s): req/s, nginx p99 / its p99, and the CPU per request of both.
"""
import collections
import statistics
import sys


def rows_of(paths):
    for path in paths:
        for line in open(path):
            f = line.split()
            if len(f) == 10 and f[1].isdigit() and f[2].isdigit():
                tile, depth, _, server, rps, p99, _, _, us, wrk = f
                yield (tile, depth), server, float(rps), float(p99), float(us), float(wrk)


def main(paths):
    if not paths:
        sys.exit("usage: pool_cached.py CACHED_SH_OUTPUT...")
    by = collections.defaultdict(lambda: collections.defaultdict(list))
    for tile, server, *values in rows_of(paths):
        by[tile][server].append(values)
    print(f"{'tile':<7}{'server':<24}{'n':>3}{'req/s':>9}{'p99':>7}{'us':>7}{'wrk%':>6}")
    for tile, servers in by.items():
        med = {s: [len(v)] + [statistics.median(x[i] for x in v) for i in range(4)]
               for s, v in servers.items()}
        nginx = [s for s in med if s.startswith("nginx:")]
        best = max(nginx, key=lambda s: med[s][1]) if nginx else None
        for s, (n, rps, p99, us, wrk) in med.items():
            extra = ""
            if best and not s.startswith("nginx:"):
                b = med[best]
                extra = (f"  vs {best}: req/s {rps / b[1]:.2f} p99 {b[2] / p99:.2f}"
                         f" cpu {us:.1f}/{b[3]:.1f}")
            print(f"{' '.join(tile):<7}{s:<24}{n:>3}{rps:>9.0f}{p99:>7.2f}{us:>7.1f}{wrk:>6.0f}{extra}")


if __name__ == "__main__":
    main(sys.argv[1:])
