//! The library behind the `edrf` command, shared with the acceptance suites.
//!
//! - [`pipeline`]: the ECU's chain (assembler → engine → warning and status frames);
//! - [`replay`], [`live`]: the chain fed from candump logs or a SocketCAN bus;
//! - [`render`]: pictures of the fields;
//! - [`candump`]: the `candump -l` log format;
//! - [`config`]: the vehicle configuration file;
//! - [`report`]: level-change events and summaries, as JSONL or tables;
//! - [`scenario`]: the scenario generator;
//! - [`cli`], [`app`]: the command line.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod app;
pub mod candump;
pub mod cli;
pub mod config;
pub mod error;
pub mod live;
pub mod pipeline;
pub mod render;
pub mod replay;
pub mod report;
pub mod scenario;
