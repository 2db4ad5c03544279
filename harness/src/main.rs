//! `railsim`: parse the command line, run the command, map the result to an
//! exit code (0 ok, 1 run failure, 2 bad input).

use std::process::ExitCode;

use clap::Parser;

/// FMU and importer messages on stderr, with the instance name and the level.
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        // Warnings only, and only while the run prints them live: an FMU's errors come back
        // in the failing call's error, printed once.
        metadata.level() == log::Level::Warn && railsim::cli::live_warnings()
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("railsim: [{}] {}: {}", record.target(), record.level().as_str().to_lowercase(), record.args());
        }
    }
    fn flush(&self) {}
}

/// A reader that went away (`railsim optimise … | head`) ends the process as
/// it ends `cat` or `grep`: killed by SIGPIPE at the next write, quietly.
/// Rust ignores SIGPIPE, so without this every `println!` after the reader
/// left panicked with "failed printing to stdout: Broken pipe".
#[cfg(unix)]
fn die_quietly_on_a_closed_pipe() {
    // SAFETY: restoring a signal's default disposition at the start of main,
    // before any thread exists; no handler runs Rust code.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn die_quietly_on_a_closed_pipe() {}

fn main() -> ExitCode {
    die_quietly_on_a_closed_pipe();
    railsim::fmi::log::install(Some(Box::new(StderrLog)), log::LevelFilter::Warn).ok();
    let cli = match railsim::cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match railsim::cli::execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("railsim: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
