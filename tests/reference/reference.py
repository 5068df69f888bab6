"""An independent NumPy implementation of the EDRF paper's equations (Jiang et al.), written
the way a researcher would: float64 arrays, every field evaluated on a fine Cartesian grid,
and F found by brute force as the largest product on that grid.

It implements the paper plus the deviations documented in docs/deviations.md, each one
re-derived here from that text and the paper, not from the Rust code:

* virtual mass M = m·T·(α·v^β + γ) with v in km/h, clamped to 0…300 km/h;
* class masses and type factors (the paper gives none): docs/deviations.md, params table;
* the ego field is zero beyond the arc's end, and behind the rear axle (s < 0) it is the
  s = 0 cross-section swept round the start, a_ego(0)·exp(−|p|/c_ego) ("No backward leak");
* the ego arc is capped at a half turn, π/|κ|;
* δ = atan(L·ω / max(v, 1 m/s)) when no steering angle is measured, clamped so |κ| ≤ 1 1/m;
* an object mode's nearest-point projection is clamped at both ends, so behind the start the
  field is the s = 0 cross-section swept round the start point ("No backward leak");
* κ̄ of a mode is Σ|turning angle at interior vertices| / path length ("κ̄");
* the footprint occupancy term for stopped objects, max(Σ p_i·DRP_i, DRP_occ) ("Occupancy");
* F is the maximum over the fixed region −20…120 m × ±16 m ("F on a fixed grid").

Scenes are plain dicts (the JSON that tests/reference/compare.py also sends to the core's
`reference_io` example); see `scene_schema` at the bottom of this file.
"""

import math

import numpy as np

PAPER = {
    # Table II.
    "q": 1e-4,
    "b": 0.04,
    "k": 1.0,
    "c": 0.5,
    "alpha": 1.566e-14,
    "beta": 6.687,
    "gamma": 0.3345,
    # Table III.
    "q_ego": 0.004,
    "b_ego": 0.05,
    "k_ego": 1.0,
    "c_ego": 0.5,
    "t_la": 6.0,
    # Not in the paper: the occupancy term and the IR floor.
    "occ_reach": 30.0,
    "occ_edge": 0.5,
    "negligible_ir": 1e-6,
}

# (mass kg, type factor) per class; docs/deviations.md "Type factor and class masses".
CLASSES = {
    "unknown": (1500.0, 1.0),
    "car": (1500.0, 1.0),
    "truck": (12000.0, 1.0),
    "motorcycle": (250.0, 4.0),
    "bicycle": (90.0, 10.0),
    "pedestrian": (75.0, 15.0),
}

KMH_PER_MPS = 3.6
MAX_SPEED_KMH = 300.0
MIN_SPEED_FOR_YAW = 1.0
MAX_CURVATURE = 1.0


def virtual_mass(m, type_factor, speed_mps, P=PAPER):
    """Eq. 5 with the speed in km/h."""
    v = min(max(speed_mps * KMH_PER_MPS, 0.0), MAX_SPEED_KMH)
    return m * type_factor * (P["alpha"] * v ** P["beta"] + P["gamma"])


# ------------------------------------------------------------------------------------------
# Ego: Laplace-like cross-section along the bicycle-model arc (eqs. 6-9).


