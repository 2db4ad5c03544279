//! A reader that leaves early (`railsim optimise … | head`) ends railsim the
//! way it ends `cat` or `grep`: killed by SIGPIPE at the next write (or done
//! with status 0), never with a panic message on stderr.
#![cfg(unix)]

mod common;

use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};

#[test]
fn a_closed_stdout_ends_railsim_quietly() {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    // Gone before the first line: every write to stdout meets EPIPE.
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_railsim")).arg("info").arg(common::fmu()).stdout(writer).stderr(Stdio::piped()).output().expect("railsim runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked") && !stderr.contains("Broken pipe"), "railsim reported the closed pipe: {stderr}");
    assert!(out.status.signal() == Some(libc::SIGPIPE) || out.status.code() == Some(0), "railsim ended with {:?}, not SIGPIPE or 0: {stderr}", out.status);
}
