//! Euro NCAP CCRm (must be green) and CCRb (impact speeds reported), with the robot driver.
use edrf_tests::ecu::Kind;
use edrf_tests::suites;

#[test]
fn ccrm_green_and_ccrb_warned() {
    let rows = suites::ccrm_ccrb(Kind::Edrf);
    suites::print(&rows);
    assert_eq!(rows.len(), 11);
    let failed: Vec<_> = rows
        .iter()
        .filter(|r| !r.pass)
        .map(|r| (&r.name, r.impact_kmh, &r.note))
        .collect();
    assert!(
        failed.is_empty(),
        "CCRm not green or CCRb without FCW: {failed:?}"
    );
}
