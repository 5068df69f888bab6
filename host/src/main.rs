//! The `edrf` command.
fn main() {
    std::process::exit(edrf_host_main());
}

fn edrf_host_main() -> i32 {
    0
}
