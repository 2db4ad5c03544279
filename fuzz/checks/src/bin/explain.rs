//! `explain FILE...`: prints the FMI calls a `call_sequence` input decodes to,
//! each with the time it took, for reading a crash artefact before turning it
//! into a regression, and for finding slow calls.

use std::io::Write;
use std::time::Instant;

fn main() {
    for path in std::env::args().skip(1) {
        let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        println!("{path}:");
        let mut run = fuzz_checks::call_sequence::Run::new();
        for (k, op) in fuzz_checks::call_sequence::decode(&data).iter().enumerate() {
            // The call first, so that the one that fails is the last line.
            print!("  {k:2} {op:?}");
            let _ = std::io::stdout().flush();
            let t = Instant::now();
            run.apply(op);
            println!("  ({:.3} ms)", t.elapsed().as_secs_f64() * 1e3);
        }
    }
}
