//! PASS/FAIL lines and their count.

/// Counts checks and prints one line per check.
#[derive(Default)]
pub struct Tally {
    /// Checks passed.
    pub passed: u32,
    /// Checks failed.
    pub failed: u32,
}

impl Tally {
    /// Records and prints one check.
    pub fn check(&mut self, ok: bool, scenario: &str, what: &str, detail: String) {
        if ok {
            self.passed += 1;
        } else {
            self.failed += 1;
        }
        let tag = if ok { "[PASS]" } else { "[FAIL]" };
        println!("{tag} {scenario}: {what}: {detail}");
    }
}
