#!/usr/bin/env python3
"""An independent implementation of docs/generation.md, in Python, written from the spec alone.

It recomputes every node corner in the golden files it is given (tests/data/golden_corners.txt:
planets without the fine-scale schedule; tests/data/golden_detail_corners.txt: planets with
detail_level and detail_roughness, docs/generation.md section 5) and fails unless each coordinate
and height matches bit for bit, showing that the spec is precise enough to reproduce a planet in
another language. Python floats are IEEE-754 binary64 and math.sqrt is correctly rounded.
"""
import math
import sys

MASK = (1 << 64) - 1
ONE = 1 << 30

TETRA = [
    (0.0, 0.0, 1.0),
    (0.0, float.fromhex("0x1.e2b7dddfefa67p-1"), -float.fromhex("0x1.5555555555555p-2")),
    (float.fromhex("0x1.a20bd700c2c3dp-1"), -float.fromhex("0x1.e2b7dddfefa67p-2"),
     -float.fromhex("0x1.5555555555555p-2")),
    (-float.fromhex("0x1.a20bd700c2c3dp-1"), -float.fromhex("0x1.e2b7dddfefa67p-2"),
     -float.fromhex("0x1.5555555555555p-2")),
]
FACES = {"L": (2, 1, 0), "T": (0, 3, 2), "C": (1, 2, 3), "R": (3, 0, 1)}


def mix64(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


class Planet:
    def __init__(self, seed, roughness, variance, detail_level=0, detail_roughness=0.4):
        assert 0 < roughness <= 1 and 0 < variance <= 1
        assert 0 <= detail_level <= 30 and 0 < detail_roughness <= 1
        self.seed_key = mix64((seed + 0x9E3779B97F4A7C15) & MASK)
        self.dh = [variance]
        for k in range(1, 31):
            fine = detail_level > 0 and k > detail_level
            self.dh.append(self.dh[-1] * (detail_roughness if fine else roughness))

    def unit(self, key):
        k_ab = key[0] | (key[1] << 32)
        k_cd = key[2] | (key[3] << 32)
        h = mix64(mix64(self.seed_key ^ k_ab) ^ k_cd)
        return (h >> 11) * 2.0**-53

    def midpoint(self, level, p, q):
        """p, q: (x, y, z, height, morph, key); returns the displaced midpoint."""
        key = tuple(p[5][i] // 2 + q[5][i] // 2 for i in range(4))
        sx, sy, sz = p[0] + q[0], p[1] + q[1], p[2] + q[2]
        length = math.sqrt((sx * sx + sy * sy) + sz * sz)
        offset = (p[3] + q[3]) * 0.5
        height = offset + (self.unit(key) - 0.5) * self.dh[level]
        scale = (1.0 + height) / length
        return (sx * scale, sy * scale, sz * scale, height, offset, key)


def tetra_vertex(i):
    key = [0, 0, 0, 0]
    key[i] = ONE
    return TETRA[i] + (0.0, 0.0, tuple(key))


def corners(planet, path):
    a, b, c = (tetra_vertex(i) for i in FACES[path[0]])
    for level, letter in enumerate(path[1:], start=1):
        mid = lambda p, q: planet.midpoint(level, p, q)
        if letter == "L":
            a, b, c = mid(c, a), mid(b, c), c
        elif letter == "T":
            a, b, c = a, mid(a, b), mid(c, a)
        elif letter == "C":
            a, b, c = mid(b, c), mid(c, a), mid(a, b)
        else:
            a, b, c = mid(a, b), b, mid(b, c)
    return {"a": a, "b": b, "c": c}


def parse(line):
    """A golden line: seed R V [L_d R_f] path corner x y z height morph (10 or 12 fields)."""
    fields = line.split()
    if len(fields) == 12:
        seed, r, v, ld, rf, path, corner, *values = fields
        planet = Planet(int(seed), float.fromhex(r), float.fromhex(v), int(ld), float.fromhex(rf))
    else:
        seed, r, v, path, corner, *values = fields
        planet = Planet(int(seed), float.fromhex(r), float.fromhex(v))
    return planet, seed, path, corner, values


def main(golden_paths):
    checked = failed = 0
    lines = [line for p in golden_paths for line in open(p)]
    for line in lines:
        if not line.strip() or line.startswith("#"):
            continue
        planet, seed, path, corner, values = parse(line)
        got = corners(planet, path)[corner][:5]
        want = tuple(float.fromhex(x) for x in values)
        checked += 1
        if got != want:
            failed += 1
            print(f"MISMATCH seed {seed} path {path} corner {corner}: {got} != {want}")
    print(f"{checked - failed} passed, {failed} failed")
    return 1 if failed or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
