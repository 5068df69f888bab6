//! False alarms: none of these may produce a `warning`; cautions are reported.
use edrf_tests::ecu::Kind;
use edrf_tests::suites;

#[test]
fn no_warning_on_any_false_alarm_scenario() {
    let rows = suites::false_alarms(Kind::Edrf);
    suites::print(&rows);
    assert!(rows.len() >= 20);
    let failed: Vec<_> = rows.iter().filter(|r| !r.pass).map(|r| &r.name).collect();
    assert!(failed.is_empty(), "warnings on: {failed:?}");
}
