//! The command line's output: a reader that stops early ends the run quietly.

use std::io::Read;
use std::process::{Command, Stdio};

#[test]
fn a_reader_that_stops_early_gets_no_panic() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_posereg"))
        .args(["simulate", "tau=60"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the CLI starts");
    drop(child.stdout.take()); // closed before the run ends: its write meets a broken pipe
    let mut said = String::new();
    child.stderr.take().expect("stderr is piped").read_to_string(&mut said).expect("stderr reads");
    let status = child.wait().expect("the CLI ends");
    assert!(status.success() && said.is_empty(), "{status}: {said}");
}
