//! # edrf-can
//!
//! `no_std` codec for the Continental ARS408-21 object list and the ego-motion inputs, the
//! cycle assembler that turns frames into [`edrf_core::Snapshot`]s, and the E2E-protected
//! warning and status frames the firmware sends.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
