#!/usr/bin/env bash
# Instructions per Engine::step on the bench's highway scenes, counted by callgrind (x86-64,
# release build with line tables): repeatable to the instruction, unlike wall time on a shared
# machine. Per-step cost = (Ir(K2 steps) - Ir(K1 steps)) / (K2 - K1), which cancels start-up
# and JSON output. Prints one line per object count and the least-squares slope per object.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
command -v valgrind >/dev/null || { echo "valgrind not installed"; exit 1; }
cd "$root"
target="${CALLGRIND_TARGET_DIR:-$root/target/callgrind}"
CARGO_PROFILE_RELEASE_DEBUG=line-tables-only cargo build -q --release -p edrf-core --example reference_io --target-dir "$target"
bin="$target/release/examples/reference_io"
k1=6
k2=16
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ir() {
    echo "{\"objects\": $1, \"seed\": 7, \"steps\": $2}" |
        valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$bin" frame 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
rows=""
for n in ${OBJECTS:-1 8 16 32 64}; do
    a=$(ir "$n" "$k1")
    b=$(ir "$n" "$k2")
    per=$(( (b - a) / (k2 - k1) ))
    echo "objects $n: $per instructions per step"
    rows="$rows $n:$per"
done
python3 - "$rows" <<'PY'
import sys
pts = [tuple(map(int, r.split(":"))) for r in sys.argv[1].split()]
n = len(pts)
mx = sum(p[0] for p in pts) / n
my = sum(p[1] for p in pts) / n
sxx = sum((p[0] - mx) ** 2 for p in pts)
slope = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx else 0.0
icpt = my - slope * mx
ss_res = sum((p[1] - (icpt + slope * p[0])) ** 2 for p in pts)
ss_tot = sum((p[1] - my) ** 2 for p in pts)
r2 = 1 - ss_res / ss_tot if ss_tot else 1.0
print(f"fit: {icpt:.0f} + {slope:.0f} per object instructions per step (R^2 = {r2:.4f})")
PY
