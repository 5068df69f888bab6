#!/usr/bin/env bash
# The NumPy reference check: builds the core's `reference_io` example, installs NumPy if it is
# missing, and compares the core with tests/reference/reference.py on seeded random scenes.
# Exit status 0 only when every comparison passed; the last line is a one-line summary.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"

if ! python3 -c 'import numpy' 2>/dev/null; then
    # Debian marks its system Python externally managed; the flag is only needed there.
    python3 -m pip install -q numpy || python3 -m pip install -q --break-system-packages numpy
fi

cd "$root"
cargo build -q --release -p edrf-core --example reference_io
bin="${CARGO_TARGET_DIR:-$root/target}/release/examples/reference_io"
cd "$here"
# The oracle must be able to fail: a 1 % change of one reference parameter has to be caught.
for m in c=0.505 k=1.01 c_ego=0.505 beta=6.7 occ_edge=0.505; do
    python3 compare.py "$bin" --mutate "$m"
done
python3 compare.py "$bin" "$@"
