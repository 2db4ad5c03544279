//! Writes `harness/tests/data/best_known.json`: the best J5 known for every
//! entry of the paper's Tables 2–3 and every Kx point of the trade-off study
//! (Figs. 8–11) on both stand-in tracks, spectral J5, found by the default
//! search with several seeds (default 1 and 2), keeping the lowest (and
//! the previous file's value where it is lower still: a best-known value
//! never gets worse, so runs with further seeds only add to it).
//!
//! `cargo run --release -p railsim --example best_known [SEEDS]` (about
//! 6 minutes per seed on 2 cores).

use std::path::Path;

use railsim::reproduce::{Options, OPERATING_SPEED, TRADEOFF_CURVES};
use railsim::study::{optimise_all, OptimiseOptions, Screen, SearchOptions, SearchSpace, SpectralJ5};
use railsim::track::STAND_INS;
use railvehicle::{LateralLayout, LongitudinalLayout, Param, Parameters};
use serde_json::{json, Value};

const FILE: &str = "harness/tests/data/best_known.json";

fn main() {
    let kxs = Options { quick: false, tracks: vec![], cache: None, tradeoffs: true, stable_tables: false }.kx_values();
    let mut points: Vec<(&str, LateralLayout, LongitudinalLayout, f64, f64, &str)> = Vec::new();
    for t in &STAND_INS {
        for ly in LateralLayout::ALL {
            points.push((t.name, ly, LongitudinalLayout::Lx1, 1e6, 1.0, "table"));
        }
        for &(ly, lx, creep) in &TRADEOFF_CURVES {
            for &kx in &kxs {
                points.push((t.name, ly, lx, kx, creep, "tradeoff"));
            }
        }
    }
    let previous: Vec<Value> = std::fs::read_to_string(FILE)
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|v| v["entries"].as_array().cloned())
        .unwrap_or_default();
    let searches: Vec<SearchOptions> = std::env::args()
        .nth(1)
        .map_or("1,2".into(), |s| s)
        .split(',')
        .map(|seed| SearchOptions { seed: seed.trim().parse().expect("seeds, comma separated"), ..SearchOptions::default() })
        .collect();
    let mut entries = Vec::new();
    for t in &STAND_INS {
        let j5 = SpectralJ5::new(t.spectrum);
        let cost = |p: &Parameters| j5.cost(p);
        let mine: Vec<_> = points.iter().filter(|p| p.0 == t.name).collect();
        let spaces: Vec<SearchSpace> = mine
            .iter()
            .map(|&&(_, ly, lx, kx, creep, _)| {
                let base = Parameters::default()
                    .with(Param::V, OPERATING_SPEED)
                    .and_then(|p| p.with(Param::Kx, kx))
                    .and_then(|p| p.with(Param::CreepFactor, creep))
                    .expect("valid study values");
                SearchSpace::for_layouts(&base, ly, lx).expect("the paper's spaces are valid")
            })
            .collect();
        let mut best: Vec<Option<(f64, Vec<(Param, f64)>, String)>> = vec![None; spaces.len()];
        let mut by_search: Vec<Vec<Option<f64>>> = vec![Vec::new(); spaces.len()];
        for s in &searches {
            let options = OptimiseOptions { search: *s, screen: Screen::ByObjective, threads: Some(2), ..OptimiseOptions::default() };
            let how = format!("seed {}, {} samples per dimension, {} explored, {} refined", s.seed, s.samples_per_dim, s.explore_starts, s.refine_starts);
            for (i, r) in optimise_all(&spaces, &cost, &options, &|_| {}).into_iter().enumerate() {
                by_search[i].push(r.as_ref().ok().map(|o| o.j5));
                if let Ok(o) = r {
                    if best[i].as_ref().map_or(true, |b| o.j5 < b.0) {
                        best[i] = Some((o.j5, o.values.clone(), how.clone()));
                    }
                }
            }
            eprintln!("{}: {how} done", t.name);
        }
        for ((&&(track, ly, lx, kx, creep, kind), b), all) in mine.iter().zip(best).zip(by_search) {
            let Some((j5, values, how)) = b else { continue };
            let same = |e: &&Value| {
                e["track"] == track && e["lateral"] == ly.to_string() && e["longitudinal"] == lx.to_string() && e["kx"] == kx && e["creepFactor"] == creep
            };
            let old = previous.iter().find(same).filter(|e| e["j5"].as_f64().is_some_and(|o| o < j5));
            if let Some(e) = old {
                entries.push(e.clone());
                continue;
            }
            let values: serde_json::Map<String, Value> =
                values.iter().map(|&(p, v)| (p.name().to_string(), if v.is_infinite() { json!("inf") } else { json!(v) })).collect();
            entries.push(json!({
                "kind": kind, "track": track, "lateral": ly.to_string(), "longitudinal": lx.to_string(),
                "kx": kx, "creepFactor": creep, "j5": j5, "parameters": values, "foundBy": how, "bySearch": all,
            }));
        }
    }
    let doc = json!({
        "about": "Best known optimised J5 [m/s²] (spectral, 31 m/s) of every entry of the paper's Tables 2-3 (kind 'table') and every Kx point of the trade-off study (kind 'tradeoff') on the stand-in tracks; rigid series elements are \"inf\". Found by `cargo run --release -p railsim --example best_known [SEEDS]`: the default search (Latin hypercube, one pattern search per basin, refinement) with each seed (bySearch: J5 per seed, in order), the lowest kept, never replacing a lower earlier value (foundBy: the search that found it). harness/tests/study_best_known.rs fails if the optimiser comes out worse than these by more than 1e-4 relative.",
        "entries": entries,
    });
    std::fs::create_dir_all(Path::new(FILE).parent().expect("a folder")).expect("can create the folder");
    std::fs::write(FILE, serde_json::to_string_pretty(&doc).expect("serialisable") + "\n").expect("can write the file");
    eprintln!("wrote {} entries to {FILE}", doc["entries"].as_array().map_or(0, |a| a.len()));
}
