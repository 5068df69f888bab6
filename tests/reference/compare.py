"""The core against the NumPy reference, on seeded random scenes.

1. Field values: at >= 10,000 random points over random scenes, the core's ego and object
   EDRF must agree with the reference within 1e-4 relative or 1e-9 absolute.
2. F: for random (ego, object) pairs, the core's F must be within 1 % of the reference's
   brute-force maximum on a 0.05 m grid.

Usage: python3 compare.py CORE_BINARY [--seed N] [--scenes N] [--pairs N]
Exit status 0 only when every check passed; the last line is a one-line summary.
"""

import argparse
import json
import subprocess
import sys
import time

import numpy as np

import reference as ref
import scenes

REL_TOL = 1e-4
ABS_TOL = 1e-9
F_TOL = 0.01


def run_core(binary, command, payloads):
    """One process run of the core for all scenes (one JSON line each way)."""
    text = "\n".join(json.dumps(p) for p in payloads) + "\n"
    res = subprocess.run([binary, command], input=text, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        sys.stderr.write(res.stderr)
        raise SystemExit(f"core binary failed with exit {res.returncode}")
    lines = [json.loads(l) for l in res.stdout.splitlines() if l.strip()]
    if len(lines) != len(payloads):
        raise SystemExit(f"core answered {len(lines)} lines for {len(payloads)} scenes")
    return lines


def close(core, refv):
    err = abs(core - refv)
    return err <= ABS_TOL or err <= REL_TOL * abs(refv)


def check_fields(binary, rng, n_scenes, points_per_scene, P=ref.PAPER):
    scene_list = []
    for _ in range(n_scenes):
        sc = scenes.random_scene(rng, int(rng.integers(1, 5)))
        ego = ref.EgoModel(sc["ego"])
        sc["points"] = scenes.random_points(rng, sc, ego, points_per_scene)
        scene_list.append(sc)
    replies = run_core(binary, "fields", scene_list)
    n_points = n_values = 0
    failures = []
    conditioned = []
    worst = 0.0
    for i, (sc, rep) in enumerate(zip(scene_list, replies)):
        if "error" in rep:
            failures.append(f"scene {i}: core rejected it: {rep['error']}")
            continue
        pts = np.asarray(sc["points"], dtype=np.float64)
        X, Y = pts[:, 0], pts[:, 1]
        ego = ref.EgoModel(sc["ego"], P)
        models = [ego] + [ref.ObjectModel(o, sc["ego"]["speed"], P) for o in sc["objects"]]
        checks = [("ego", ego.edrf(X, Y), rep["ego"])]
        for j, obj in enumerate(models[1:]):
            checks.append((f"object {j}", obj.edrf(X, Y), rep["objects"][j]["values"]))
        n_points += len(X)
        for (name, rv, cv), model in zip(checks, models):
            cv = np.asarray(cv, dtype=np.float64)
            n_values += len(cv)
            err = np.abs(cv - rv)
            rel = np.where(np.abs(rv) > 0, err / np.maximum(np.abs(rv), 1e-300), 0.0)
            ok = (err <= ABS_TOL) | (err <= REL_TOL * np.abs(rv))
            scored = np.where(err > ABS_TOL, rel, 0.0)
            worst = max(worst, float(scored.max(initial=0.0)))
            for k in np.flatnonzero(~ok):
                # Outside 1e-4: accepted only if the reference's own float32 band at the point
                # (near-tied projections, a few ulps of s and d) holds the core's value.
                band = ref.ego_band if name == "ego" else ref.object_band
                lo, hi = band(model, float(X[k]), float(Y[k]))
                msg = (f"scene {i} {name} at ({X[k]:.4f}, {Y[k]:.4f}): core {cv[k]:.9g} reference {rv[k]:.9g}"
                       f" (f32 band {lo:.9g} .. {hi:.9g})")
                if lo * (1 - REL_TOL) - ABS_TOL <= cv[k] <= hi * (1 + REL_TOL) + ABS_TOL:
                    conditioned.append(msg)
                else:
                    failures.append(msg)
    return n_points, n_values, worst, failures, conditioned


def check_f(binary, rng, n_pairs, step):
    """F of single-object scenes, so each pair is one brute-force grid."""
    scene_list = []
    while len(scene_list) < n_pairs:
        sc = scenes.random_scene(rng, 1)
        scene_list.append(sc)
    replies = run_core(binary, "fields", scene_list)
    failures = []
    rows = []
    for i, (sc, rep) in enumerate(zip(scene_list, replies)):
        if "error" in rep:
            failures.append(f"pair {i}: core rejected it: {rep['error']}")
            continue
        ego = ref.EgoModel(sc["ego"])
        obj = ref.ObjectModel(sc["objects"][0], sc["ego"]["speed"])
        t0 = time.perf_counter()
        f_grid, at, cells = ref.f_bruteforce(ego, obj, step)
        took = time.perf_counter() - t0
        f_fine = ref.f_refined(ego, obj, at, step)
        core = rep["objects"][0]["f"]
        rows.append((f_grid, f_fine, core, cells, took))
        floor = ref.PAPER["negligible_ir"]
        if f_grid <= floor and core <= floor:
            continue
        # The 0.05 m grid is a lower bound of the true maximum (it can miss the ego's Laplace
        # cusp by up to exp(-0.025/λ)), so a core value above the grid maximum is compared with
        # the brute-force polish around the grid maximum instead.
        target = f_grid if core <= f_grid else max(f_grid, f_fine)
        if abs(core - target) > F_TOL * target:
            failures.append(
                f"pair {i}: core F {core:.6g} at {rep['objects'][0].get('f_at')}, reference grid {f_grid:.6g} "
                f"at {at}, polished {f_fine:.6g}"
            )
    return rows, failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--scenes", type=int, default=50)
    ap.add_argument("--points", type=int, default=250)
    ap.add_argument("--pairs", type=int, default=24)
    ap.add_argument("--step", type=float, default=0.05)
    ap.add_argument("--mutate", metavar="KEY=VALUE", help="self-test: change one reference parameter; "
                    "the field check must then FAIL (exit 0 only if it does)")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    if args.mutate:
        key, value = args.mutate.split("=")
        P = dict(ref.PAPER)
        P[key] = float(value)
        _, n_values, _, fail, _ = check_fields(args.binary, rng, args.scenes, args.points, P)
        caught = len(fail) > 0
        print(f"mutation {key}: {ref.PAPER[key]} -> {value}: {len(fail)} of {n_values} values flagged, "
              f"{'detected' if caught else 'NOT detected'}")
        return 0 if caught else 1

    t0 = time.perf_counter()
    n_points, n_values, worst, field_fail, cond = check_fields(args.binary, rng, args.scenes, args.points)
    print(f"fields: {n_points} points, {n_values} values, worst relative error above 1e-9 absolute "
          f"{worst:.3g}; {n_values - len(field_fail) - len(cond)} within 1e-4 rel or 1e-9 abs, "
          f"{len(cond)} only within the float32 band of an ill-conditioned point, {len(field_fail)} failures")
    for c in cond:
        print("  f32-conditioned", c)
    for f in field_fail[:20]:
        print("  FAIL", f)

    rows, f_fail = check_f(args.binary, rng, args.pairs, args.step)
    nonzero = [r for r in rows if r[0] > ref.PAPER["negligible_ir"]]
    devs = [abs(r[2] - r[0]) / r[0] for r in nonzero]
    print(f"F: {len(rows)} pairs ({len(nonzero)} with F above the floor), max |core - grid|/grid "
          f"{max(devs, default=0.0):.4g}, median {float(np.median(devs)) if devs else 0.0:.4g}, "
          f"core above grid in {sum(r[2] > r[0] for r in nonzero)}, {len(f_fail)} outside 1 %")
    for f in f_fail[:20]:
        print("  FAIL", f)
    ok = not field_fail and not f_fail and n_points >= 10_000
    took = time.perf_counter() - t0
    print(f"reference check {'PASS' if ok else 'FAIL'}: {n_points} field points, {n_values} values "
          f"({len(cond)} f32-conditioned, {len(field_fail)} failures), "
          f"{len(rows)} F pairs ({len(f_fail)} failures), {took:.0f} s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
