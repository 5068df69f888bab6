//! NHTSA NCAP FCW confirmation: LVS, LVM, LVD, 7 trials each with noise and tolerances drawn.
use edrf_tests::ecu::Kind;
use edrf_tests::suites;

#[test]
fn nhtsa_lvs_lvm_lvd_warn_in_time_in_seven_of_seven() {
    let rows = suites::nhtsa(Kind::Edrf);
    suites::print(&rows);
    assert_eq!(rows.len(), 21);
    let failed: Vec<_> = rows.iter().filter(|r| !r.pass).map(|r| &r.name).collect();
    assert!(failed.is_empty(), "late or missing FCW warning: {failed:?}");
}
