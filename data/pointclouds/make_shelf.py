#!/usr/bin/env python3
"""Writes shelf.ply: the points of a bookshelf (two sides, a back and three boards) on a 2 cm grid,
as a depth sensor would sample its surfaces. Units: metres; the shelf's frame has z up, the open
side toward -x. Regenerate with: python3 data/pointclouds/make_shelf.py > data/pointclouds/shelf.ply"""

step = 0.02
width, depth, height = 0.8, 0.35, 0.9
points = []

def grid(n0, n1):
    return [(i * step, j * step) for i in range(int(n0 / step) + 1) for j in range(int(n1 / step) + 1)]

for y in (-width / 2, width / 2):                     # sides
    points += [(x, y, z) for x, z in grid(depth, height)]
points += [(depth, y - width / 2, z) for y, z in grid(width, height)]   # back
for z in (0.0, 0.45, 0.9):                            # boards
    points += [(x, y - width / 2, z) for x, y in grid(depth, width)]

print("ply\nformat ascii 1.0\ncomment a bookshelf sampled on a 2 cm grid, written for irk")
print(f"element vertex {len(points)}\nproperty float x\nproperty float y\nproperty float z\nend_header")
for p in points:
    print(f"{p[0]:.4f} {p[1]:.4f} {p[2]:.4f}")
