#!/usr/bin/env python3
"""Writes rock.obj and the robot placements of paper-5: an irregular,
non-convex payload (a dented, elongated rock, like a piece of debris) and ten
robots spread approximately uniformly over its boundary.

Deterministic: no randomness, so the committed files can be regenerated
byte for byte with `python3 generate_rock.py`.
"""
import json
import math

SUBDIVISIONS = 3
SCALE = (0.9, 0.6, 0.45)          # semi-axes of the rock before dents (m)
ROBOT_HALF = 0.16                 # half the Astrobee cube edge (m)
ARM = 0.08                        # gap between the cube and the grip (m)
ROBOTS = 10


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def icosphere(levels):
    t = (1 + math.sqrt(5)) / 2
    verts = [normalize(v) for v in [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                                    (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                verts.append(normalize(tuple((verts[a][k] + verts[b][k]) / 2 for k in range(3))))
                cache[key] = len(verts) - 1
            return cache[key]

        faces = [f for a, b, c in faces for f in
                 [(a, mid(a, b), mid(c, a)), (b, mid(b, c), mid(a, b)), (c, mid(c, a), mid(b, c)),
                  (mid(a, b), mid(b, c), mid(c, a))]]
    return verts, faces


def radius(d):
    """Radial profile: two deep dents and a lobe make the rock non-convex."""
    x, y, z = d
    dent1 = 0.45 * math.exp(-((x - 0.2) ** 2 + (y - 0.95) ** 2 + z ** 2) / 0.08)
    dent2 = 0.35 * math.exp(-((x + 0.7) ** 2 + y ** 2 + (z - 0.7) ** 2) / 0.1)
    lobe = 0.25 * math.exp(-((x - 0.9) ** 2 + (y + 0.3) ** 2 + z ** 2) / 0.15)
    ripple = 0.04 * math.sin(5 * x) * math.cos(4 * y)
    return 1.0 - dent1 - dent2 + lobe + ripple


def surface_point(d):
    r = radius(d)
    return tuple(SCALE[k] * d[k] * r for k in range(3))


def ray_hit(direction, verts, faces):
    """Farthest intersection of the ray from the origin with the mesh."""
    best = None
    for a, b, c in faces:
        p0, p1, p2 = verts[a], verts[b], verts[c]
        e1 = [p1[k] - p0[k] for k in range(3)]
        e2 = [p2[k] - p0[k] for k in range(3)]
        h = cross(direction, e2)
        det = dot(e1, h)
        if abs(det) < 1e-12:
            continue
        s = [-p0[k] for k in range(3)]
        u = dot(s, h) / det
        q = cross(s, e1)
        v = dot(direction, q) / det
        if u < 0 or v < 0 or u + v > 1:
            continue
        t = dot(e2, q) / det
        if t > 0 and (best is None or t > best[0]):
            best = (t, normalize(cross(e1, e2)))
    return best


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(a[k] * b[k] for k in range(3))


def main():
    dirs, faces = icosphere(SUBDIVISIONS)
    verts = [surface_point(d) for d in dirs]
    with open("rock.obj", "w") as out:
        out.write("# Irregular non-convex payload for paper-5 (generate_rock.py)\n")
        for v in verts:
            out.write("v %.6f %.6f %.6f\n" % v)
        for a, b, c in faces:
            out.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))
    # Fibonacci directions: an approximately uniform spread over the sphere.
    robots = []
    golden = math.pi * (3 - math.sqrt(5))
    for i in range(ROBOTS):
        z = 1 - 2 * (i + 0.5) / ROBOTS
        r = math.sqrt(1 - z * z)
        d = normalize((SCALE[0] * r * math.cos(golden * i), SCALE[1] * r * math.sin(golden * i), SCALE[2] * z))
        t, normal = ray_hit(d, verts, faces)
        grip = tuple(round(t * d[k], 4) for k in range(3))
        centre = tuple(round(grip[k] + (ROBOT_HALF + ARM) * normal[k], 4) for k in range(3))
        robots.append({"position": list(centre), "grip": list(grip)})
    print(json.dumps(robots))


if __name__ == "__main__":
    main()
