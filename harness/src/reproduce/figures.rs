//! The figures of `railsim reproduce`, in the style of the paper's Figs. 4, 5
//! and 8–11, as PNG (to look at) and SVG (to zoom and to put in a paper).
//!
//! Each figure has one panel per track, side by side, (a) Track110 and
//! (b) Track160 as in the paper, so that the two tracks' trends can be
//! compared at a glance. A figure is first described as plain data
//! ([`Figure`]: series, guides, marks) and then drawn the same way on both
//! backends; the description is what the tests check, the drawing is plotters.
//!
//! A run may hold fewer results than the full reproduction (`--quick`, or the
//! trade-offs switched off): curves that are missing are left out, a panel
//! with nothing to show says so, and a figure with no data at all is not
//! written (so the report never links to an empty picture).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::data::{Reproduction, TrackStudy, TradeoffCurve, TradeoffPoint};
use super::report::paper_table;

/// Size of every figure [px]: two panels side by side, each about the
/// aspect ratio of the paper's sub-figures.
pub const SIZE: (u32, u32) = (1200, 700);

/// A figure that could not be written.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureError {
    /// The file (or directory) concerned.
    pub path: PathBuf,
    pub message: String,
}

impl std::fmt::Display for FigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "figure {}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for FigureError {}

/// The layouts in the paper's order (the categories of Fig. 4).
const LAYOUTS: [&str; 6] = ["Ly1", "Ly2", "Ly3", "Ly4", "Ly5", "Ly6"];

/// One trade-off curve of a figure: a layout pair and a creep level.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CurveSpec {
    lateral: &'static str,
    longitudinal: &'static str,
    creep_factor: f64,
}

const fn spec(lateral: &'static str, longitudinal: &'static str, creep_factor: f64) -> CurveSpec {
    CurveSpec { lateral, longitudinal, creep_factor }
}

/// Whether a mark is the paper's "before" (red) or "after" (green) circle.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    Before,
    After,
}

/// One of the paper's coloured example circles (Sec. 4): a curve at one `Kx`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MarkSpec {
    curve: CurveSpec,
    kx: f64,
    role: Role,
}

/// A trade-off figure: which curves, which example circles.
struct TradeoffSpec {
    stem: &'static str,
    title: &'static str,
    curves: &'static [CurveSpec],
    marks: &'static [MarkSpec],
    /// Name the creep level in the legend (Fig. 11, where it is what varies).
    label_creep: bool,
}

const BASELINE: CurveSpec = spec("Ly1", "Lx1", 1.0);
/// The paper's red circle: the default vehicle at `Kx = 2e6 N/m`.
const RED: MarkSpec = MarkSpec { curve: BASELINE, kx: 2e6, role: Role::Before };

const TRADEOFFS: [TradeoffSpec; 4] = [
    TradeoffSpec {
        stem: "fig8",
        title: "Fig. 8: Tγ against optimised J5 as Kx varies, lateral layouts with Lx1",
        curves: &[BASELINE, spec("Ly2", "Lx1", 1.0), spec("Ly4", "Lx1", 1.0), spec("Ly6", "Lx1", 1.0)],
        marks: &[RED, MarkSpec { curve: spec("Ly6", "Lx1", 1.0), kx: 1e6, role: Role::After }],
        label_creep: false,
    },
    TradeoffSpec {
        stem: "fig9",
        title: "Fig. 9: Ly1 with Lx1 against Ly1 with the Hall-Bush (Lx2)",
        curves: &[BASELINE, spec("Ly1", "Lx2", 1.0)],
        marks: &[RED, MarkSpec { curve: spec("Ly1", "Lx2", 1.0), kx: 1e6, role: Role::After }],
        label_creep: false,
    },
    TradeoffSpec {
        stem: "fig10",
        title: "Fig. 10: Ly2 and Ly6 with the Hall-Bush (Lx2) against Ly1 with Lx1",
        curves: &[BASELINE, spec("Ly2", "Lx2", 1.0), spec("Ly6", "Lx2", 1.0)],
        marks: &[RED, MarkSpec { curve: spec("Ly6", "Lx2", 1.0), kx: 1e6, role: Role::After }],
        label_creep: false,
    },
    TradeoffSpec {
        stem: "fig11",
        title: "Fig. 11: Ly1 and Ly2 with Lx1, full creep against half creep",
        curves: &[BASELINE, spec("Ly2", "Lx1", 1.0), spec("Ly1", "Lx1", 0.5), spec("Ly2", "Lx1", 0.5)],
        marks: &[],
        label_creep: true,
    },
];

/// What each figure shows, by file stem (the report's captions).
pub fn caption(stem: &str) -> Option<&'static str> {
    Some(match stem {
        "fig4" => "Fig. 4: optimised J5 of each lateral layout (Lx1, Kx = 1e6 N/m) at the operating speed, ours on the stand-in track beside the paper's on the real one",
        "fig5" => "Fig. 5: J5 against speed for each layout with its optimised values; the dashed line is the operating speed",
        "fig8" => "Fig. 8: Tγ against re-optimised J5 as Kx varies, Ly1, Ly2, Ly4, Ly6 with Lx1; dotted lines join equal Kx",
        "fig9" => "Fig. 9: Ly1 with Lx1 (solid) against Ly1 with the Hall-Bush Lx2 (dashed)",
        "fig10" => "Fig. 10: Ly2 and Ly6 with the Hall-Bush Lx2 (dashed) against Ly1 with Lx1 (solid)",
        "fig11" => "Fig. 11: Ly1 and Ly2 with Lx1, full creep (solid) against half creep (dashed)",
        _ => return None,
    })
}

