//! Prints the RAM of the core's full-capacity state, so the 128 KiB budget can be checked
//! without a target: `cargo run -p edrf-core --example state_size`.

use core::mem::size_of;
use edrf_core::capacity::{MAX_MODES, MAX_OBJECTS, MAX_PATH_POINTS};
use edrf_core::field::{EgoField, ModeField, ObjectField};
use edrf_core::risk::{EgoRisk, RiskMatrix};
use edrf_core::{Engine, Modes, Outputs, Snapshot};

fn main() {
    let rows = [
        ("Engine (whole warning engine)", size_of::<Engine>()),
        (
            "EgoRisk (ego field + per-cell bound cache)",
            size_of::<EgoRisk>(),
        ),
        ("EgoField", size_of::<EgoField>()),
        (
            "ObjectField (one object, transient per step)",
            size_of::<ObjectField>(),
        ),
        ("ModeField", size_of::<ModeField>()),
        ("Modes (one object's predicted modes)", size_of::<Modes>()),
        ("Snapshot (64 objects)", size_of::<Snapshot>()),
        ("Outputs", size_of::<Outputs>()),
        (
            "RiskMatrix<64> (traffic monitoring, optional)",
            size_of::<RiskMatrix<MAX_OBJECTS>>(),
        ),
    ];
    println!("capacities: {MAX_OBJECTS} objects, {MAX_MODES} modes, {MAX_PATH_POINTS} path points");
    for (name, bytes) in rows {
        println!(
            "{name:<50} {bytes:>8} B  {:>7.1} KiB",
            bytes as f64 / 1024.0
        );
    }
    let all_fields = MAX_OBJECTS * size_of::<ObjectField>();
    println!(
        "{:<50} {:>8} B  {:>7.1} KiB",
        "64 ObjectFields held at once (matrix input)",
        all_fields,
        all_fields as f64 / 1024.0
    );
}
