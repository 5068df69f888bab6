"""Seeded random scenes for the reference comparisons: an ego on a bicycle-model arc and
objects with explicit multimodal paths (lane keeping, lane changes, turns, braking, stopped).

Every number is rounded to float32 before it is used, so the core (f32) and the reference
(f64) start from bit-identical inputs and any difference is the computation's.
"""

import math

import numpy as np


def f32(x):
    return float(np.float32(x))


def arc_path(x0, y0, heading, curvature, length, n):
    """n points along an arc of constant curvature."""
    s = np.linspace(0.0, length, n)
    if abs(curvature) < 1e-9:
        lx, ly = s, np.zeros_like(s)
    else:
        lx = np.sin(curvature * s) / curvature
        ly = (1.0 - np.cos(curvature * s)) / curvature
    c, sn = math.cos(heading), math.sin(heading)
    return [[f32(x0 + c * a - sn * b), f32(y0 + sn * a + c * b)] for a, b in zip(lx, ly)]


def lane_change_path(x0, y0, heading, length, offset, n):
    """A sinusoidal lateral profile over the path: the kinematic lane-change shape."""
    s = np.linspace(0.0, length, n)
    lat = offset * 0.5 * (1.0 - np.cos(math.pi * np.clip(s / (0.7 * length), 0.0, 1.0)))
    c, sn = math.cos(heading), math.sin(heading)
    return [[f32(x0 + c * a - sn * b), f32(y0 + sn * a + c * b)] for a, b in zip(s, lat)]


def braking_path(x0, y0, heading, speed, decel, n):
    """Points every 0.5 s of a constant deceleration to a stop; repeated points at the stop
    (the core merges them, so does the reference)."""
    pts = []
    c, sn = math.cos(heading), math.sin(heading)
    for i in range(n):
        t = 0.5 * i
        t_stop = speed / decel
        tt = min(t, t_stop)
        s = speed * tt - 0.5 * decel * tt * tt
        pts.append([f32(x0 + c * s), f32(y0 + sn * s)])
    return pts


def random_object(rng, ego_speed, oid):
    kind = rng.choice(["lead", "adjacent", "oncoming", "crossing", "stopped", "far"],
                      p=[0.3, 0.25, 0.1, 0.1, 0.15, 0.1])
    if kind == "lead":
        x, y, h = rng.uniform(5, 80), rng.normal(0, 0.6), rng.normal(0, 0.05)
        v = max(0.0, ego_speed + rng.uniform(-15, 5))
    elif kind == "adjacent":
        x, y, h = rng.uniform(-5, 60), rng.choice([-1, 1]) * rng.uniform(2.5, 4.5), rng.normal(0, 0.05)
        v = max(0.0, ego_speed + rng.uniform(-15, 5))
    elif kind == "oncoming":
        x, y, h = rng.uniform(30, 150), rng.uniform(2.5, 5.0), math.pi + rng.normal(0, 0.05)
        v = rng.uniform(5, 30)
    elif kind == "crossing":
        x, y = rng.uniform(15, 70), rng.choice([-1, 1]) * rng.uniform(5, 20)
        h = -math.copysign(math.pi / 2, y) + rng.normal(0, 0.2)
        v = rng.uniform(1, 12)
    elif kind == "stopped":
        x, y, h = rng.uniform(5, 120), rng.normal(0, 1.5), rng.normal(0, 0.1)
        v = 0.0
    else:
        x, y, h = rng.uniform(150, 240), rng.normal(0, 4), rng.normal(0, 0.05)
        v = rng.uniform(0, 35)
    cls = rng.choice(["car", "car", "car", "truck", "motorcycle", "bicycle", "pedestrian", "unknown"])
    length, width = {"car": (4.6, 1.85), "truck": (12.0, 2.5), "motorcycle": (2.2, 0.8),
                     "bicycle": (1.8, 0.6), "pedestrian": (0.5, 0.5), "unknown": (rng.uniform(0, 6), rng.uniform(0, 3))}[cls]
    n = 13
    reach = v * 6.0
    modes = []
    if v < 0.3:
        modes.append({"p": 1.0, "path": [[f32(x), f32(y)]]})
    else:
        k = rng.integers(1, 7)
        for i in range(k):
            shape = rng.choice(["straight", "arc", "change", "brake"])
            if shape == "straight":
                path = arc_path(x, y, h, 0.0, reach, n)
            elif shape == "arc":
                path = arc_path(x, y, h, rng.normal(0, 0.02), reach, n)
            elif shape == "change":
                path = lane_change_path(x, y, h, reach, rng.choice([-3.5, 3.5]), n)
            else:
                path = braking_path(x, y, h, v, rng.uniform(2, 8), n)
            modes.append({"p": f32(rng.uniform(0.05, 1.0)), "path": path})
    vx_ground, vy_ground = v * math.cos(h), v * math.sin(h)
    return {
        "id": oid,
        "position": [f32(x), f32(y)],
        "velocity_rel": [f32(vx_ground - ego_speed), f32(vy_ground)],
        "heading": f32(h) if rng.random() < 0.7 else None,
        "length": f32(length),
        "width": f32(width),
        "class": str(cls),
        "modes": modes,
    }


def random_ego(rng):
    speed = f32(rng.uniform(3, 40))
    r = rng.random()
    if r < 0.3:
        yaw = 0.0
    elif r < 0.9:
        yaw = f32(speed * rng.normal(0, 0.01))  # curvature of a few 1e-3 to 1e-2 1/m
    else:
        yaw = f32(rng.uniform(-0.5, 0.5))
    steer = f32(rng.normal(0, 0.05)) if rng.random() < 0.2 else None
    return {"speed": speed, "yaw_rate": yaw, "steering_angle": steer, "wheelbase": 2.7,
            "mass": 1600.0, "class": "car"}


def random_scene(rng, n_objects):
    ego = random_ego(rng)
    objects = [random_object(rng, ego["speed"], i) for i in range(n_objects)]
    return {"ego": ego, "objects": objects}


def random_points(rng, scene, ego_model, n):
    """Points where the fields are interesting: near the ego arc, near every mode's path and
    footprint (Gaussian offsets of a few widths), and uniform over the scene's box."""
    pts = []
    L = max(ego_model.length, 1.0)
    k = ego_model.kappa
    for _ in range(n // 3):
        s = rng.uniform(-5, L + 5)
        if abs(k) < 1e-9:
            px, py = s, 0.0
        else:
            px, py = math.sin(k * s) / k, (1 - math.cos(k * s)) / k
        pts.append([px + rng.normal(0, 1.0), py + rng.normal(0, 2.0)])
    objs = scene["objects"]
    for _ in range(n // 3):
        o = objs[rng.integers(len(objs))]
        m = o["modes"][rng.integers(len(o["modes"]))]
        p = m["path"][rng.integers(len(m["path"]))]
        pts.append([p[0] + rng.normal(0, 3.0), p[1] + rng.normal(0, 2.0)])
    while len(pts) < n:
        pts.append([rng.uniform(-20, 250), rng.uniform(-40, 40)])
    return [[f32(x), f32(y)] for x, y in pts]
