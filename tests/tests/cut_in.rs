//! UN R157 cut-in space extended to 130 km/h: critical cut-ins warn no later than 0.3 m
//! inside the lane; non-critical ones never warn.
use edrf_tests::ecu::Kind;
use edrf_tests::suites;

#[test]
fn critical_cut_ins_warn_by_point_three_metres_inside_and_benign_ones_never() {
    let rows = suites::cut_in(Kind::Edrf, &suites::cut_in_points());
    suites::print(&rows);
    let critical = rows.iter().filter(|r| r.required.is_some()).count();
    let benign = rows.iter().filter(|r| r.note == "non-critical").count();
    println!(
        "{} rows: {critical} critical, {benign} non-critical",
        rows.len()
    );
    assert!(
        critical >= 15 && benign >= 15,
        "sweep too thin: {critical} / {benign}"
    );
    let leads: Vec<f64> = rows.iter().filter_map(|r| r.lead()).collect();
    if let Some(min) = leads.iter().copied().reduce(f64::min) {
        println!("critical cut-in warning earlier than 0.3 m inside by at least {min:.2} s");
    }
    let failed: Vec<_> = rows
        .iter()
        .filter(|r| !r.pass)
        .map(|r| (&r.name, &r.note))
        .collect();
    assert!(failed.is_empty(), "{failed:?}");
}
