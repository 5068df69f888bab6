"""Side by side: the core's full Engine::step against the NumPy reference, per frame, on the
same highway scenes (core/benches/scene/mod.rs) and the same modes, in one run.

For each object count the core binary runs Engine::step repeatedly (median time) and reports
the modes it predicted and the F it found; the reference then recomputes F for every object
from those modes by brute force, first on the 0.05 m oracle grid and then on the coarsest grid
that still reproduces the oracle's F within 1 % for every object of the frame ("equal
accuracy"). Both ratios are printed; the accuracy of the core against the oracle is checked.

Usage: python3 ratio.py CORE_BINARY [--objects 1 8 32] [--seed 7]
The binary is `cargo build --release -p edrf-core --example reference_io`.
"""

import argparse
import json
import subprocess
import sys
import time

import reference as ref

F_TOL = 0.01
COARSER = [0.1, 0.2, 0.4, 0.8, 1.6]


def core_frame(binary, n, seed, min_time_ms):
    req = json.dumps({"objects": n, "seed": seed, "min_time_ms": min_time_ms}) + "\n"
    res = subprocess.run([binary, "frame"], input=req, capture_output=True, text=True, check=True)
    rep = json.loads(res.stdout)
    if "error" in rep:
        raise SystemExit(f"core rejected the frame: {rep['error']}")
    return rep


def reference_frame(frame, step):
    """F of every object of the frame on one grid, and the time it took."""
    t0 = time.perf_counter()
    ego = ref.EgoModel(frame["ego"])
    fs = []
    for o in frame["objects"]:
        if not o["has_field"]:
            fs.append(None)
            continue
        obj = ref.ObjectModel(o, frame["ego"]["speed"])
        f, at, _ = ref.f_bruteforce(ego, obj, step)
        fs.append((f, at, obj))
    return fs, time.perf_counter() - t0, ego


def within(a, b):
    floor = ref.PAPER["negligible_ir"]
    if a <= floor and b <= floor:
        return True
    return abs(a - b) <= F_TOL * max(b, floor)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--objects", type=int, nargs="+", default=[1, 8, 32])
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--min-time-ms", type=float, default=500.0)
    args = ap.parse_args()
    ok = True
    print(f"{'objects':>7} {'core step':>11} {'ref 0.05 m':>11} {'ratio':>9} {'ref coarse':>11} "
          f"{'grid':>5} {'ratio':>9} {'core vs oracle (max dev)':>25}")
    for n in args.objects:
        frame = core_frame(args.binary, n, args.seed, args.min_time_ms)
        core_t = frame["step_median_s"]
        oracle, t_oracle, ego = reference_frame(frame, 0.05)
        worst = 0.0
        for o, r in zip(frame["objects"], oracle):
            if r is None:
                continue
            f_grid, at, obj = r
            core = o["f"]
            # As in compare.py: above the grid maximum, the polished brute force is the target.
            target = f_grid if core <= f_grid else max(f_grid, ref.f_refined(ego, obj, at))
            if not within(core, target):
                ok = False
                print(f"  FAIL object {o['id']}: core F {core:.6g} at {o['f_at']}, reference {target:.6g} at {at}")
            if target > ref.PAPER["negligible_ir"]:
                worst = max(worst, abs(core - target) / target)
        # The coarsest grid whose F is still within 1 % of the oracle's, object by object.
        coarse_step, t_coarse = 0.05, t_oracle
        for step in COARSER:
            fs, t, _ = reference_frame(frame, step)
            if all(a is None or within(a[0], b[0]) for a, b in zip(fs, oracle)):
                coarse_step, t_coarse = step, t
            else:
                break
        print(f"{n:>7} {core_t * 1e6:>9.1f}µs {t_oracle:>10.3f}s {t_oracle / core_t:>8.0f}× "
              f"{t_coarse:>10.3f}s {coarse_step:>5.2f} {t_coarse / core_t:>8.0f}× {worst:>24.4%}")
        sys.stdout.flush()
    print(f"ratio {'PASS' if ok else 'FAIL'}: core F within 1 % of the reference on every object")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
