#!/usr/bin/env python3
"""Distinct cache lines and 4 KiB pages that `voxshell bench runtime`'s sphere touches per tick (a model: N
points uniform on a sphere of radius G/4 voxels at the grid's center, one voxel each), for an i16 voxmap's
bricks (4x4x2 voxels a line; an f32 one's 4x2x2 for the line count) in rows of bricks (x fastest, a page 256 voxels of one brick row at G >= 256) and
in tiles of 4 KiB (16x16x8 voxels). Usage: benchmarks/count_pages.py [G N]..."""
import math
import random
import sys


def count(grid, points, seed=1):
    rng = random.Random(seed)
    lines, lines_f32, tiles, rows = set(), set(), set(), set()
    for _ in range(points):
        x, y, z = (rng.gauss(0, 1) for _ in range(3))
        r = math.sqrt(x * x + y * y + z * z)
        i, j, k = (int(math.floor(c / r * grid / 4 + grid / 2 + 0.3)) for c in (x, y, z))
        lines.add((i >> 2, j >> 2, k >> 1))
        lines_f32.add((i >> 2, j >> 1, k >> 1))
        tiles.add((i >> 4, j >> 4, k >> 3))
        rows.add((i >> 8, j >> 2, k >> 1))
    return len(lines), len(lines_f32), len(rows), len(tiles)


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:]] or [256, 100000, 512, 100000, 512, 10000]
    print("| grid | points | lines (i16) | MB | lines (f32 bricks, 4x2x2) | pages, brick rows | pages, tiles |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for g, n in zip(args[::2], args[1::2]):
        l, lf, rows, tiles = count(g, n)
        print(f"| {g}^3 | {n} | {l} | {l * 64 / 1e6:.2f} | {lf} | {rows} | {tiles} |")
