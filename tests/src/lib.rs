//! Shared harness for the acceptance suites.
#![forbid(unsafe_code)]
