//! `railsim bench --instructions`: instructions per step, counted by
//! callgrind, with where they go. Wall time on a shared machine varies twofold
//! from run to run; instruction counts repeat to a few in a million.
//!
//! The bench re-runs itself (`railsim bench --count-loop …`) under
//! `valgrind --tool=callgrind`, collecting only inside the measured loop, and
//! reads the inclusive cost of each cost centre from its output.

use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

use super::Failure;

/// The loop a child run measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Loop {
    /// The bare model-crate loop (`bare_steps`).
    Bare,
    /// The harness's communication loop through the FMU (`Plan::execute`).
    Harness,
}

impl Loop {
    /// The function callgrind collects in (and below).
    fn collected(self) -> &'static str {
        match self {
            Loop::Bare => "*bench::bare_steps*",
            Loop::Harness => "*Plan::execute*",
        }
    }
}

/// Inclusive instruction counts by function name, read from a callgrind
/// output file: each function's own cost plus the inclusive cost of its calls
/// (summed over the files its inlined code came from, which
/// `callgrind_annotate` would list apart).
struct Profile {
    inclusive: HashMap<String, u64>,
}

impl Profile {
    fn parse(text: &str) -> Profile {
        // Names are compressed: "(id) name" the first time, "(id)" after.
        let mut names: HashMap<String, String> = HashMap::new();
        let mut resolve = |spec: &str| -> String {
            let spec = spec.trim();
            match spec.strip_prefix('(').and_then(|r| r.split_once(')')) {
                Some((id, name)) if !name.trim().is_empty() => {
                    names.insert(id.to_string(), name.trim().to_string());
                    name.trim().to_string()
                }
                Some((id, _)) => names.get(id).cloned().unwrap_or_default(),
                None => spec.to_string(),
            }
        };
        let mut inclusive: HashMap<String, u64> = HashMap::new();
        let mut current = String::new();
        for line in text.lines() {
            if let Some(f) = line.strip_prefix("fn=") {
                current = resolve(f);
            } else if let Some(f) = line.strip_prefix("cfn=") {
                resolve(f);
            } else if line.starts_with(|c: char| c.is_ascii_digit() || matches!(c, '+' | '-' | '*')) {
                // "<position> <Ir>": the function's own cost, or after calls= the call's inclusive cost.
                let mut fields = line.split_whitespace();
                if let (Some(_), Some(cost)) = (fields.next(), fields.next().and_then(|c| c.parse::<u64>().ok())) {
                    *inclusive.entry(current.clone()).or_default() += cost;
                }
            }
        }
        Profile { inclusive }
    }

    /// Summed over every function whose name ends with `suffix` (the same
    /// function may be in the binary and in the FMU's library).
    fn cost(&self, suffix: &str) -> u64 {
        self.inclusive.iter().filter(|(name, _)| name.ends_with(suffix)).map(|(_, c)| c).sum()
    }
}

/// Runs the child under callgrind; the profile of its loop.
fn profile(which: Loop, fmu: &Path, steps: usize, dir: &Path) -> Result<Profile, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find railsim itself: {e}"))?;
    let out = dir.join(format!("callgrind.{which:?}"));
    let status = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg("--collect-atstart=no")
        .arg(format!("--toggle-collect={}", which.collected()))
        .arg(format!("--callgrind-out-file={}", out.display()))
        .arg(&exe)
        .args(["bench", "--count-loop", if which == Loop::Bare { "bare" } else { "harness" }, "--steps", &steps.to_string(), "--fmu"])
        .arg(fmu)
        .output()
        .map_err(|e| format!("cannot run valgrind (is it installed?): {e}"))?;
    if !status.status.success() {
        let err = String::from_utf8_lossy(&status.stderr);
        return Err(format!("valgrind failed: {}", err.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("no message")));
    }
    let text = std::fs::read_to_string(&out).map_err(|e| format!("cannot read {}: {e}", out.display()))?;
    Ok(Profile::parse(&text))
}

/// The model's own cost centres, inclusive.
struct ModelCost {
    update: u64,
    rms: u64,
    /// `Simulator::step` beyond its two kernels: checks, the discretisation cache.
    step_rest: u64,
    outputs: u64,
}

