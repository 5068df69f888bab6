//! The real drive (comma2k19 re-encoded as ARS408): every cycle processed, no warning.
use edrf_tests::ecu::Kind;
use edrf_tests::realdrive::replay;
use std::path::Path;

#[test]
fn real_drive_every_cycle_processed_and_silent() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fixtures/realdata/comma2k19_rav4_ex1_seg40.log");
    let r = replay(&path, Kind::Edrf).unwrap();
    println!("{r:?}");
    assert!(r.cycles_on_bus > 1000, "{r:?}");
    assert_eq!(r.complete, r.cycles_on_bus, "cycles lost: {r:?}");
    assert_eq!(r.dropped, 0);
    assert_eq!(r.warnings, 0, "{r:?}");
}
