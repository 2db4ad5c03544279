//! `railsim run` on the ordinary mistakes of issue 14: out-of-range
//! parameters, conflicts, messages in the user's words, implausible values.
//! Each case: the exit code, the message, and what is or is not written.

mod common;

use common::fmu;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn railsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_railsim")).args(args).output().expect("railsim runs")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("temp file");
    p
}

/// `railsim run FILES… --out OUT` on the FMU under test.
fn run(files: &[&Path], out: &Path) -> Output {
    let mut args = vec!["run".to_string()];
    args.extend(files.iter().map(|f| f.display().to_string()));
    args.extend(["--fmu".into(), fmu().display().to_string(), "--out".into(), out.display().to_string(), "--no-plots".into()]);
    railsim(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

fn stderr(r: &Output) -> String {
    String::from_utf8_lossy(&r.stderr).into_owned()
}

/// Exit 2, `needle` in stderr exactly once, no debug text, no panic, and `out` not created.
fn assert_refused(r: &Output, needle: &str, out: &Path) {
    let err = stderr(r);
    assert_eq!(r.status.code(), Some(2), "exit code 2 for bad input; stderr: {err}");
    assert_eq!(err.matches(needle).count(), 1, "the message ('{needle}') once: {err}");
    for debug in ["Number(", "Some(", "untagged", "panicked", "calculated calculatedParameter", "at ?"] {
        assert!(!err.contains(debug), "no Rust debug text ('{debug}'): {err}");
    }
    assert!(!out.exists(), "nothing written: {} exists", out.display());
}

/// Item 1: parameters outside the modelDescription's min/max are bad input,
/// caught before any instance exists; so is mw = 0 (the FMU declares its
/// smallest accepted mass, 1 kg) in the second of two scenarios, and then
/// not even the first leaves a file.
#[test]
fn out_of_range_parameters_exit_2_once_with_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("ksy.json", r#"{ "speed": 31, "parameters": { "ksy": -3e5 }, "stop": { "time": 0.01 } }"#, "at parameters.ksy: -300000 N/m is not allowed: the FMU allows 'ksy' from 0 to 1e30 N/m"),
        ("layout.json", r#"{ "speed": 31, "parameters": { "lateralLayout": 7 }, "stop": { "time": 0.01 } }"#, "at parameters.lateralLayout: 7 is not allowed: the FMU allows 'lateralLayout' from 1 to 6"),
        ("half.json", r#"{ "speed": 31, "parameters": { "lateralLayout": 2.5 }, "stop": { "time": 0.01 } }"#, "'lateralLayout' is an Integer: give a whole number from 1 to 6"),
        ("nu.json", r#"{ "speed": 31, "parameters": { "nu": 0.7 }, "stop": { "time": 0.01 } }"#, "at parameters.nu: 0.7 is not allowed: the FMU allows 'nu' from 0 to 0.5"),
        ("output.json", r#"{ "speed": 31, "outputs": ["carbody.ayy"], "stop": { "time": 0.01 } }"#, "at outputs[0]"),
    ];
    for (name, text, needle) in cases {
        let p = write(dir.path(), name, text);
        let out = dir.path().join(format!("out-{name}"));
        assert_refused(&run(&[&p], &out), needle, &out);
    }
    let good = write(dir.path(), "good.json", r#"{ "name": "good", "speed": 31, "stop": { "time": 0.01 } }"#);
    let refused = write(dir.path(), "mw.json", r#"{ "name": "mw", "speed": 31, "parameters": { "mw": 0 }, "stop": { "time": 0.01 } }"#);
    let out = dir.path().join("nested/out");
    let r = run(&[&good, &refused], &out);
    assert_refused(&r, "at parameters.mw: 0 kg is not allowed: the FMU allows 'mw' ≥ 1 kg", &out);
    assert!(stderr(&r).contains("at parameters.mw"), "names the parameter: {}", stderr(&r));
    assert!(!dir.path().join("nested").exists(), "the folders railsim created are gone again");
}

/// Item 3: conflicts refused (speed against parameters.V; two scenarios with
/// one output name), and a name with a dot keeps all of it in its file names.
#[test]
fn conflicts_are_refused_and_dotted_names_keep_their_files_apart() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "v.json", r#"{ "speed": 31, "parameters": { "V": 30 }, "stop": { "time": 0.01 } }"#);
    let out = dir.path().join("out-v");
    assert_refused(&run(&[&p], &out), "at parameters.V: 30 m/s conflicts with \"speed\": 31 m/s", &out);
    let same = write(dir.path(), "same.json", r#"{ "speed": 31, "parameters": { "V": 31 }, "stop": { "time": 0.01 } }"#);
    assert_eq!(run(&[&same], &dir.path().join("out-same")).status.code(), Some(0), "the same speed twice is no conflict");

    let a = write(dir.path(), "a.json", r#"{ "name": "twin", "speed": 31, "stop": { "time": 0.01 } }"#);
    let b = write(dir.path(), "b.json", r#"{ "name": "twin", "speed": 25, "stop": { "time": 0.01 } }"#);
    let out = dir.path().join("out-twins");
    let r = run(&[&a, &b], &out);
    assert_refused(&r, "both scenarios would write twin.csv", &out);
    assert!(stderr(&r).contains("a.json") && stderr(&r).contains("b.json"), "names both files: {}", stderr(&r));

    let x = write(dir.path(), "x.json", r#"{ "name": "curve_kx0.5e6", "speed": 31, "stop": { "time": 0.01 } }"#);
    let y = write(dir.path(), "y.json", r#"{ "name": "curve_kx0.6e6", "speed": 31, "stop": { "time": 0.01 } }"#);
    let out = dir.path().join("out-dots");
    let r = run(&[&x, &y], &out);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    for stem in ["curve_kx0.5e6", "curve_kx0.6e6"] {
        for ext in ["csv", "units.json", "summary.json"] {
            assert!(out.join(format!("{stem}.{ext}")).exists(), "{stem}.{ext} written under its full name");
        }
    }
    assert!(!out.join("curve_kx0.csv").exists(), "nothing cut at the dot");
}

/// Item 6: messages in the user's words, JSON syntax errors with line and
/// column, and "inf" accepted for a rigid series element.
#[test]
fn messages_are_in_the_users_words() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("bool.json", r#"{ "speed": 31, "parameters": { "delayRearInputs": 1 }, "stop": { "time": 0.01 } }"#, "'delayRearInputs' is a Boolean: give true or false"),
        ("calc.json", r#"{ "speed": 31, "parameters": { "f11": 1e7 }, "stop": { "time": 0.01 } }"#, "'f11' is calculated by the FMU from the other parameters and cannot be set"),
        ("input.json", r#"{ "speed": 31, "parameters": { "track1.y": 0.001 }, "stop": { "time": 0.01 } }"#, "is an input of the FMU, not a parameter: drive it under \"inputs\""),
        ("word.json", r#"{ "speed": 31, "parameters": { "ksy": "stiff" }, "stop": { "time": 0.01 } }"#, "at parameters.ksy: \"stiff\" is not allowed: give a number, \"inf\" (rigid) or true/false"),
        ("syntax.json", "{ \"speed\": 31,\n  \"stop\": { \"time\": 1 ]\n}", "syntax.json: at line 2, column 23: JSON syntax error"),
    ];
    for (name, text, needle) in cases {
        let p = write(dir.path(), name, text);
        let out = dir.path().join(format!("out-{name}"));
        assert_refused(&run(&[&p], &out), needle, &out);
    }
    let p = write(dir.path(), "rigid.json", r#"{ "name": "rigid", "speed": 31, "parameters": { "lateralLayout": 3, "ksy": "inf" }, "stop": { "time": 0.01 } }"#);
    let out = dir.path().join("out-rigid");
    let r = run(&[&p], &out);
    assert_eq!(r.status.code(), Some(0), "\"inf\" is the rigid element: {}", stderr(&r));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("rigid.summary.json")).unwrap()).unwrap();
    assert_eq!(summary["parameters"]["ksy"], "inf", "the summary keeps what was set");
}

/// Item 4: a curve's cant in mm typed as rad is refused with the hint; a speed
/// above the critical speed is warned before the run and kept in the summary.
#[test]
fn implausible_cant_refused_and_supercritical_speed_warned() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "cant.json", r#"{ "speed": 31, "track": { "type": "curve", "radius": 1000, "cant": 150 } }"#);
    let out = dir.path().join("out-cant");
    assert_refused(&run(&[&p], &out), "at track.cant: a cant of 150 rad is above 0.25 rad", &out);
    assert!(stderr(&run(&[&p], &out)).contains("did you mean mm"));

    let p = write(dir.path(), "fast.json", r#"{ "name": "fast", "speed": 60, "stop": { "time": 0.01 } }"#);
    let out = dir.path().join("out-fast");
    let r = run(&[&p], &out);
    assert_eq!(r.status.code(), Some(0), "a warning, not a refusal: {}", stderr(&r));
    let warning = "the speed 60 m/s is above the critical speed";
    assert_eq!(stderr(&r).matches(warning).count(), 1, "warned once: {}", stderr(&r));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("fast.summary.json")).unwrap()).unwrap();
    let warnings = summary["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w.as_str().unwrap().contains(warning)), "in the summary: {warnings:?}");

    let p = write(dir.path(), "slow.json", r#"{ "name": "slow", "speed": 31, "stop": { "time": 0.01 } }"#);
    let r = run(&[&p], &dir.path().join("out-slow"));
    assert!(!stderr(&r).contains("critical speed"), "no warning below the critical speed: {}", stderr(&r));

    // Stable throughout the search (λ = 0.03): the FMU's criticalSpeed is the
    // search's ceiling, 150 m/s, so no warning at 60 m/s, and the summary says
    // stable with no critical speed found (null).
    let p = write(dir.path(), "cone.json", r#"{ "name": "cone", "speed": 60, "parameters": { "lambda": 0.03 }, "stop": { "time": 0.01 } }"#);
    let out = dir.path().join("out-cone");
    let r = run(&[&p], &out);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    assert!(!stderr(&r).contains("critical speed"), "no warning for a vehicle stable up to 150 m/s: {}", stderr(&r));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("cone.summary.json")).unwrap()).unwrap();
    assert!(summary["warnings"].as_array().is_none_or(|w| w.is_empty()), "{}", summary["warnings"]);
    assert_eq!(summary["stable"], true, "{summary}");
    assert!(summary["criticalSpeed"].is_null(), "{summary}");
}

/// Item 6: `--length -5` is read as a number and explained; a `;`-separated
/// CSV is explained, not reported as "no distance column".
#[test]
fn negative_lengths_and_semicolon_csv_are_explained() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.csv");
    let r = railsim(&["track", "--spectrum", "erri-low", "--length", "-5", "--out", out.to_str().unwrap()]);
    assert_refused(&r, "--length -5: the record length [m] must be positive and finite", &out);

    write(dir.path(), "semi.csv", "distance [m];lateral [mm]\n0;0,1\n1;0,2\n");
    let p = write(dir.path(), "semi.json", r#"{ "speed": 31, "track": { "type": "straight", "record": "semi.csv" } }"#);
    let out = dir.path().join("out-semi");
    assert_refused(&run(&[&p], &out), "semi.csv, line 1, column 1 ('distance [m];lateral [mm]'): the file is `;`-separated", &out);
}

/// Item 8: with stderr not a terminal (here a pipe), progress comes as lines
/// saying what, how far and how long is left (`RAILSIM_PROGRESS_SECONDS=0`:
/// at every update instead of every 10 s, so the test needs no clock).
#[test]
fn progress_lines_when_stderr_is_not_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "prog.json", r#"{ "name": "prog", "speed": 31, "stop": { "time": 0.5 } }"#);
    let out = dir.path().join("out");
    let r = Command::new(env!("CARGO_BIN_EXE_railsim"))
        .args(["run", p.to_str().unwrap(), "--fmu", fmu().to_str().unwrap(), "--out", out.to_str().unwrap(), "--no-plots"])
        .env("RAILSIM_PROGRESS_SECONDS", "0")
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let lines: Vec<&str> = std::str::from_utf8(&r.stderr).unwrap().lines().filter(|l| l.starts_with("railsim: prog: ")).collect();
    assert!(!lines.is_empty(), "progress lines: {}", stderr(&r));
    assert!(lines.iter().all(|l| l.contains(" % (") && l.contains(" of 500), about ") && l.ends_with(" left")), "what, how far, how long: {lines:?}");
    assert!(String::from_utf8_lossy(&r.stdout).contains("prog: 500 steps"), "the result line on stdout is unchanged");
}

/// The texts of an SVG written by plotters (each on the line after its `<text …>` tag).
fn svg_texts(svg: &str) -> Vec<String> {
    let lines: Vec<&str> = svg.lines().collect();
    lines.windows(2).filter(|w| w[0].starts_with("<text")).map(|w| w[1].trim().to_string()).collect()
}

/// Item 7: `"outputInterval"` thins the CSV (the summary still uses every
/// step); `"plot"` chooses the figure's signals; the figure's title names the
/// scenario and the vehicle, tick labels are plain, displacements in mm, the
/// palette Okabe–Ito's; bad choices are refused with nothing written.
#[test]
fn run_figures_and_output_interval() {
    let dir = tempfile::tempdir().unwrap();
    let base = r#""speed": 31, "parameters": { "lateralLayout": 6, "ksy": 2.92e5 }, "track": { "type": "curve", "radius": 1000, "cant": 0.1047, "hold": 2 }, "step": 0.001"#;
    let every = write(dir.path(), "every.json", &format!(r#"{{ "name": "every", {base}, "plot": ["wheelset1.y", "carbody.ay"] }}"#));
    let thin = write(dir.path(), "thin.json", &format!(r#"{{ "name": "thin", {base}, "outputInterval": 0.01 }}"#));
    let out = dir.path().join("out");
    let r = run(&[&every, &thin], &out);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let rows = |name: &str| std::fs::read_to_string(out.join(format!("{name}.csv"))).unwrap().lines().count() - 1;
    let summary = |name: &str| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(out.join(format!("{name}.summary.json"))).unwrap()).unwrap() };
    let steps = summary("every")["steps"].as_u64().unwrap() as usize;
    assert_eq!(rows("every"), steps + 1, "every step written by default");
    assert_eq!(rows("thin"), steps / 10 + 1, "every 10th step at 0.01 s");
    assert_eq!(summary("thin")["results"], summary("every")["results"], "the summary is of every step either way");
    let header = std::fs::read_to_string(out.join("thin.csv")).unwrap().lines().next().unwrap().to_string();
    assert!(header.starts_with("time,distance,track1.curvature,track1.cant,"), "a curve's track inputs recorded for the track panel: {header}");

    // The plots need --no-plots off: rerun the chosen-signal scenario with plots.
    let r = railsim(&["run", every.to_str().unwrap(), "--fmu", fmu().to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let svg = std::fs::read_to_string(out.join("every.svg")).unwrap();
    let texts = svg_texts(&svg);
    assert!(texts.iter().any(|t| t == "every — Ly6, Lx1, 31 m/s (112 km/h)"), "title with scenario, layouts and speed: {texts:?}");
    assert!(texts.iter().any(|t| t == "wheelset1.y [mm]"), "displacements in mm: {texts:?}");
    assert!(!texts.iter().any(|t| t.contains("Tgamma") || t.contains("carbody.y")), "only the chosen signals: {texts:?}");
    let numbers: Vec<&String> = texts.iter().filter(|t| t.parse::<f64>().is_ok()).collect();
    assert!(numbers.len() > 10, "tick labels: {texts:?}");
    assert!(numbers.iter().all(|t| !t.contains('e') && (t.parse::<f64>().unwrap() != 0.0 || t.as_str() == "0")), "plain tick labels, zero as 0: {numbers:?}");
    assert!(svg.contains("stroke=\"#000000\"") && !svg.to_uppercase().contains("#F0E442"), "Okabe–Ito, no yellow");

    for (name, text, needle) in [
        ("interval.json", format!(r#"{{ {base}, "outputInterval": 0.0015 }}"#), "at outputInterval: 0.0015 s is not allowed: the output interval must be a whole multiple of the step 0.001 s"),
        ("plot.json", format!(r#"{{ {base}, "plot": ["carbody.ayy"] }}"#), "at plot[0]"),
        ("unrecorded.json", format!(r#"{{ {base}, "outputs": ["Tgamma"], "plot": ["carbody.ay"] }}"#), "'carbody.ay' is not recorded: add it to \"outputs\""),
    ] {
        let p = write(dir.path(), name, &text);
        let o = dir.path().join(format!("out-{name}"));
        assert_refused(&run(&[&p], &o), needle, &o);
    }
}

/// Item 9: every option of every command says what it is in `--help`, and
/// list defaults are shown as a user types them.
#[test]
fn every_option_has_help() {
    use clap::CommandFactory;
    fn walk(cmd: &clap::Command, path: &str, missing: &mut Vec<String>) {
        for arg in cmd.get_arguments() {
            let id = arg.get_id().as_str();
            if id != "help" && id != "version" && arg.get_help().is_none() {
                missing.push(format!("{path} --{id}"));
            }
        }
        for sub in cmd.get_subcommands() {
            walk(sub, &format!("{path} {}", sub.get_name()), missing);
        }
    }
    let mut missing = Vec::new();
    walk(&railsim::cli::Cli::command(), "railsim", &mut missing);
    assert!(missing.is_empty(), "options without help: {missing:?}");
    let r = railsim(&["optimise", "--help"]);
    assert!(String::from_utf8_lossy(&r.stdout).contains("[default: 1,2,3,4,5,6]"), "{}", String::from_utf8_lossy(&r.stdout));
}

/// Item 9: the optimise table spells J5's unit one way, m/s².
#[test]
fn the_optimise_table_spells_m_per_s_squared_one_way() {
    let dir = tempfile::tempdir().unwrap();
    let r = railsim(&["optimise", "--layouts", "1", "--quick", "--out", dir.path().to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let table = std::fs::read_to_string(dir.path().join("table.txt")).unwrap();
    assert!(table.contains("J5 (m/s²)") && table.contains("J5 = ") , "{table}");
    assert!(!table.contains("m/s^2") && !table.contains("m/s2"), "one spelling: {table}");
}

/// Item 9: the README's scenario table names every key the scenario reader
/// accepts, as the reader itself lists them (serde's "expected one of").
#[test]
fn the_readme_lists_every_scenario_key() {
    let dir = tempfile::tempdir().unwrap();
    let readme = std::fs::read_to_string(common::workspace().join("README.md")).unwrap();
    let table: String = readme.lines().filter(|l| l.starts_with("| `")).collect::<Vec<_>>().join("\n");
    for (text, prefix) in [(r#"{ "zzz": 1 }"#, ""), (r#"{ "track": { "type": "curve", "zzz": 1 } }"#, "track."), (r#"{ "stop": { "zzz": 1 } }"#, "stop."), (r#"{ "assess": { "zzz": 1 } }"#, "assess.")] {
        let p = write(dir.path(), "keys.json", text);
        let err = stderr(&run(&[&p], &dir.path().join("out")));
        let expected = &err[err.find("expected").unwrap_or_else(|| panic!("the reader lists its keys: {err}"))..];
        let keys: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
        assert!(keys.len() >= 2, "{err}");
        for key in keys {
            let named = table.contains(&format!("`{prefix}{key}`")) || table.contains(&format!("`{prefix}{key}."));
            assert!(named, "README's scenario table lacks `{prefix}{key}`");
        }
    }
}