impl ModelCost {
    fn of(p: &Profile) -> ModelCost {
        let update = p.cost("stepping::propagate");
        let rms = p.cost("stepping::gram_integral");
        // The discretisation is made once, at the first step: not a cost per step.
        let step = p.cost("Simulator::step").saturating_sub(p.cost("Discretisation::new"));
        // The bare loop computes the outputs' struct, the FMU writes their array in place.
        let outputs = p.cost("Vehicle>::outputs") + p.cost("Vehicle>::outputs_into");
        ModelCost { update, rms, step_rest: step.saturating_sub(update + rms), outputs }
    }
    fn total(&self) -> u64 {
        self.update + self.rms + self.step_rest + self.outputs
    }
}

/// Prints the counts of both loops over `steps` steps.
pub fn report(fmu: &Path, steps: usize) -> Result<(), Failure> {
    let dir = tempfile::tempdir().map_err(|e| Failure::run(e.to_string()))?;
    let per = |c: u64| c as f64 / steps as f64;
    let bare = profile(Loop::Bare, fmu, steps, dir.path()).map_err(Failure::run)?;
    let harness = profile(Loop::Harness, fmu, steps, dir.path()).map_err(Failure::run)?;

    let b_total = bare.cost("bench::bare_steps").saturating_sub(bare.cost("Discretisation::new"));
    let b = ModelCost::of(&bare);
    println!("  instructions per step (callgrind, {steps} steps; the same job as above):");
    println!("  (b) bare loop: {:>8.0}", per(b_total));
    println!(
        "        exact step {:.0} (update {:.0}, RMS quadratic form {:.0}, checks and cache {:.0}), outputs {:.0}, inputs and recording {:.0}",
        per(b.update + b.rms + b.step_rest),
        per(b.update),
        per(b.rms),
        per(b.step_rest),
        per(b.outputs),
        per(b_total.saturating_sub(b.total()))
    );

    let once = harness.cost("Discretisation::new");
    let h_total = harness.cost("Plan::execute").saturating_sub(once);
    let h = ModelCost::of(&harness);
    let fmi: u64 = ["fmi2DoStep", "fmi2GetReal", "fmi2SetReal", "fmi2SetRealInputDerivatives"].iter().map(|f| harness.cost(f)).sum::<u64>().saturating_sub(once);
    let slave: u64 = ["Slave>::set_inputs", "Slave>::set_input_derivatives", "Slave>::do_step", "Slave>::get_outputs"].iter().map(|f| harness.cost(f)).sum::<u64>().saturating_sub(once);
    let inputs = harness.cost("Signal>::value");
    let recording = harness.cost("Recording::push");
    let fmu_calls = (harness.cost("fmi2DoStep") + harness.cost("fmi2GetReal")).saturating_sub(once);
    println!("  (a) harness loop through the FMU: {:>8.0}   (a)/(b) = {:.2}   (goal <= 1.3)", per(h_total), h_total as f64 / b_total as f64);
    println!(
        "        model {:.0} (update {:.0}, RMS {:.0}, checks and cache {:.0}, outputs {:.0}), FMI shell {:.0}, importer {:.0}, track inputs {:.0}, recording {:.0}, loop {:.0}",
        per(h.total()),
        per(h.update),
        per(h.rms),
        per(h.step_rest),
        per(h.outputs),
        per(fmi.saturating_sub(h.total())),
        per(slave.saturating_sub(fmi)),
        per(inputs),
        per(recording),
        per(h_total.saturating_sub(slave + inputs + recording))
    );
    println!(
        "      the FMU's fmi2DoStep + fmi2GetReal: {:.0} ({:.2}x the bare step with outputs); fmi2SetReal + fmi2SetRealInputDerivatives: {:.0}",
        per(fmu_calls),
        fmu_calls as f64 / (b.total()).max(1) as f64,
        per(harness.cost("fmi2SetReal") + harness.cost("fmi2SetRealInputDerivatives"))
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::Profile;

    /// A callgrind file as valgrind 3.19 writes it: compressed names, a
    /// function split over two files (inlined code), calls with their inclusive cost.
    const FILE: &str = "events: Ir
fl=(1) a.rs
fn=(1) outer
5 10
cfn=(2) inner
calls=3 7
6 300
fi=(2) b.rs
8 4
fe=(1)
+1 1
fn=(2)
7 100
cfn=(3) leaf
calls=1 9
7 200
fn=(3)
9 200
";

    #[test]
    fn inclusive_costs_add_own_costs_and_calls_over_inlined_files() {
        let p = Profile::parse(FILE);
        assert_eq!(p.cost("outer"), 10 + 300 + 4 + 1);
        assert_eq!(p.cost("inner"), 100 + 200);
        assert_eq!(p.cost("leaf"), 200);
        assert_eq!(p.cost("er"), p.cost("outer") + p.cost("inner"), "suffixes match every name ending so");
    }
}
