//! How the command fails: every failure carries its exit code and a one-line message that
//! names the file, interface or field at fault.

use std::fmt;

/// Exit code for bad usage or bad input (clap uses the same for usage errors).
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code for failures that are not the input's fault (an output file that cannot be
/// written, a socket error after start-up).
pub const EXIT_FAILURE: i32 = 1;

/// A failure of the command.
#[derive(Debug)]
pub struct Failure {
    /// The process exit code.
    pub code: i32,
    /// One line, naming what is at fault.
    pub message: String,
}

impl Failure {
    /// Bad input or usage: exit code 2.
    pub fn bad_input(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_BAD_INPUT,
            message: message.into(),
        }
    }
    /// Any other failure: exit code 1.
    pub fn failed(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_FAILURE,
            message: message.into(),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Failure {}

impl From<crate::config::ConfigError> for Failure {
    fn from(e: crate::config::ConfigError) -> Self {
        Failure::bad_input(format!("vehicle configuration: {e}"))
    }
}