/// `Kx` values of one sweep are the same numbers, but they may have gone
/// through JSON: equal to a relative 1e-6.
pub fn same_kx(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs())
}

/// The trade-off curve of a layout pair and creep level, if the run computed it.
pub fn tradeoff<'a>(study: &'a TrackStudy, lateral: &str, longitudinal: &str, creep_factor: f64) -> Option<&'a TradeoffCurve> {
    study
        .tradeoffs
        .iter()
        .find(|c| c.lateral == lateral && c.longitudinal == longitudinal && (c.creep_factor - creep_factor).abs() < 1e-9)
}

/// The point of a curve at `kx`, if it was computed (and is finite).
pub fn point_at(curve: &TradeoffCurve, kx: f64) -> Option<&TradeoffPoint> {
    curve.points.iter().find(|p| same_kx(p.kx, kx) && p.j5.is_finite() && p.tgamma.is_finite())
}

/// `Track110` for `track110`: the paper's spelling.
pub fn track_title(name: &str) -> String {
    let mut c = name.chars();
    c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
}

/// `2.0×10⁶`: a yaw stiffness as the paper writes it.
fn kx_label(kx: f64) -> String {
    format!("{:.1}×10⁶", kx / 1e6)
}

/// The paper's layouts drawn in distinct colours, Ly1 (the default) black as
/// the paper's "solid black line".
fn layout_colour(lateral: &str) -> RGBColor {
    match lateral {
        "Ly1" => RGBColor(0, 0, 0),
        "Ly2" => RGBColor(31, 119, 180),
        "Ly3" => RGBColor(127, 127, 127),
        "Ly4" => RGBColor(255, 127, 14),
        "Ly5" => RGBColor(140, 86, 75),
        "Ly6" => RGBColor(148, 103, 189),
        _ => RGBColor(23, 190, 207),
    }
}

const OURS: RGBColor = RGBColor(31, 119, 180);
const PAPER: RGBColor = RGBColor(170, 170, 170);
const GUIDE: RGBColor = RGBColor(120, 120, 120);
const BEFORE: RGBColor = RGBColor(214, 39, 40);
const AFTER: RGBColor = RGBColor(44, 160, 44);

/// Bars per category, one group of bars per series (ours, the paper's).
#[derive(Debug, Clone, PartialEq)]
struct Bars {
    categories: Vec<String>,
    groups: Vec<BarGroup>,
    x_desc: String,
    y_desc: String,
}

#[derive(Debug, Clone, PartialEq)]
struct BarGroup {
    label: String,
    colour: RGBColor,
    /// One per category; `None` where there is no value.
    values: Vec<Option<f64>>,
}

/// A line (or its pieces, where points are missing).
#[derive(Debug, Clone, PartialEq)]
struct Series {
    label: String,
    colour: RGBColor,
    dashed: bool,
    /// Mark each point (filled for solid lines, hollow for dashed ones).
    markers: bool,
    segments: Vec<Vec<(f64, f64)>>,
}

/// A dotted grey line joining points of equal `Kx`, labelled at its right end.
#[derive(Debug, Clone, PartialEq)]
struct Guide {
    points: Vec<(f64, f64)>,
    label: String,
}

/// A large hollow circle round one point (the paper's example circles).
#[derive(Debug, Clone, PartialEq)]
struct Mark {
    at: (f64, f64),
    colour: RGBColor,
    label: String,
}

#[derive(Debug, Clone, PartialEq)]
struct Xy {
    x_desc: String,
    y_desc: String,
    series: Vec<Series>,
    guides: Vec<Guide>,
    marks: Vec<Mark>,
    /// A vertical dashed line and its label (the operating speed in Fig. 5).
    vline: Option<(f64, String)>,
    /// Where the legend goes: where the curves are not.
    legend: SeriesLabelPosition,
    /// Room on the right for the guides' labels [fraction of the x span].
    right_room: f64,
}

#[derive(Debug, Clone, PartialEq)]
enum Content {
    Bars(Bars),
    Xy(Xy),
    /// Nothing to draw for this track in this run: the reason, shown in the panel.
    Empty(String),
}

#[derive(Debug, Clone, PartialEq)]
struct Panel {
    caption: String,
    content: Content,
}

impl Panel {
    fn has_data(&self) -> bool {
        !matches!(self.content, Content::Empty(_))
    }
}

/// A figure described as data, drawn by [`render`].
#[derive(Debug, Clone, PartialEq)]
struct Figure {
    stem: &'static str,
    title: String,
    panels: Vec<Panel>,
}

/// `(a) Track110`.
fn panel_caption(i: usize, study: &TrackStudy) -> String {
    let letter = (b'a' + (i % 26) as u8) as char;
    format!("({letter}) {}", track_title(&study.track))
}

const J5_DESC: &str = "optimised RMS carbody lateral acceleration J5 [m/s²]";

