//! The optimiser against the best optima known (`tests/data/best_known.json`,
//! written by `examples/best_known.rs` from searches with several seeds,
//! which agree to 2e-6): it must come within 1e-4 (relative J5) of every
//! one it is asked for.
//!
//! In the default run (debug build, CI): both tracks' Tables 2–3 (twelve
//! optima), the hard trade-off point (Ly6/Lx2 at Kx = 3.5e6 N/m on track110,
//! where a search with half the samples stopped 0.7 % above the best), and
//! three more trade-off points. Every entry (170 optima, about 6 minutes
//! on 2 cores): `cargo test --release -p railsim --test
//! study_best_known -- --ignored`.

use std::sync::OnceLock;

use railsim::reproduce::OPERATING_SPEED;
use railsim::study::{layout_table, optimise, optimise_all, OptimiseOptions, Screen, SearchOptions, SearchSpace, SpectralJ5};
use railsim::track::StandIn;
use railvehicle::{LateralLayout, LongitudinalLayout, Param, Parameters};
use serde_json::Value;

/// What may separate the optimiser's J5 from the best known (relative).
const TOLERANCE: f64 = 1e-4;

#[derive(Debug, Clone)]
struct Entry {
    kind: String,
    track: String,
    lateral: LateralLayout,
    longitudinal: LongitudinalLayout,
    kx: f64,
    creep: f64,
    j5: f64,
}

fn entries() -> &'static [Entry] {
    static ENTRIES: OnceLock<Vec<Entry>> = OnceLock::new();
    ENTRIES.get_or_init(|| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/best_known.json");
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("the data file exists")).expect("valid JSON");
        doc["entries"]
            .as_array()
            .expect("an entries array")
            .iter()
            .map(|e| {
                let layout = |key: &str| e[key].as_str().expect("a layout name").to_string();
                Entry {
                    kind: layout("kind"),
                    track: layout("track"),
                    lateral: LateralLayout::ALL.into_iter().find(|l| l.to_string() == layout("lateral")).expect("Ly1-Ly6"),
                    longitudinal: [LongitudinalLayout::Lx1, LongitudinalLayout::Lx2]
                        .into_iter()
                        .find(|l| l.to_string() == layout("longitudinal"))
                        .expect("Lx1 or Lx2"),
                    kx: e["kx"].as_f64().expect("kx"),
                    creep: e["creepFactor"].as_f64().expect("creepFactor"),
                    j5: e["j5"].as_f64().expect("j5"),
                }
            })
            .collect()
    })
}

fn options() -> OptimiseOptions {
    // As `railsim reproduce` (full): the default search, stability screened by the spectral J5.
    OptimiseOptions { screen: Screen::ByObjective, ..OptimiseOptions::default() }
}

fn space(e: &Entry) -> SearchSpace {
    let base = Parameters::default()
        .with(Param::V, OPERATING_SPEED)
        .and_then(|p| p.with(Param::Kx, e.kx))
        .and_then(|p| p.with(Param::CreepFactor, e.creep))
        .unwrap();
    SearchSpace::for_layouts(&base, e.lateral, e.longitudinal).unwrap()
}

fn j5_of(track: &str) -> SpectralJ5 {
    SpectralJ5::new(StandIn::named(track).unwrap().spectrum)
}

fn check(e: &Entry, got: f64) -> Result<(), String> {
    if got <= e.j5 * (1.0 + TOLERANCE) {
        Ok(())
    } else {
        Err(format!("{e:?}: optimised J5 {got:.8} is {:.2e} above the best known", got / e.j5 - 1.0))
    }
}

fn find(kind: &str, track: &str, ly: LateralLayout, lx: LongitudinalLayout, kx: f64, creep: f64) -> &'static Entry {
    entries()
        .iter()
        .find(|e| e.kind == kind && e.track == track && e.lateral == ly && e.longitudinal == lx && e.kx == kx && e.creep == creep)
        .unwrap_or_else(|| panic!("no best-known entry for {kind} {track} {ly}/{lx} Kx {kx} creep {creep}"))
}