class EgoModel:
    """The ego's field from its motion: R = L / tan δ, path length v·t_la."""

    def __init__(self, ego, P=PAPER):
        self.P = P
        v = float(ego["speed"])
        L = float(ego["wheelbase"])
        if ego.get("steering_angle") is not None:
            delta = float(ego["steering_angle"])
        else:
            delta = math.atan(L * float(ego["yaw_rate"]) / max(v, MIN_SPEED_FOR_YAW))
        dmax = math.atan(L * MAX_CURVATURE)
        delta = min(max(delta, -dmax), dmax)
        self.delta = delta
        self.kappa = math.tan(delta) / L
        self.reach = v * P["t_la"]
        # A point on a circle is "near" the path twice beyond a half turn.
        self.length = self.reach if self.kappa == 0.0 else min(self.reach, math.pi / abs(self.kappa))
        m, t = CLASSES[ego.get("class", "car")]
        m = float(ego.get("mass", m))
        self.mass = virtual_mass(m, t, v, P)

    def frenet(self, X, Y):
        """(s, d) of points relative to the circle through the arc (x forward, y left)."""
        k = self.kappa
        if k == 0.0:
            return X.copy(), Y.copy()
        R = 1.0 / abs(k)
        cy = 1.0 / k  # centre (0, 1/κ)
        rx, ry = X, Y - cy
        # The start seen from the centre is (0, -1/κ); the travelled angle is the angle from it
        # to the point, counter-clockwise for a left turn and clockwise for a right turn.
        sx, sy = 0.0, -cy
        cross = sx * ry - sy * rx
        dot = sx * rx + sy * ry
        phi = np.arctan2(cross, dot) * np.sign(k)
        s = R * phi
        d = np.sign(k) * (R - np.hypot(rx, ry))
        return s, d

    def drp(self, X, Y):
        P = self.P
        s, d = self.frenet(X, Y)
        a = P["q_ego"] * np.abs(s - self.reach)
        lam = (P["b_ego"] + P["k_ego"] * abs(self.delta)) * s + P["c_ego"]
        inside = (s >= 0.0) & (s <= self.length)
        out = np.zeros_like(s)
        out[inside] = a[inside] * np.exp(-np.abs(d[inside]) / lam[inside])
        if self.length > 0.0:
            # Behind the rear axle: the s = 0 cross-section swept round the start point.
            behind = s < 0.0
            r = np.hypot(X[behind], Y[behind])
            out[behind] = P["q_ego"] * self.reach * np.exp(-r / P["c_ego"])
        return out

    def edrf(self, X, Y):
        return self.mass * self.drp(X, Y)

    def peak(self):
        return self.mass * self.P["q_ego"] * self.reach if self.length > 0 else 0.0

    def box(self, ir_floor, other_peak):
        """A box outside which EDRF_ego·other_peak < ir_floor: the arc's box grown by the
        distance at which the widest cross-section has decayed that far."""
        if self.length <= 0 or self.peak() * other_peak <= ir_floor:
            return None
        lam_max = (self.P["b_ego"] + self.P["k_ego"] * abs(self.delta)) * self.length + self.P["c_ego"]
        grow = lam_max * math.log(self.peak() * other_peak / ir_floor)
        s = np.linspace(0.0, self.length, 721)
        if self.kappa == 0.0:
            xs, ys = s, np.zeros_like(s)
        else:
            xs = np.sin(self.kappa * s) / self.kappa
            ys = (1.0 - np.cos(self.kappa * s)) / self.kappa
        # Chord sag between dense samples is far below one grid step; add a step anyway.
        return (xs.min() - grow - 0.1, xs.max() + grow + 0.1, ys.min() - grow - 0.1, ys.max() + grow + 0.1)


# ------------------------------------------------------------------------------------------
# Objects: Gaussian cross-section along each predicted mode (eqs. 1-4), plus occupancy.


def polyline_frenet(path, X, Y):
    """Brute-force nearest point on the polyline, clamped at both ends: (s, d², length)."""
    pts = np.asarray(path, dtype=np.float64)
    best_d2 = (X - pts[0, 0]) ** 2 + (Y - pts[0, 1]) ** 2
    best_s = np.zeros_like(X)
    s0 = 0.0
    for j in range(len(pts) - 1):
        ax, ay = pts[j]
        ex, ey = pts[j + 1] - pts[j]
        l2 = ex * ex + ey * ey
        t = np.clip(((X - ax) * ex + (Y - ay) * ey) / l2, 0.0, 1.0)
        d2 = (X - ax - t * ex) ** 2 + (Y - ay - t * ey) ** 2
        seg = math.sqrt(l2)
        better = d2 < best_d2
        best_d2 = np.where(better, d2, best_d2)
        best_s = np.where(better, s0 + t * seg, best_s)
        s0 += seg
    return best_s, best_d2, s0


def merged(path):
    """Consecutive points closer than 1 mm are one point (a segment needs a direction)."""
    out = [path[0]]
    for p in path[1:]:
        if math.hypot(p[0] - out[-1][0], p[1] - out[-1][1]) >= 1e-3:
            out.append(p)
    return out


