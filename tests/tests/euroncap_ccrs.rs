//! Euro NCAP CCRs FCW with the robot driver: every point green (impact below 5 km/h).
use edrf_tests::ecu::Kind;
use edrf_tests::suites;

#[test]
fn ccrs_55_to_80_at_five_overlaps_all_green() {
    let rows = suites::ccrs(Kind::Edrf);
    suites::print(&rows);
    assert_eq!(rows.len(), 30);
    let failed: Vec<_> = rows
        .iter()
        .filter(|r| !r.pass)
        .map(|r| (&r.name, r.impact_kmh))
        .collect();
    assert!(failed.is_empty(), "not green: {failed:?}");
}
