//! Shared helpers of the end-to-end tests: run the real `tplan` binary and
//! locate files of the repository.
#![allow(dead_code)] // each test binary uses a different subset

use std::process::{Command, Output};

/// Runs `tplan` with `args`, colours off.
pub fn tplan(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tplan"))
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .expect("the tplan binary runs")
}

/// Bytes as text, lossily.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A path inside the repository, as a string argument.
pub fn repo(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}
