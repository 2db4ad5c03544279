//! The paper's Tables 2–3: each layout's minimised J5, its reduction against
//! the default Ly1 vehicle, and its optimal parameters (`inf` = rigid), as
//! text, CSV and JSON.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use railvehicle::{LateralLayout, LongitudinalLayout, Param, Parameters};
use serde_json::{json, Value};

use super::criterion::{Criterion, Measure};
use super::optimise::{optimise_all, screened_cost, OptimiseOptions, Optimum, StudyError};
use super::space::SearchSpace;

/// Optimised layouts against a baseline vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct LayoutTable {
    /// The reference vehicle: the base with Ly1/Lx1 (with Table 1's
    /// defaults, the paper's default vehicle).
    pub baseline: Parameters,
    pub baseline_j5: f64,
    pub rows: Vec<Optimum>,
    /// Wall time of the whole table (the layouts run in parallel).
    pub wall_time: Duration,
    /// What `baseline_j5` and the rows' `j5` are: J5 unless the caller says otherwise.
    pub objective: Criterion,
    /// The baseline's measures that a weighted sum's terms are divided by (empty: a single measure).
    pub normalised_by: Vec<(Measure, f64)>,
}

/// Optimises each of `layouts` (with `longitudinal`) over `base` and
/// evaluates the baseline `base` with Ly1/Lx1: the paper's Table 2 or 3
/// for the track the objective stands for.
pub fn layout_table<F>(
    base: &Parameters,
    layouts: &[LateralLayout],
    longitudinal: LongitudinalLayout,
    objective: &F,
    options: &OptimiseOptions,
    on_done: &(dyn Fn(&Result<Optimum, StudyError>) + Sync),
) -> Result<LayoutTable, StudyError>
where
    F: Fn(&Parameters) -> f64 + Sync,
{
    let start = Instant::now();
    let baseline = base.clone().with_layouts(LateralLayout::Ly1, LongitudinalLayout::Lx1);
    let baseline_j5 = screened_cost(&baseline, options.screen, objective);
    if !baseline_j5.is_finite() {
        return Err(StudyError::Baseline { j5: baseline_j5 });
    }
    let spaces = layouts
        .iter()
        .map(|&ly| {
            let space = SearchSpace::for_layouts(base, ly, longitudinal)?;
            SearchSpace::new(space.base().clone(), options.bounds.apply(space.dims()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let rows = optimise_all(&spaces, objective, options, on_done).into_iter().collect::<Result<Vec<_>, _>>()?;
    Ok(LayoutTable { baseline, baseline_j5, rows, wall_time: start.elapsed(), objective: Criterion::j5(), normalised_by: Vec::new() })
}

/// `1.51e4`, `inf` for a rigid element, `0` for none.
pub fn format_value(v: f64) -> String {
    if v.is_infinite() {
        "inf".to_string()
    } else if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// `ksy = inf, csy = 1.51e4`.
pub fn format_values(values: &[(Param, f64)]) -> String {
    values.iter().map(|(p, v)| format!("{p} = {}", format_value(*v))).collect::<Vec<_>>().join(", ")
}

/// The parameters shown in the columns of the CSV, in the paper's order.
const COLUMNS: [Param; 6] = [Param::Ksy, Param::Csy, Param::Bsy, Param::Bsyp, Param::Ksx, Param::Csx];

impl LayoutTable {
    /// `100 (1 − J5 / J5_baseline)`.
    pub fn reduction_percent(&self, row: &Optimum) -> f64 {
        100.0 * (1.0 - row.j5 / self.baseline_j5)
    }

    /// The row of a layout, if it was optimised.
    pub fn row(&self, layout: LateralLayout) -> Option<&Optimum> {
        self.rows.iter().find(|r| r.lateral == layout)
    }

    /// The baseline's network values that the table's layouts optimise.
    fn baseline_values(&self) -> Vec<(Param, f64)> {
        let mut values: Vec<(Param, f64)> =
            LateralLayout::Ly1.network_params().iter().map(|&p| (p, self.baseline.get(p))).collect();
        if self.rows.iter().any(|r| r.longitudinal == LongitudinalLayout::Lx2) {
            values.push((Param::Csx, self.baseline.get(Param::Csx)));
        }
        values
    }

    /// A plain-text table in the layout of the paper's Tables 2–3.
    pub fn to_text(&self) -> String {
        let v = self.baseline.speed();
        let mut s = String::new();
        let (name, unit) = match self.objective.single() {
            Some(Measure::J5) => ("J5".to_string(), "m/s²"),
            Some(m) => (m.name().to_string(), m.unit()),
            None => ("objective".to_string(), ""),
        };
        let _ = writeln!(s, "Optimised {name} at V = {v} m/s, Ky = {}", format_value(self.baseline.get(Param::Ky)));
        if !self.normalised_by.is_empty() {
            let by: Vec<String> = self.normalised_by.iter().map(|(m, b)| format!("{m} = {b:.4} {}", m.unit())).collect();
            let _ = writeln!(s, "Objective: {}, each term divided by the baseline vehicle's value ({})", self.objective.text, by.join(", "));
        }
        let _ = writeln!(
            s,
            "Baseline: default Ly1/Lx1 vehicle ({}), {name} = {:.4} {unit}",
            format_values(&self.baseline_values()),
            self.baseline_j5
        );
        let _ = writeln!(s);
        let column = if unit.is_empty() { name.clone() } else { format!("{name} ({unit})") };
        let _ =
            writeln!(s, "{:<8} {:>9} {:>10}  Parameter values (N/m, N.s/m, kg)", "Layout", column, "Reduction%");
        for r in &self.rows {
            let name = if r.longitudinal == LongitudinalLayout::Lx1 {
                r.lateral.to_string()
            } else {
                format!("{}/{}", r.lateral, r.longitudinal)
            };
            let mut notes = Vec::new();
            if !r.at_range_end.is_empty() {
                notes.push(format!(
                    "at search-range end: {}",
                    r.at_range_end.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")
                ));
            }
            if !r.binding_bounds.is_empty() {
                notes.push(format!("bounds binding: {}", r.binding_bounds.iter().map(|b| b.to_string()).collect::<Vec<_>>().join(", ")));
            }
            if !r.converged {
                notes.push("evaluation budget reached".to_string());
            }
            let notes = if notes.is_empty() { String::new() } else { format!("  [{}]", notes.join("; ")) };
            let _ = writeln!(
                s,
                "{name:<8} {:>9.4} {:>10.1}  {}{notes}",
                r.j5,
                self.reduction_percent(r),
                format_values(&r.values)
            );
        }
        let evaluations: usize = self.rows.iter().map(|r| r.evaluations).sum();
        let _ = writeln!(s, "\n{evaluations} evaluations in {:.2} s", self.wall_time.as_secs_f64());
        s
    }

    /// CSV: a `baseline` row then one `optimum` row per layout; a parameter
    /// the layout does not have is empty, a rigid one `inf`.
    pub fn to_csv(&self) -> String {
        let mut s = format!("kind,layout,longitudinal,{},reduction_percent", self.objective.key());
        for p in COLUMNS {
            let _ = write!(s, ",{p}");
        }
        s.push_str(",evaluations,rejected,converged,wall_time_s,binding_bounds\n");
        let mut line = |kind: &str,
                        ly: LateralLayout,
                        lx: LongitudinalLayout,
                        j5: f64,
                        red: f64,
                        values: &[(Param, f64)],
                        rest: String| {
            let _ = write!(s, "{kind},{ly},{lx},{j5:.6e},{red:.3}");
            for p in COLUMNS {
                let cell = values.iter().find(|(q, _)| *q == p).map(|&(_, v)| {
                    if v.is_infinite() {
                        "inf".into()
                    } else {
                        format!("{v:.6e}")
                    }
                });
                let _ = write!(s, ",{}", cell.unwrap_or_default());
            }
            let _ = writeln!(s, ",{rest}");
        };
        line(
            "baseline",
            LateralLayout::Ly1,
            LongitudinalLayout::Lx1,
            self.baseline_j5,
            0.0,
            &self.baseline_values(),
            ",,,,".into(),
        );
        for r in &self.rows {
            // `csy max 8.00e3; ksy max inf (rigid)`: no commas inside the cell.
            let binding = r.binding_bounds.iter().map(|b| b.to_string()).collect::<Vec<_>>().join("; ");
            let rest = format!("{},{},{},{:.3},{binding}", r.evaluations, r.rejected, r.converged, r.wall_time.as_secs_f64());
            line("optimum", r.lateral, r.longitudinal, r.j5, self.reduction_percent(r), &r.values, rest);
        }
        s
    }

    /// JSON: `{speed, baseline: {...}, rows: [...]}`; a rigid element is the string `"inf"`
    /// (JSON has no infinity).
    pub fn to_json(&self) -> Value {
        let values = |vs: &[(Param, f64)]| -> Value {
            let map = vs
                .iter()
                .map(|&(p, v)| (p.name().to_string(), if v.is_infinite() { json!("inf") } else { json!(v) }))
                .collect::<serde_json::Map<_, _>>();
            Value::Object(map)
        };
        let key = self.objective.key();
        json!({
            "speed": self.baseline.speed(),
            "objective": {
                "expression": self.objective.text,
                "key": key,
                "normalisedBy": self.normalised_by.iter().map(|(m, b)| (m.name().to_string(), json!(b))).collect::<serde_json::Map<_, _>>(),
            },
            "baseline": { "layout": "Ly1", "longitudinal": "Lx1", key: self.baseline_j5, "parameters": values(&self.baseline_values()) },
            "rows": self.rows.iter().map(|r| json!({
                "layout": r.lateral.to_string(),
                "longitudinal": r.longitudinal.to_string(),
                key: r.j5,
                "reduction_percent": self.reduction_percent(r),
                "parameters": values(&r.values),
                "evaluations": r.evaluations,
                "rejected": r.rejected,
                "converged": r.converged,
                "at_range_end": r.at_range_end.iter().map(|p| p.name()).collect::<Vec<_>>(),
                "binding_bounds": r.binding_bounds.iter().map(|b| b.to_json()).collect::<Vec<_>>(),
                "wall_time_s": r.wall_time.as_secs_f64(),
            })).collect::<Vec<_>>(),
            "wall_time_s": self.wall_time.as_secs_f64(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_format_like_the_paper() {
        assert_eq!(format_value(1.51e4), "1.51e4");
        assert_eq!(format_value(f64::INFINITY), "inf");
        assert_eq!(format_value(0.0), "0");
        assert_eq!(format_values(&[(Param::Ksy, f64::INFINITY), (Param::Csy, 1.51e4)]), "ksy = inf, csy = 1.51e4");
    }
}