def mean_abs_curvature(path):
    pts = np.asarray(path, dtype=np.float64)
    if len(pts) < 3:
        return 0.0
    seg = np.diff(pts, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1]).sum()
    if length <= 0:
        return 0.0
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    turn = np.angle(np.exp(1j * np.diff(heading)))  # wrapped to (-π, π]
    return float(np.abs(turn).sum() / length)


class ObjectModel:
    """An object's EDRF from its modes (already predicted), footprint and ground speed."""

    def __init__(self, obj, ego_speed, P=PAPER):
        self.P = P
        modes = [m for m in obj["modes"]]
        total = sum(float(m["p"]) for m in modes)
        self.modes = []
        for m in modes:
            path = merged([tuple(map(float, p)) for p in m["path"]])
            p = float(m["p"]) / total if total > 0 else 0.0
            kbar = mean_abs_curvature(path)
            length = float(np.hypot(*np.diff(np.asarray(path), axis=0).T).sum()) if len(path) > 1 else 0.0
            self.modes.append({"path": path, "p": p, "kbar": kbar, "length": length})
        cls = obj.get("class", "car")
        m, t = CLASSES[cls]
        m = float(obj.get("mass", m))
        vx = float(obj["velocity_rel"][0]) + ego_speed
        vy = float(obj["velocity_rel"][1])
        self.speed = math.hypot(vx, vy)
        self.mass = virtual_mass(m, t, self.speed, P)
        h = obj.get("heading")
        if h is None:
            h = math.atan2(vy, vx) if self.speed > 1.0 else 0.0
        self.centre = (float(obj["position"][0]), float(obj["position"][1]))
        self.axis = (math.cos(h), math.sin(h))
        # Radars report 0 for an unmeasured size; 0.2 m (a post) to 60 m (beyond a road train)
        # is what the core accepts ("Occupancy" in docs/deviations.md).
        self.half_length = 0.5 * min(max(float(obj["length"]), 0.2), 60.0)
        self.half_width = 0.5 * min(max(float(obj["width"]), 0.2), 60.0)

    def mode_drp(self, m, X, Y):
        P = self.P
        if m["length"] <= 0.0 or m["p"] <= 0.0:
            return np.zeros_like(X)
        s, d2, spt = polyline_frenet(m["path"], X, Y)
        a = P["q"] * (s - spt) ** 2
        sg = (P["b"] + P["k"] * m["kbar"]) * s + P["c"]
        # Behind the start the clamped projection gives s = 0 and d = the distance to the start:
        # the start's cross-section swept round it, never more than the value at s = 0.
        return m["p"] * a * np.exp(-d2 / (2.0 * sg * sg))

    def occupancy(self, X, Y):
        P = self.P
        wx, wy = X - self.centre[0], Y - self.centre[1]
        ax, ay = self.axis
        lx = np.maximum(np.abs(wx * ax + wy * ay) - self.half_length, 0.0)
        ly = np.maximum(np.abs(ax * wy - ay * wx) - self.half_width, 0.0)
        dist2 = lx * lx + ly * ly
        return P["q"] * P["occ_reach"] ** 2 * np.exp(-dist2 / (2.0 * P["occ_edge"] ** 2))

    def drp(self, X, Y):
        total = np.zeros_like(X)
        for m in self.modes:
            total = total + self.mode_drp(m, X, Y)
        return combine_occupancy(total, self.occupancy(X, Y))

    def edrf(self, X, Y):
        return self.mass * self.drp(X, Y)

    def peak(self):
        P = self.P
        modes = sum(m["p"] * P["q"] * m["length"] ** 2 for m in self.modes)
        occ = P["q"] * P["occ_reach"] ** 2
        return self.mass * max_combined(modes, occ)

    def box(self, ir_floor, other_peak):
        """A box outside which EDRF_obj·other_peak < ir_floor."""
        P = self.P
        pk = self.peak()
        if pk * other_peak <= ir_floor:
            return None
        ln = math.log(pk * other_peak / ir_floor)
        xs, ys = [], []
        ex = abs(self.axis[0]) * self.half_length + abs(self.axis[1]) * self.half_width
        ey = abs(self.axis[1]) * self.half_length + abs(self.axis[0]) * self.half_width
        g = P["occ_edge"] * math.sqrt(2.0 * ln)
        xs += [self.centre[0] - ex - g, self.centre[0] + ex + g]
        ys += [self.centre[1] - ey - g, self.centre[1] + ey + g]
        for m in self.modes:
            if m["length"] <= 0:
                continue
            sg = (P["b"] + P["k"] * m["kbar"]) * m["length"] + P["c"]
            g = sg * math.sqrt(2.0 * ln)
            pts = np.asarray(m["path"])
            xs += [pts[:, 0].min() - g, pts[:, 0].max() + g]
            ys += [pts[:, 1].min() - g, pts[:, 1].max() + g]
        return (min(xs) - 0.1, max(xs) + 0.1, min(ys) - 0.1, max(ys) + 0.1)