/// Fig. 4: each layout's optimised J5 as bars, the paper's beside ours.
fn fig4(r: &Reproduction) -> Figure {
    let panels = r
        .tracks
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let caption = panel_caption(i, t);
            if t.table.is_empty() {
                return Panel { caption, content: Content::Empty("no layout table in this run".into()) };
            }
            let ours = LAYOUTS.iter().map(|ly| t.table.iter().find(|row| row.lateral == *ly && row.j5.is_finite()).map(|row| row.j5)).collect();
            let mut groups = vec![BarGroup { label: "this work (stand-in track)".into(), colour: OURS, values: ours }];
            if let Some((table, rows)) = paper_table(&t.track) {
                let paper = LAYOUTS.iter().map(|ly| rows.iter().find(|p| p.lateral == *ly).map(|p| p.j5)).collect();
                groups.push(BarGroup { label: format!("paper, {table} (real track)"), colour: PAPER, values: paper });
            }
            let content = Content::Bars(Bars {
                categories: LAYOUTS.iter().map(|s| s.to_string()).collect(),
                groups,
                x_desc: "lateral suspension layout (Lx1, Kx = 1×10⁶ N/m)".into(),
                y_desc: J5_DESC.into(),
            });
            Panel { caption, content }
        })
        .collect();
    Figure { stem: "fig4", title: format!("Fig. 4: optimised J5 per lateral layout at V = {} m/s", r.speed), panels }
}

/// A curve's points as pieces of line: a `None` (unstable) or non-finite
/// value ends a piece.
fn pieces(points: &[(f64, Option<f64>)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for &(x, y) in points {
        match y.filter(|y| y.is_finite() && x.is_finite()) {
            Some(y) => current.push((x, y)),
            None if !current.is_empty() => out.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Cuts pieces of line at `y = cap`, interpolating the crossing, so a near-
/// unstable speed does not squash every other curve to the bottom of the plot.
fn clip_above(segments: &[Vec<(f64, f64)>], cap: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    for seg in segments {
        let mut current: Vec<(f64, f64)> = Vec::new();
        for (k, &(x, y)) in seg.iter().enumerate() {
            let prev = k.checked_sub(1).map(|j| seg[j]);
            let crossing = |(x0, y0): (f64, f64)| (x0 + (cap - y0) / (y - y0) * (x - x0), cap);
            match (prev, y <= cap) {
                (Some(p), true) if p.1 > cap => {
                    current.push(crossing(p));
                    current.push((x, y));
                }
                (_, true) => current.push((x, y)),
                (Some(p), false) if p.1 <= cap => {
                    current.push(crossing(p));
                    out.push(std::mem::take(&mut current));
                }
                (_, false) => {}
            }
        }
        if !current.is_empty() {
            out.push(current);
        }
    }
    out
}

/// Fig. 5: J5 against speed for each optimised layout.
fn fig5(r: &Reproduction) -> Figure {
    let panels = r
        .tracks
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let caption = panel_caption(i, t);
            let mut series: Vec<Series> = t
                .speed_sweep
                .iter()
                .map(|c| Series {
                    label: c.lateral.clone(),
                    colour: layout_colour(&c.lateral),
                    // Ly3 and Ly5 come out on or next to Ly1: dashed, so Ly1 shows through.
                    dashed: matches!(c.lateral.as_str(), "Ly3" | "Ly5"),
                    markers: false,
                    segments: pieces(&c.points),
                })
                .filter(|s| !s.segments.is_empty())
                .collect();
            if series.is_empty() {
                return Panel { caption, content: Content::Empty("no speed sweep in this run".into()) };
            }
            // Cap the scale at three times the median J5 when a few speeds
            // near a stability limit would otherwise dwarf the rest.
            let mut ys: Vec<f64> = series.iter().flat_map(|s| s.segments.iter().flatten().map(|p| p.1)).collect();
            ys.sort_by(f64::total_cmp);
            let cap = 3.0 * ys[ys.len() / 2];
            if cap > 0.0 && ys[ys.len() - 1] > cap {
                for s in &mut series {
                    s.segments = clip_above(&s.segments, cap);
                }
            }
            let content = Content::Xy(Xy {
                x_desc: "vehicle speed V [m/s]".into(),
                y_desc: "RMS carbody lateral acceleration J5 [m/s²]".into(),
                series,
                guides: Vec::new(),
                marks: Vec::new(),
                vline: Some((r.speed, format!("V_op = {} m/s", r.speed))),
                legend: SeriesLabelPosition::UpperLeft,
                right_room: 0.02,
            });
            Panel { caption, content }
        })
        .collect();
    Figure { stem: "fig5", title: "Fig. 5: J5 against vehicle speed, each layout with its optimised values".into(), panels }
}

fn curve_label(c: &CurveSpec, label_creep: bool) -> String {
    let mut s = format!("{}, {}", c.lateral, c.longitudinal);
    if c.longitudinal == "Lx2" {
        s.push_str(" (Hall-Bush)");
    }
    if (c.creep_factor - 1.0).abs() < 1e-9 {
        if label_creep {
            s.push_str(", full creep");
        }
    } else if (c.creep_factor - 0.5).abs() < 1e-9 {
        s.push_str(", half creep");
    } else {
        s.push_str(&format!(", creep × {}", c.creep_factor));
    }
    s
}

/// One trade-off panel: the curves present, dotted lines of equal `Kx`
/// within each creep level (Tγ depends on creep, not on the layout), and the
/// paper's example circles where their points exist.
fn tradeoff_panel(study: &TrackStudy, spec: &TradeoffSpec) -> Option<Xy> {
    let present: Vec<(CurveSpec, Vec<&TradeoffPoint>)> = spec
        .curves
        .iter()
        .filter_map(|c| {
            let curve = tradeoff(study, c.lateral, c.longitudinal, c.creep_factor)?;
            let mut points: Vec<&TradeoffPoint> = curve.points.iter().filter(|p| p.j5.is_finite() && p.tgamma.is_finite()).collect();
            points.sort_by(|a, b| a.kx.total_cmp(&b.kx));
            (!points.is_empty()).then_some((*c, points))
        })
        .collect();
    if present.is_empty() {
        return None;
    }
    let series = present
        .iter()
        .map(|(c, points)| Series {
            label: curve_label(c, spec.label_creep),
            colour: layout_colour(c.lateral),
            dashed: c.longitudinal != "Lx1" || (c.creep_factor - 1.0).abs() > 1e-9,
            markers: true,
            segments: vec![points.iter().map(|p| (p.j5, p.tgamma)).collect()],
        })
        .collect();
    let mut guides = Vec::new();
    let mut creeps: Vec<f64> = present.iter().map(|(c, _)| c.creep_factor).collect();
    creeps.sort_by(|a, b| b.total_cmp(a));
    creeps.dedup();
    for creep in creeps {
        let group: Vec<&Vec<&TradeoffPoint>> = present.iter().filter(|(c, _)| c.creep_factor == creep).map(|(_, p)| p).collect();
        let mut kxs: Vec<f64> = group.iter().flat_map(|ps| ps.iter().map(|p| p.kx)).collect();
        kxs.sort_by(f64::total_cmp);
        kxs.dedup_by(|a, b| same_kx(*a, *b));
        for kx in kxs {
            let mut points: Vec<(f64, f64)> =
                group.iter().filter_map(|ps| ps.iter().find(|p| same_kx(p.kx, kx))).map(|p| (p.j5, p.tgamma)).collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            guides.push(Guide { points, label: format!("Kx = {}", kx_label(kx)) });
        }
    }
    let marks = spec
        .marks
        .iter()
        .filter_map(|m| {
            let curve = tradeoff(study, m.curve.lateral, m.curve.longitudinal, m.curve.creep_factor)?;
            let p = point_at(curve, m.kx)?;
            let colour = if m.role == Role::Before { BEFORE } else { AFTER };
            let label = format!("example: {} at Kx = {} N/m", curve_label(&m.curve, spec.label_creep), kx_label(m.kx));
            Some(Mark { at: (p.j5, p.tgamma), colour, label })
        })
        .collect();
    Some(Xy {
        x_desc: J5_DESC.into(),
        y_desc: "steady mean wear number Tγ [N]".into(),
        series,
        guides,
        marks,
        vline: None,
        legend: SeriesLabelPosition::UpperRight,
        right_room: 0.22,
    })
}

fn tradeoff_figure(r: &Reproduction, spec: &TradeoffSpec) -> Figure {
    let panels = r
        .tracks
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let caption = panel_caption(i, t);
            match tradeoff_panel(t, spec) {
                Some(xy) => Panel { caption, content: Content::Xy(xy) },
                None => Panel { caption, content: Content::Empty("these trade-off curves were not computed in this run".into()) },
            }
        })
        .collect();
    Figure { stem: spec.stem, title: spec.title.into(), panels }
}

