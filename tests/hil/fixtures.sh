# Sourced by tests/hil/run.sh and tests/firmware/run.sh.
#
# fixture_log ROOT EDRF NAME OUT_DIR: puts the candump log of fixture NAME at OUT_DIR/NAME.log
# and prints that path. A committed log (fixtures/NAME.log or fixtures/scenarios/NAME.log) is
# used as it is; otherwise the log is generated from fixtures/scenarios/NAME.toml with
# `edrf scenario` (seeded, so the same on every run). No log and no scenario is an error.
fixture_log() {
    local root=$1 edrf=$2 name=$3 out=$4
    mkdir -p "$out"
    local dst="$out/$(basename "$name").log"
    local cand
    for cand in "$root/fixtures/$name.log" "$root/fixtures/scenarios/$name.log"; do
        if [[ -f "$cand" ]]; then
            cp "$cand" "$dst"
            echo "$dst"
            return 0
        fi
    done
    if [[ -f "$root/fixtures/scenarios/$name.toml" ]]; then
        "$edrf" scenario "$root/fixtures/scenarios/$name.toml" -o "$dst" >&2 || return 1
        echo "$dst"
        return 0
    fi
    echo "fixture $name: no fixtures/$name.log, fixtures/scenarios/$name.log or fixtures/scenarios/$name.toml" >&2
    return 1
}