def combine_occupancy(modes, occ):
    """The footprint is as present as the strongest of its own term and the modes' sum."""
    return np.maximum(modes, occ)


def max_combined(modes_peak, occ_peak):
    return max(modes_peak, occ_peak)


# ------------------------------------------------------------------------------------------
# F: brute-force maximum of IR = EDRF_ego · EDRF_obj on a grid (eqs. 10-11).


def intersect(a, b):
    if a is None or b is None:
        return None
    x0, x1 = max(a[0], b[0]), min(a[1], b[1])
    y0, y1 = max(a[2], b[2]), min(a[3], b[3])
    if x0 >= x1 or y0 >= y1:
        return None
    return (x0, x1, y0, y1)


def grid_axis(lo, hi, step):
    """Grid lines at integer multiples of `step`, so every window shares one lattice (and the
    ego's centre line y = 0 is on it)."""
    i0 = math.floor(lo / step)
    i1 = math.ceil(hi / step)
    return np.arange(i0, i1 + 1, dtype=np.float64) * step


# The core searches F over a fixed ego-centred region (core/src/grid.rs, EXTENT): 20 m behind
# to 120 m ahead, 16 m either side. The reference maximises over the same region.
EXTENT = (-20.0, 120.0, -16.0, 16.0)


def f_bruteforce(ego, obj, step=0.05, chunk_rows=200):
    """F_ij = max over the grid of EDRF_ego·EDRF_obj, with where it is reached.

    The window is the overlap of the two fields' supports at the IR floor, so it holds every
    grid point whose IR can reach the floor; returns (0, None) when the fields cannot meet."""
    P = ego.P
    floor = P["negligible_ir"]
    win = intersect(ego.box(floor, obj.peak()), obj.box(floor, ego.peak()))
    win = intersect(win, EXTENT)
    if win is None:
        return 0.0, None, 0
    xs = grid_axis(win[0], win[1], step)
    ys = grid_axis(win[2], win[3], step)
    xs = xs[(xs >= EXTENT[0]) & (xs <= EXTENT[1])]
    ys = ys[(ys >= EXTENT[2]) & (ys <= EXTENT[3])]
    best, at = 0.0, None
    for r0 in range(0, len(ys), chunk_rows):
        Y, X = np.meshgrid(ys[r0 : r0 + chunk_rows], xs, indexing="ij")
        ir = ego.edrf(X, Y) * obj.edrf(X, Y)
        i = int(np.argmax(ir))
        if ir.flat[i] > best:
            best, at = float(ir.flat[i]), (float(X.flat[i]), float(Y.flat[i]))
    return best, at, len(xs) * len(ys)


def f_refined(ego, obj, at, step=0.05, fine=0.001):
    """Brute-force polish around a grid maximum: a fine grid over the surrounding cells. The
    0.05 m grid can miss the peak of the ego's Laplace cusp by up to exp(-0.025/λ)."""
    if at is None:
        return 0.0
    xs = np.arange(at[0] - step, at[0] + step + fine / 2, fine)
    ys = np.arange(at[1] - step, at[1] + step + fine / 2, fine)
    xs = xs[(xs >= EXTENT[0]) & (xs <= EXTENT[1])]
    ys = ys[(ys >= EXTENT[2]) & (ys <= EXTENT[3])]
    Y, X = np.meshgrid(ys, xs, indexing="ij")
    ir = ego.edrf(X, Y) * obj.edrf(X, Y)
    return float(ir.max())