/// Every figure of a reproduction, those with no data in any panel left out.
fn figures(r: &Reproduction) -> Vec<Figure> {
    let mut all = vec![fig4(r), fig5(r)];
    all.extend(TRADEOFFS.iter().map(|s| tradeoff_figure(r, s)));
    all.retain(|f| f.panels.iter().any(Panel::has_data));
    all
}

type DrawResult = Result<(), String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Decimals for tick labels over a span, so that neighbouring ticks differ.
fn decimals(span: f64) -> usize {
    if !(span.is_finite() && span > 0.0) {
        return 2;
    }
    (-(span / 10.0).log10().floor()).clamp(0.0, 6.0) as usize
}

fn render<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(&fig.title, ("sans-serif", 22)).map_err(err)?;
    let areas = root.split_evenly((1, fig.panels.len().max(1)));
    for (area, panel) in areas.iter().zip(&fig.panels) {
        match &panel.content {
            Content::Bars(b) => draw_bars(area, &panel.caption, b)?,
            Content::Xy(xy) => draw_xy(area, &panel.caption, xy)?,
            Content::Empty(why) => draw_empty(area, &panel.caption, why)?,
        }
    }
    root.present().map_err(err)
}

fn draw_empty<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, caption: &str, why: &str) -> DrawResult
where
    DB::ErrorType: 'static,
{
    // The same margin as the charts' so the caption sits level with its neighbour's.
    let inner = area.margin(12, 12, 12, 12).titled(caption, ("sans-serif", 18)).map_err(err)?;
    let (w, h) = inner.dim_in_pixel();
    let style = ("sans-serif", 16).into_font().color(&GUIDE).pos(Pos::new(HPos::Center, VPos::Center));
    inner.draw(&Text::new(why.to_string(), (w as i32 / 2, h as i32 / 2), style)).map_err(err)
}

