//! The library behind the `edrf` command, shared with the acceptance suites.
#![forbid(unsafe_code)]