def scene_schema():
    """The scene dict both sides read."""
    return {
        "ego": {"speed": "m/s", "yaw_rate": "rad/s", "steering_angle": "rad or null", "wheelbase": "m",
                "mass": "kg", "class": "car"},
        "objects": [{"id": 0, "position": [0, 0], "velocity_rel": [0, 0], "heading": "rad or null",
                     "length": 4.5, "width": 1.8, "class": "car", "mass": "kg (optional)",
                     "modes": [{"p": 1.0, "path": [[0, 0], [1, 0]]}]}],
        "points": [[0, 0]],
    }


# ------------------------------------------------------------------------------------------
# f32 conditioning: the range of values a correct f32 evaluation can return at a point.


def ulp32(x):
    return float(np.spacing(np.float32(abs(x))))


def _band(values):
    return (min(values), max(values))


def ego_band(ego, x, y, ulps=4):
    """Ego EDRF over s and d each perturbed by a few float32 ulps of the coordinates' scale:
    near the end of the arc a(s) = q|s − v·t_la| → 0 and its relative value is as uncertain
    as s is."""
    scale = max(abs(x), abs(y), ego.length, 1.0)
    ds = ulps * ulp32(scale)
    s, d = ego.frenet(np.array([x]), np.array([y]))
    s, d = float(s[0]), float(d[0])
    P = ego.P
    vals = []
    for ss in (s - ds, s, s + ds):
        for dd in (d - ds, d, d + ds):
            if 0.0 <= ss <= ego.length:
                lam = (P["b_ego"] + P["k_ego"] * abs(ego.delta)) * ss + P["c_ego"]
                vals.append(ego.mass * P["q_ego"] * abs(ss - ego.reach) * math.exp(-abs(dd) / lam))
            elif ss < 0.0 and ego.length > 0.0:
                r = math.hypot(x, y)
                for rr in (max(r - ds, 0.0), r, r + ds):
                    vals.append(ego.mass * P["q_ego"] * ego.reach * math.exp(-rr / P["c_ego"]))
            else:
                vals.append(0.0)
    return _band(vals)


def object_band(obj, x, y, ulps=4, tie=1e-6):
    """Object EDRF over every nearest-segment candidate whose squared distance float32 cannot
    tell from the minimum (on the outside of a vertex the nearest point moves fast along the
    path for a tiny change of distance), and s, d perturbed as in `ego_band`."""
    P = obj.P
    lo_sum = hi_sum = 0.0
    for m in obj.modes:
        if m["length"] <= 0.0 or m["p"] <= 0.0:
            continue
        pts = np.asarray(m["path"], dtype=np.float64)
        cands = []
        w0 = (x - pts[0, 0]) ** 2 + (y - pts[0, 1]) ** 2
        s0 = 0.0
        for j in range(len(pts) - 1):
            a = pts[j]
            e = pts[j + 1] - a
            l2 = float(e @ e)
            t_raw = ((x - a[0]) * e[0] + (y - a[1]) * e[1]) / l2
            t = min(max(t_raw, 0.0), 1.0)
            d2 = (x - a[0] - t * e[0]) ** 2 + (y - a[1] - t * e[1]) ** 2
            cands.append((d2, s0 + t * math.sqrt(l2)))
            s0 += math.sqrt(l2)
        dmin = min(c[0] for c in cands + [(w0, 0.0)])
        scale = max(abs(x), abs(y), float(np.abs(pts).max()), 1.0)
        ds = ulps * ulp32(scale)
        vals = []
        for d2, s in cands:
            if d2 > dmin * (1.0 + tie) + ds * ds:
                continue
            for ss in (max(s - ds, 0.0), s, min(s + ds, s0)):
                d = math.sqrt(d2)
                for dd in (max(d - ds, 0.0), d, d + ds):
                    sg = (P["b"] + P["k"] * m["kbar"]) * ss + P["c"]
                    vals.append(m["p"] * P["q"] * (ss - s0) ** 2 * math.exp(-dd * dd / (2 * sg * sg)))
        lo, hi = _band(vals) if vals else (0.0, 0.0)
        lo_sum += lo
        hi_sum += hi
    occ = float(obj.occupancy(np.array([x]), np.array([y]))[0])
    return (obj.mass * max(lo_sum, occ), obj.mass * max(hi_sum, occ))