fn draw_bars<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, caption: &str, bars: &Bars) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let n = bars.categories.len().max(1);
    let top = bars.groups.iter().flat_map(|g| g.values.iter().flatten()).fold(0.0f64, |a, &v| a.max(v));
    let top = if top > 0.0 { 1.3 * top } else { 1.0 };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..n as f64, 0.0..top)
        .map_err(err)?;
    let yd = decimals(top);
    let yfmt = |v: &f64| format!("{v:.yd$}");
    // The categories are written under their bars below, not as numeric ticks.
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .light_line_style(WHITE)
        .x_desc(bars.x_desc.as_str())
        .y_desc(bars.y_desc.as_str())
        .y_label_formatter(&yfmt)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    let names = ("sans-serif", 14).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
    chart
        .draw_series(
            bars.categories.iter().enumerate().map(|(i, name)| EmptyElement::at((i as f64 + 0.5, 0.0)) + Text::new(name.clone(), (0, 6), names.clone())),
        )
        .map_err(err)?;
    let shown: Vec<&BarGroup> = bars.groups.iter().filter(|g| g.values.iter().any(Option::is_some)).collect();
    let width = 0.9 / shown.len().max(1) as f64;
    for (k, group) in shown.iter().enumerate() {
        let colour = group.colour;
        let left = |i: usize| i as f64 + 0.05 + k as f64 * width;
        let values: Vec<(usize, f64)> = group.values.iter().enumerate().filter_map(|(i, v)| v.map(|v| (i, v))).collect();
        chart
            .draw_series(values.iter().map(|&(i, v)| Rectangle::new([(left(i), 0.0), (left(i) + 0.92 * width, v)], colour.filled())))
            .map_err(err)?
            .label(group.label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 16, y + 6)], colour.filled()));
        let text = ("sans-serif", 11).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Bottom));
        chart
            .draw_series(values.iter().map(|&(i, v)| Text::new(format!("{v:.4}"), (left(i) + 0.46 * width, v), text.clone())))
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(err)
}

/// The data's extent, padded; `[0, …]` on y when all values are non-negative,
/// since J5 and Tγ are magnitudes and their zero is meaningful.
fn extent(xy: &Xy) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let points = xy
        .series
        .iter()
        .flat_map(|s| s.segments.iter().flatten().copied())
        .chain(xy.marks.iter().map(|m| m.at))
        .chain(xy.vline.iter().map(|(x, _)| (*x, f64::NAN)));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (x, y) in points {
        if x.is_finite() {
            (x0, x1) = (x0.min(x), x1.max(x));
        }
        if y.is_finite() {
            (y0, y1) = (y0.min(y), y1.max(y));
        }
    }
    if !(x0.is_finite() && x1.is_finite()) {
        (x0, x1) = (0.0, 1.0);
    }
    if !(y0.is_finite() && y1.is_finite()) {
        (y0, y1) = (0.0, 1.0);
    }
    let xspan = if x1 > x0 { x1 - x0 } else { x0.abs().max(1e-3) * 0.2 };
    let yspan = if y1 > y0 { y1 - y0 } else { y0.abs().max(1e-3) * 0.2 };
    let ylo = if y0 >= 0.0 { 0.0 } else { y0 - 0.05 * yspan };
    // Room at the top for the legend, so that it covers no data: its share
    // of the plot's height, from its rows (about 20 px each of about 560).
    let rows = (xy.series.len() + xy.marks.len()) as f64;
    let share = ((rows * 20.0 + 40.0) / 560.0).clamp(0.1, 0.6);
    let yhi = y1 + (y1 - ylo).max(yspan) * share / (1.0 - share);
    (x0 - 0.06 * xspan..x1 + (0.06 + xy.right_room) * xspan, ylo..yhi)
}

fn draw_xy<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, caption: &str, xy: &Xy) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (xr, yr) = extent(xy);
    let (xd, yd) = (decimals(xr.end - xr.start), decimals(yr.end - yr.start));
    let (ylo, yhi) = (yr.start, yr.end);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(xr, yr)
        .map_err(err)?;
    let xfmt = |v: &f64| format!("{v:.xd$}");
    let yfmt = |v: &f64| format!("{v:.yd$}");
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .x_desc(xy.x_desc.as_str())
        .y_desc(xy.y_desc.as_str())
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(err)?;

    // Guides first, so the curves are drawn over them.
    let guide_style = ShapeStyle { color: GUIDE.to_rgba(), filled: false, stroke_width: 1 };
    let small = ("sans-serif", 12).into_font().color(&GUIDE).pos(Pos::new(HPos::Left, VPos::Center));
    for g in &xy.guides {
        if g.points.len() > 1 {
            chart.draw_series(DashedLineSeries::new(g.points.clone(), 2, 4, guide_style)).map_err(err)?;
        }
        if let Some(&end) = g.points.last() {
            chart.draw_series(std::iter::once(EmptyElement::at(end) + Text::new(g.label.clone(), (16, 0), small.clone()))).map_err(err)?;
        }
    }
    if let Some((x, label)) = &xy.vline {
        let style = ShapeStyle { color: BLACK.to_rgba(), filled: false, stroke_width: 1 };
        chart.draw_series(DashedLineSeries::new(vec![(*x, ylo), (*x, yhi)], 8, 6, style)).map_err(err)?;
        let text = ("sans-serif", 13).into_font().color(&BLACK).pos(Pos::new(HPos::Right, VPos::Top));
        chart.draw_series(std::iter::once(EmptyElement::at((*x, yhi)) + Text::new(label.clone(), (-6, 6), text))).map_err(err)?;
    }

    for s in &xy.series {
        let colour = s.colour;
        let style = ShapeStyle { color: colour.to_rgba(), filled: false, stroke_width: 2 };
        let marker = if s.dashed { colour.stroke_width(2) } else { colour.filled() };
        for (k, seg) in s.segments.iter().enumerate() {
            let anno = if s.dashed {
                chart.draw_series(DashedLineSeries::new(seg.clone(), 10, 6, style)).map_err(err)?
            } else {
                chart.draw_series(LineSeries::new(seg.clone(), style)).map_err(err)?
            };
            if k == 0 {
                let (dashed, markers) = (s.dashed, s.markers);
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    let gap = if dashed { (8, 14) } else { (11, 11) };
                    let m = if markers { marker } else { ShapeStyle { color: TRANSPARENT, filled: true, stroke_width: 0 } };
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (gap.0, 0)], style)
                        + PathElement::new(vec![(gap.1, 0), (22, 0)], style)
                        + Circle::new((11, 0), 4, m)
                });
            }
            if s.markers {
                chart.draw_series(seg.iter().map(|&p| Circle::new(p, 4, marker))).map_err(err)?;
            }
        }
    }
    for m in &xy.marks {
        let style = m.colour.stroke_width(3);
        chart
            .draw_series(std::iter::once(Circle::new(m.at, 11, style)))
            .map_err(err)?
            .label(m.label.as_str())
            .legend(move |(x, y)| Circle::new((x + 11, y), 6, style));
    }
    chart
        .configure_series_labels()
        .position(xy.legend.clone())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(err)
}

