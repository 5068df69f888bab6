"""The cost floor: how few field-product evaluations per (ego, object) pair find F within 1 %.

A search that already knows where to look still has to (1) find the basin of the maximum and
(2) locate the peak closely enough. This script measures the cheapest such search we could
write, knowing nothing but the fields: evaluate IR at every path point of every mode and at the
footprint centre (the basin candidates), then a compass search from the best one in the frame
of the ego path (the Laplace cusp lies along the path, so one axis follows it), halving the step
from 1 m, and stops as soon as it is within 1 % of the brute-force oracle. The count is then a
floor for any method that must work without the oracle's answer, which it cannot stop on.

Usage: python3 floor.py [--pairs N] [--seed N]
"""

import argparse
import math

import numpy as np

import reference as ref
import scenes


def ir_at(ego, obj, x, y):
    X, Y = np.array([x]), np.array([y])
    return float(ego.edrf(X, Y)[0] * obj.edrf(X, Y)[0])


def ego_axis(ego, x, y):
    if ego.kappa == 0.0:
        return (1.0, 0.0)
    s, _ = ego.frenet(np.array([x]), np.array([y]))
    th = ego.kappa * float(s[0])
    return (math.cos(th), math.sin(th))


def cheapest_search(ego, obj, target):
    """Evaluations until IR >= 0.99·target (or the search gives up)."""
    evals = 0
    cands = [obj.centre] + [tuple(p) for m in obj.modes for p in m["path"]]
    best, bp = -1.0, None
    for c in cands:
        x, y = min(max(c[0], -20.0), 120.0), min(max(c[1], -16.0), 16.0)
        v = ir_at(ego, obj, x, y)
        evals += 1
        if v > best:
            best, bp = v, (x, y)
    step = 1.0
    while best < 0.99 * target and step > 1e-3:
        t = ego_axis(ego, *bp)
        n = (-t[1], t[0])
        moved = False
        for d in (t, (-t[0], -t[1]), n, (-n[0], -n[1])):
            q = (bp[0] + d[0] * step, bp[1] + d[1] * step)
            v = ir_at(ego, obj, *q)
            evals += 1
            if v > best:
                best, bp, moved = v, q, True
                break
        if not moved:
            step *= 0.5
    return evals, len(cands), best >= 0.99 * target


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=16)
    ap.add_argument("--seed", type=int, default=11)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    counts, seeds, missed = [], [], 0
    while len(counts) + missed < args.pairs:
        sc = scenes.random_scene(rng, 1)
        ego = ref.EgoModel(sc["ego"])
        obj = ref.ObjectModel(sc["objects"][0], sc["ego"]["speed"])
        f, at, _ = ref.f_bruteforce(ego, obj, 0.05)
        if f <= ref.PAPER["negligible_ir"]:
            continue
        target = max(f, ref.f_refined(ego, obj, at))
        n, ns, ok = cheapest_search(ego, obj, target)
        if ok:
            counts.append(n)
            seeds.append(ns)
        else:
            missed += 1
    print(f"pairs {len(counts) + missed}: evaluations to reach F within 1 %: median {int(np.median(counts))}, "
          f"max {max(counts)} (of which basin candidates median {int(np.median(seeds))}); "
          f"{missed} pairs where this cheapest search ended in a lower local maximum")


if __name__ == "__main__":
    main()