#[test]
fn the_data_covers_every_table_entry_and_tradeoff_point() {
    // 2 tracks × (6 table rows + 9 curves × 9 Kx points), less Ly1 and Ly2
    // at half creep and Kx = 0.5e6 N/m, which have no vehicle stable at 31 m/s.
    assert_eq!(entries().len(), 2 * (6 + 9 * 9) - 4);
    for e in entries() {
        assert!(!(e.creep == 0.5 && e.kx == 0.5e6), "{e:?}");
    }
    assert!(entries().iter().all(|e| e.j5.is_finite() && e.j5 > 0.0));
}

#[test]
fn tables_2_and_3_reach_the_best_known_optima() {
    let mut failures = Vec::new();
    for track in ["track110", "track160"] {
        let j5 = j5_of(track);
        let table = layout_table(&Parameters::default(), &LateralLayout::ALL, LongitudinalLayout::Lx1, &|p: &Parameters| j5.cost(p), &options(), &|_| {}).unwrap();
        for row in &table.rows {
            let e = find("table", track, row.lateral, LongitudinalLayout::Lx1, 1e6, 1.0);
            failures.extend(check(e, row.j5).err());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_hard_tradeoff_point_and_one_of_each_curve_kind_reach_the_best_known() {
    use LateralLayout::*;
    use LongitudinalLayout::*;
    let picks = [
        find("tradeoff", "track110", Ly6, Lx2, 3.5e6, 1.0),
        find("tradeoff", "track160", Ly2, Lx2, 2.5e6, 1.0),
        find("tradeoff", "track110", Ly4, Lx1, 4.5e6, 1.0),
        find("tradeoff", "track160", Ly2, Lx1, 1e6, 0.5),
    ];
    let mut failures = Vec::new();
    for e in picks {
        let j5 = j5_of(&e.track);
        let m = optimise(&space(e), &|p: &Parameters| j5.cost(p), &options()).unwrap();
        failures.extend(check(e, m.j5).err());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Each optimisation is serial with its own seeded stream: the threads only
/// share out the layouts, so one or two threads give the same optima bit for bit.
#[test]
fn the_same_seed_gives_the_same_optima_on_one_or_two_threads() {
    let j5 = j5_of("track110");
    let spaces: Vec<SearchSpace> = LateralLayout::ALL
        .iter()
        .map(|&ly| SearchSpace::for_layouts(&Parameters::default(), ly, LongitudinalLayout::Lx1).unwrap())
        .collect();
    let run = |threads| {
        let o = OptimiseOptions { search: SearchOptions::quick(), threads: Some(threads), ..options() };
        optimise_all(&spaces, &|p: &Parameters| j5.cost(p), &o, &|_| {})
            .into_iter()
            .map(|r| {
                let r = r.unwrap();
                (r.j5.to_bits(), r.values.iter().map(|(_, v)| v.to_bits()).collect::<Vec<_>>(), r.evaluations)
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(1), run(2));
}

/// Every entry: minutes in a release build, so not in the default run.
#[test]
#[ignore]
fn every_entry_reaches_the_best_known() {
    let mut failures = Vec::new();
    for track in ["track110", "track160"] {
        let j5 = j5_of(track);
        let mine: Vec<&Entry> = entries().iter().filter(|e| e.track == track).collect();
        let spaces: Vec<SearchSpace> = mine.iter().map(|e| space(e)).collect();
        for (e, r) in mine.iter().zip(optimise_all(&spaces, &|p: &Parameters| j5.cost(p), &options(), &|_| {})) {
            failures.extend(check(e, r.unwrap().j5).err());
        }
    }
    assert!(failures.is_empty(), "{} of {}:\n{}", failures.len(), entries().len(), failures.join("\n"));
}