/// Writes `<stem>.png` (via `<stem>.png.partial.png`, which plotters'
/// bitmap backend needs to recognise the format, then a rename) and
/// `<stem>.svg` (atomically), so an interrupted run leaves no half-drawn file.
fn write_figure(fig: &Figure, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let png = dir.join(format!("{}.png", fig.stem));
    let svg = dir.join(format!("{}.svg", fig.stem));
    let tmp = dir.join(format!("{}.png.partial.png", fig.stem));
    let fail = |path: &Path, message: String| FigureError { path: path.to_path_buf(), message };
    if let Err(e) = render(BitMapBackend::new(&tmp, SIZE).into_drawing_area(), fig) {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(&png, e));
    }
    std::fs::rename(&tmp, &png).map_err(|e| fail(&png, format!("cannot rename {}: {e}", tmp.display())))?;
    let mut text = String::new();
    render(SVGBackend::with_string(&mut text, SIZE).into_drawing_area(), fig).map_err(|e| fail(&svg, e))?;
    crate::run::write_atomically(&svg, |w| std::io::Write::write_all(w, text.as_bytes())).map_err(|e| fail(&svg, e.source))?;
    Ok(vec![png, svg])
}

/// Writes every figure the reproduction has data for into `dir` (created if
/// need be): `fig4.png`, `fig4.svg`, `fig5.png`, … in the paper's order.
/// Returns the files written, PNG before SVG for each figure.
pub fn write_figures(r: &Reproduction, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    crate::plot::ensure_font().map_err(|e| FigureError { path: dir.to_path_buf(), message: e.0 })?;
    std::fs::create_dir_all(dir).map_err(|e| FigureError { path: dir.to_path_buf(), message: format!("cannot create the directory: {e}") })?;
    let mut written = Vec::new();
    for fig in figures(r) {
        written.extend(write_figure(&fig, dir)?);
    }
    Ok(written)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::reproduce::data::{LayoutResult, SpeedCurve, TradeoffCurve, TradeoffPoint};

    /// Layout J5 of a hand-made track, in the paper's order Ly1..Ly6.
    const J5: [f64; 6] = [0.1300, 0.1180, 0.1300, 0.0920, 0.1280, 0.0740];

    fn study(name: &str, scale: f64) -> TrackStudy {
        let values = |ly: &str| -> Vec<(String, Option<f64>)> {
            match ly {
                "Ly1" => vec![("csy".into(), Some(1.51e4))],
                "Ly2" => vec![("csy".into(), Some(1.37e4)), ("bsyp".into(), Some(8.93e3))],
                "Ly3" => vec![("ksy".into(), None), ("csy".into(), Some(1.51e4))],
                _ => vec![("ksy".into(), Some(4.2e5)), ("csy".into(), Some(3.8e4)), ("bsyp".into(), Some(7.7e3))],
            }
        };
        let table = LAYOUTS
            .iter()
            .zip(J5)
            .map(|(ly, j)| LayoutResult {
                lateral: ly.to_string(),
                longitudinal: "Lx1".into(),
                j5: j * scale,
                reduction_percent: 100.0 * (1.0 - j / J5[0]),
                values: values(ly),
                evaluations: 400,
                seconds: 1.5,
                stable_speeds: vec![(1.0, 48.5)],
                constraint: None,
            })
            .collect();
        let speed_sweep = LAYOUTS
            .iter()
            .zip(J5)
            .map(|(ly, j)| SpeedCurve {
                lateral: ly.to_string(),
                // Ly6 unstable at 3 m/s, to exercise the broken line.
                points: (1..=35)
                    .step_by(2)
                    .map(|v| (v as f64, if *ly == "Ly6" && v == 3 { None } else { Some(scale * j * (v as f64 / 31.0).sqrt()) }))
                    .collect(),
            })
            .collect();
        let curves: [(&str, &str, f64, f64); 9] = [
            ("Ly1", "Lx1", 1.0, 1.0),
            ("Ly2", "Lx1", 1.0, 0.9),
            ("Ly4", "Lx1", 1.0, 0.7),
            ("Ly6", "Lx1", 1.0, 0.58),
            ("Ly1", "Lx2", 1.0, 0.8),
            ("Ly2", "Lx2", 1.0, 0.66),
            ("Ly6", "Lx2", 1.0, 0.52),
            ("Ly1", "Lx1", 0.5, 1.05),
            ("Ly2", "Lx1", 0.5, 0.95),
        ];
        let tradeoffs = curves
            .iter()
            .map(|&(lat, long, creep, gain)| TradeoffCurve {
                lateral: lat.into(),
                longitudinal: long.into(),
                creep_factor: creep,
                points: [1e6, 2e6, 3e6]
                    .iter()
                    .map(|&kx| TradeoffPoint {
                        kx,
                        j5: scale * gain * 0.13 / (kx / 1e6).powf(0.25),
                        tgamma: 3.2 * (kx / 1e6).powi(2) * if creep < 1.0 { 1.6 } else { 1.0 },
                        values: vec![("csy".into(), Some(1.5e4))],
                        stable_speeds: vec![(1.0, 60.0)],
                    })
                    .collect(),
            })
            .collect();
        TrackStudy {
            track: name.into(),
            spectrum: "Erri { a: 4.18e-7 }".into(),
            paper_j5: 0.13 * scale,
            stable_table: Vec::new(),
            table,
            speed_sweep,
            tradeoffs,
            infeasible: Vec::new(),
            cross_check: Some((0.13 * scale, 0.1296 * scale)),
            gap: None,
        }
    }

    /// A hand-made reproduction with every table, sweep and curve.
    pub(crate) fn sample() -> Reproduction {
        let mut t160 = study("track160", 0.84);
        t160.cross_check = None;
        Reproduction { tracks: vec![study("track110", 1.0), t160], quick: false, speed: 31.0, seconds: 754.0 }
    }

    fn names(files: &[PathBuf]) -> Vec<String> {
        files.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect()
    }

    fn check_files(files: &[PathBuf]) {
        for f in files {
            let bytes = std::fs::read(f).unwrap();
            assert!(!bytes.is_empty(), "{} is empty", f.display());
            match f.extension().unwrap().to_str().unwrap() {
                "png" => assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", f.display()),
                "svg" => assert!(String::from_utf8(bytes).unwrap().contains("<svg"), "{} is not an SVG", f.display()),
                other => panic!("unexpected file type {other}"),
            }
        }
    }

    #[test]
    fn every_figure_is_written_as_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("figures");
        let files = write_figures(&sample(), &out).unwrap();
        let expected: Vec<String> =
            ["fig4", "fig5", "fig8", "fig9", "fig10", "fig11"].iter().flat_map(|s| [format!("{s}.png"), format!("{s}.svg")]).collect();
        assert_eq!(names(&files), expected);
        check_files(&files);
        // Nothing half-written is left behind.
        let left: Vec<String> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert!(left.iter().all(|n| !n.contains("partial")), "{left:?}");
        // The SVG carries the axes' SI units and the panel captions.
        let svg = std::fs::read_to_string(out.join("fig8.svg")).unwrap();
        for text in ["(a) Track110", "(b) Track160", "[m/s²]", "Tγ [N]"] {
            assert!(svg.contains(text), "fig8.svg lacks {text}");
        }
    }

    #[test]
    fn missing_curves_are_left_out_not_fatal() {
        // A quick run with only the baseline curve on one track and no trade-offs on the other.
        let mut r = sample();
        r.tracks[0].tradeoffs.retain(|c| c.lateral == "Ly1" && c.longitudinal == "Lx1" && c.creep_factor == 1.0);
        r.tracks[1].tradeoffs.clear();
        r.tracks[1].speed_sweep.clear();
        let dir = tempfile::tempdir().unwrap();
        let files = write_figures(&r, dir.path()).unwrap();
        assert_eq!(names(&files).len(), 12, "each figure still has the baseline curve");
        check_files(&files);
        let fig8 = figures(&r).into_iter().find(|f| f.stem == "fig8").unwrap();
        assert!(matches!(fig8.panels[1].content, Content::Empty(_)));
        match &fig8.panels[0].content {
            Content::Xy(xy) => {
                assert_eq!(xy.series.len(), 1);
                // Only the red circle's curve exists; the green one's does not.
                assert_eq!(xy.marks.len(), 1);
            }
            other => panic!("{other:?}"),
        }

        // No trade-offs at all: Figs. 8–11 are not written.
        for t in &mut r.tracks {
            t.tradeoffs.clear();
        }
        let dir = tempfile::tempdir().unwrap();
        let files = write_figures(&r, dir.path()).unwrap();
        assert_eq!(names(&files), ["fig4.png", "fig4.svg", "fig5.png", "fig5.svg"]);
        check_files(&files);

        // Nothing at all: nothing written, no error.
        let empty = Reproduction { tracks: vec![], quick: true, speed: 31.0, seconds: 0.0 };
        assert!(write_figures(&empty, dir.path()).unwrap().is_empty());
    }

    #[test]
    fn fig8_joins_equal_kx_across_layouts_and_marks_the_papers_examples() {
        let r = sample();
        let fig8 = tradeoff_figure(&r, &TRADEOFFS[0]);
        let Content::Xy(xy) = &fig8.panels[0].content else { panic!("fig8 (a) has no curves") };
        let labels: Vec<&str> = xy.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, ["Ly1, Lx1", "Ly2, Lx1", "Ly4, Lx1", "Ly6, Lx1"]);
        assert!(xy.series.iter().all(|s| !s.dashed && s.markers));
        // One dotted line per Kx through the four curves; Tγ is the same on each, so it is horizontal.
        assert_eq!(xy.guides.len(), 3);
        for g in &xy.guides {
            assert_eq!(g.points.len(), 4);
            assert!(g.points.iter().all(|p| p.1 == g.points[0].1));
            assert!(g.points.windows(2).all(|w| w[0].0 <= w[1].0), "sorted by J5");
        }
        assert_eq!(xy.guides[0].label, "Kx = 1.0×10⁶");
        // The red circle at Ly1, Kx = 2e6 and the green at Ly6, Kx = 1e6.
        let ly1 = tradeoff(&r.tracks[0], "Ly1", "Lx1", 1.0).unwrap();
        let ly6 = tradeoff(&r.tracks[0], "Ly6", "Lx1", 1.0).unwrap();
        assert_eq!(xy.marks[0].at, (ly1.points[1].j5, ly1.points[1].tgamma));
        assert_eq!(xy.marks[0].colour, BEFORE);
        assert_eq!(xy.marks[1].at, (ly6.points[0].j5, ly6.points[0].tgamma));
        assert_eq!(xy.marks[1].colour, AFTER);
    }

    #[test]
    fn fig11_separates_creep_levels() {
        let fig11 = tradeoff_figure(&sample(), &TRADEOFFS[3]);
        let Content::Xy(xy) = &fig11.panels[1].content else { panic!("fig11 (b) has no curves") };
        let labels: Vec<&str> = xy.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, ["Ly1, Lx1, full creep", "Ly2, Lx1, full creep", "Ly1, Lx1, half creep", "Ly2, Lx1, half creep"]);
        assert_eq!(xy.series.iter().map(|s| s.dashed).collect::<Vec<_>>(), [false, false, true, true]);
        // Equal Kx is joined within a creep level only: 3 Kx × 2 levels, 2 curves each.
        assert_eq!(xy.guides.len(), 6);
        assert!(xy.guides.iter().all(|g| g.points.len() == 2 && g.points[0].1 == g.points[1].1));
        assert!(xy.marks.is_empty());
    }

    #[test]
    fn fig4_puts_the_papers_bars_beside_ours() {
        let fig4 = fig4(&sample());
        let Content::Bars(b) = &fig4.panels[0].content else { panic!("fig4 (a) has no bars") };
        assert_eq!(b.categories, LAYOUTS.map(String::from));
        assert_eq!(b.groups.len(), 2);
        assert_eq!(b.groups[0].values, J5.map(Some));
        assert_eq!(b.groups[1].label, "paper, Table 2 (real track)");
        assert_eq!(b.groups[1].values[5], Some(0.0753));
        let Content::Bars(b) = &fig4.panels[1].content else { panic!("fig4 (b) has no bars") };
        assert_eq!(b.groups[1].values[0], Some(0.1091));
    }

    #[test]
    fn fig5_breaks_lines_at_unstable_speeds_and_marks_the_operating_speed() {
        let fig5 = fig5(&sample());
        let Content::Xy(xy) = &fig5.panels[0].content else { panic!("fig5 (a) has no curves") };
        assert_eq!(xy.series.len(), 6);
        assert_eq!(xy.series[5].segments.len(), 2, "Ly6 is unstable at 3 m/s");
        assert_eq!(xy.series[5].segments[0], vec![(1.0, 0.074 * (1.0f64 / 31.0).sqrt())]);
        assert_eq!(xy.vline.as_ref().unwrap().0, 31.0);
    }

    #[test]
    fn pieces_and_clipping() {
        assert_eq!(pieces(&[(1.0, Some(1.0)), (2.0, None), (3.0, Some(3.0)), (4.0, Some(f64::NAN)), (5.0, Some(5.0))]), vec![
            vec![(1.0, 1.0)],
            vec![(3.0, 3.0)],
            vec![(5.0, 5.0)]
        ]);
        // A peak above the cap is cut at the crossings, linearly interpolated.
        let clipped = clip_above(&[vec![(0.0, 1.0), (1.0, 5.0), (2.0, 1.0)]], 3.0);
        assert_eq!(clipped, vec![vec![(0.0, 1.0), (0.5, 3.0)], vec![(1.5, 3.0), (2.0, 1.0)]]);
        // Starting above the cap.
        assert_eq!(clip_above(&[vec![(0.0, 5.0), (1.0, 1.0)]], 3.0), vec![vec![(0.5, 3.0), (1.0, 1.0)]]);
    }

    #[test]
    fn curves_are_selected_by_layouts_and_creep() {
        let r = sample();
        let t = &r.tracks[0];
        assert_eq!(tradeoff(t, "Ly1", "Lx1", 0.5).unwrap().creep_factor, 0.5);
        assert_eq!(tradeoff(t, "Ly1", "Lx2", 1.0).unwrap().longitudinal, "Lx2");
        assert!(tradeoff(t, "Ly4", "Lx2", 1.0).is_none());
        let c = tradeoff(t, "Ly1", "Lx1", 1.0).unwrap();
        assert_eq!(point_at(c, 2e6 * (1.0 + 1e-9)).unwrap().kx, 2e6);
        assert!(point_at(c, 2.5e6).is_none());
        assert_eq!(track_title("track110"), "Track110");
        assert_eq!(decimals(0.14), 2);
        assert_eq!(decimals(0.03), 3);
        assert_eq!(decimals(60.0), 0);
    }
}
