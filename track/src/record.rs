//! A distance-indexed lateral alignment record, its interpolation, and its
//! CSV form (TRACK.md, "Record files").
//!
//! Railway tools exchange irregularity as ASCII columns with the unit in the
//! header. Units are never guessed: a millimetre file read as metres would
//! be a thousandfold error that no later check can see, so a header without
//! a unit is refused with the list of headers that are accepted.

use std::fmt;
use std::io::{self, Write};
use std::path::Path;

/// Lateral alignment `lateral[i]` [m] at `distance[i]` [m] along the track;
/// distance strictly increasing, at least two points, all values finite.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackRecord {
    distance: Vec<f64>,
    lateral: Vec<f64>,
    /// The sample spacing when the distances are uniform (direct indexing
    /// instead of a binary search: the run engine samples every step).
    spacing: Option<f64>,
}

impl TrackRecord {
    /// Checks the invariants; distance and lateral in metres.
    pub fn new(distance: Vec<f64>, lateral: Vec<f64>) -> Result<TrackRecord, InvalidRecord> {
        if distance.len() != lateral.len() {
            return Err(InvalidRecord::LengthMismatch { distance: distance.len(), lateral: lateral.len() });
        }
        if distance.len() < 2 {
            return Err(InvalidRecord::TooFewPoints(distance.len()));
        }
        for (i, (&x, &y)) in distance.iter().zip(&lateral).enumerate() {
            if !x.is_finite() || !y.is_finite() {
                return Err(InvalidRecord::NotFinite { index: i });
            }
            if i > 0 && x <= distance[i - 1] {
                return Err(InvalidRecord::NotIncreasing { index: i });
            }
        }
        Ok(TrackRecord::from_checked(distance, lateral))
    }

    /// Builds a record whose invariants the caller has already checked.
    pub(crate) fn from_checked(distance: Vec<f64>, lateral: Vec<f64>) -> TrackRecord {
        let spacing = uniform_spacing(&distance);
        TrackRecord { distance, lateral, spacing }
    }

    /// Distances [m].
    pub fn distance(&self) -> &[f64] {
        &self.distance
    }

    /// Lateral alignment [m].
    pub fn lateral(&self) -> &[f64] {
        &self.lateral
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.distance.len()
    }

    /// Always false: a record has at least two points.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// `(first, last)` distance [m].
    pub fn span(&self) -> (f64, f64) {
        (self.distance[0], self.distance[self.distance.len() - 1])
    }

    /// `(distance, lateral)`.
    pub fn into_parts(self) -> (Vec<f64>, Vec<f64>) {
        (self.distance, self.lateral)
    }

    /// Whether the last point repeats the first (to 1e-12 of the largest
    /// value): true of records synthesised with one line per `1/L`, whose
    /// waves all fit the length a whole number of times.
    pub fn is_periodic(&self) -> bool {
        let scale = self.lateral.iter().fold(0.0_f64, |m, y| m.max(y.abs()));
        (self.lateral[0] - self.lateral[self.lateral.len() - 1]).abs() <= 1e-12 * scale
    }

    /// Lateral alignment at distance `x` [m], linearly interpolated. Outside
    /// the record the end values hold: the track before and after is taken
    /// as straight at the alignment where the record starts and stops (so
    /// the rear wheelset, `2 l_wx` behind, sees the first value until it
    /// reaches the record). A NaN distance gives NaN.
    pub fn lateral_at(&self, x: f64) -> f64 {
        let (d, y) = (&self.distance, &self.lateral);
        let n = d.len();
        if x.is_nan() {
            return f64::NAN;
        }
        if x <= d[0] {
            return y[0];
        }
        if x >= d[n - 1] {
            return y[n - 1];
        }
        let i = self.segment(x);
        let t = (x - d[i]) / (d[i + 1] - d[i]);
        y[i] + t * (y[i + 1] - y[i])
    }

    /// As [`TrackRecord::lateral_at`], with the record repeated end to end
    /// (period `last − first` distance). Meant for periodic records
    /// ([`TrackRecord::is_periodic`]), where the rear wheelset then sees
    /// exactly the front's track delayed, from the first step.
    pub fn lateral_at_wrapped(&self, x: f64) -> f64 {
        self.lateral_at(self.wrap(x))
    }

    /// `x` moved into the first period, `first + (x − first) mod (last − first)`;
    /// within it the remainder is `x − first` itself, exactly, so the call to
    /// `fmod` (a tenth of a signal's cost per step) is skipped there.
    fn wrap(&self, x: f64) -> f64 {
        let (first, last) = self.span();
        let (offset, period) = (x - first, last - first);
        first + if (0.0..period).contains(&offset) { offset } else { offset.rem_euclid(period) }
    }

    /// The slope `d lateral / d x` at `x` [1]: the segment's from `x` on
    /// (right-sided at a knot, as a master extrapolating forward needs); 0
    /// outside the record, where [`TrackRecord::lateral_at`] holds.
    pub fn lateral_slope_at(&self, x: f64) -> f64 {
        let (d, y) = (&self.distance, &self.lateral);
        let n = d.len();
        if x.is_nan() {
            return f64::NAN;
        }
        if x < d[0] || x >= d[n - 1] {
            return 0.0;
        }
        let i = if x == d[0] { 0 } else { self.segment(x) };
        (y[i + 1] - y[i]) / (d[i + 1] - d[i])
    }

    /// [`TrackRecord::lateral_slope_at`] with the record repeated end to end.
    pub fn lateral_slope_at_wrapped(&self, x: f64) -> f64 {
        self.lateral_slope_at(self.wrap(x))
    }

    /// Index `i` with `d[i] ≤ x < d[i+1]`, for `d[0] < x < d[n-1]`.
    fn segment(&self, x: f64) -> usize {
        let d = &self.distance;
        let last = d.len() - 2;
        match self.spacing {
            Some(h) => {
                let mut i = (((x - d[0]) / h) as usize).min(last);
                // The spacing is uniform only to rounding: step once either way.
                if x < d[i] {
                    i -= 1;
                } else if i < last && x >= d[i + 1] {
                    i += 1;
                }
                i
            }
            None => (d.partition_point(|&di| di <= x) - 1).min(last),
        }
    }

    /// Writes `distance [m],lateral [m]` and one row per point, each number
    /// in Rust's shortest round-trip form (reading it back is exact).
    pub fn write_csv_to(&self, mut out: impl Write) -> io::Result<()> {
        writeln!(out, "distance [m],lateral [m]")?;
        for (x, y) in self.distance.iter().zip(&self.lateral) {
            writeln!(out, "{x},{y}")?;
        }
        out.flush()
    }

    /// The CSV as a string.
    pub fn to_csv_string(&self) -> String {
        let mut buf = Vec::new();
        self.write_csv_to(&mut buf).expect("writing to memory cannot fail");
        String::from_utf8(buf).expect("the CSV is ASCII")
    }

    /// Writes the CSV file at `path`.
    pub fn write_csv(&self, path: &Path) -> Result<(), RecordError> {
        let io_error = |source| RecordError::Io { file: path.display().to_string(), source };
        let file = std::fs::File::create(path).map_err(io_error)?;
        self.write_csv_to(io::BufWriter::new(file)).map_err(io_error)
    }

    /// Reads a CSV file (see [`TrackRecord::parse_csv`]).
    pub fn read_csv(path: &Path) -> Result<TrackRecord, RecordError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| RecordError::Io { file: file.clone(), source })?;
        TrackRecord::parse_csv(&text, &file)
    }

    /// Parses CSV text; `file` names it in errors.
    ///
    /// - Blank lines and lines starting with `#` are skipped anywhere.
    /// - The first other line is the header: comma-separated column names,
    ///   each with its unit as `name [unit]`, `name (unit)` or `name_unit`.
    ///   Distance: `distance`, `chainage` or `position`, in `m` or `km`;
    ///   lateral: `lateral`, `alignment` or `lateral alignment`, in `m` or `mm`.
    ///   Other columns (vertical, gauge, cant, …) are not read; [`TrackRecord::parse_csv_reporting`] names them.
    /// - Every row has as many cells as the header; distance and lateral are
    ///   finite numbers and distance strictly increases; at least two rows.
    pub fn parse_csv(text: &str, file: &str) -> Result<TrackRecord, RecordError> {
        TrackRecord::parse_csv_reporting(text, file).map(|(r, _)| r)
    }

    /// As [`TrackRecord::parse_csv`], also returning the header cells of
    /// the columns it did not read (so that a caller can name them).
    pub fn parse_csv_reporting(text: &str, file: &str) -> Result<(TrackRecord, Vec<String>), RecordError> {
        let (columns, rows) = data_rows(text, file, &Quantity::LATERAL)?;
        let lateral_col = columns
            .get(Quantity::Lateral)
            .ok_or_else(|| RecordError::MissingColumn { file: file.to_string(), line: columns.line, quantity: Quantity::Lateral })?;
        let distance = read_distance(&columns, &rows, file)?;
        let lateral = rows.iter().map(|(line, cells)| lateral_col.value(cells, *line, file)).collect::<Result<Vec<f64>, _>>()?;
        Ok((TrackRecord::from_checked(distance, lateral), columns.unused))
    }

    /// Reads a CSV file as [`TrackRecord::parse_csv_reporting`] does.
    pub fn read_csv_reporting(path: &Path) -> Result<(TrackRecord, Vec<String>), RecordError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| RecordError::Io { file: file.clone(), source })?;
        TrackRecord::parse_csv_reporting(&text, &file)
    }
}

/// `Some(h)` when `d[i] = d[0] + i h` to rounding for every `i`.
fn uniform_spacing(d: &[f64]) -> Option<f64> {
    let n = d.len();
    let h = (d[n - 1] - d[0]) / (n - 1) as f64;
    let tolerance = 1e-9 * h;
    d.iter().enumerate().all(|(i, &x)| (x - (d[0] + i as f64 * h)).abs() <= tolerance).then_some(h)
}

/// The quantities a record's columns can give: distance and lateral
/// alignment (every record), and a line's geometry (curvature or radius,
/// cant) for records read as a whole line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Distance,
    Lateral,
    Curvature,
    Radius,
    Cant,
}

impl Quantity {
    const ALL: [Quantity; 5] = [Quantity::Distance, Quantity::Lateral, Quantity::Curvature, Quantity::Radius, Quantity::Cant];
    /// What a lateral-only record reads; other columns are reported unused.
    const LATERAL: [Quantity; 2] = [Quantity::Distance, Quantity::Lateral];

    /// Column names accepted for the quantity (compared after lower-casing
    /// and turning spaces and hyphens into underscores).
    fn names(self) -> &'static [&'static str] {
        match self {
            Quantity::Distance => &["distance", "chainage", "position"],
            Quantity::Lateral => &["lateral", "alignment", "lateral_alignment"],
            Quantity::Curvature => &["curvature"],
            Quantity::Radius => &["radius"],
            Quantity::Cant => &["cant", "superelevation"],
        }
    }

    /// Accepted units and their factor to SI (metres, 1/m, rad; a cant in
    /// mm is a height, converted over the rail base by the line reader).
    fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Quantity::Distance => &[("m", 1.0), ("km", 1e3)],
            Quantity::Lateral => &[("m", 1.0), ("mm", 1e-3)],
            Quantity::Curvature => &[("1/m", 1.0), ("1/km", 1e-3)],
            Quantity::Radius => &[("m", 1.0), ("km", 1e3)],
            // mm: a height, divided by 1000 and converted over the rail base by the line reader.
            Quantity::Cant => &[("rad", 1.0), ("mrad", 1e-3), ("mm", 1.0)],
        }
    }

    fn unit_list(self) -> String {
        self.units().iter().map(|(u, _)| *u).collect::<Vec<_>>().join(" or ")
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::Distance => "distance",
            Quantity::Lateral => "lateral",
            Quantity::Curvature => "curvature",
            Quantity::Radius => "radius",
            Quantity::Cant => "cant",
        })
    }
}

/// Which header a cell belongs to, for error messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnRef {
    /// 1-based column number.
    pub index: usize,
    /// The header cell as written.
    pub header: String,
}

impl fmt::Display for ColumnRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "column {} ('{}')", self.index, self.header)
    }
}

/// One recognised column: where it is and its factor to SI.
struct Column {
    index: usize,
    header: String,
    factor: f64,
    /// A cant given as a height (mm), not an angle.
    height: bool,
}

impl Column {
    fn cell_ref(&self) -> ColumnRef {
        ColumnRef { index: self.index + 1, header: self.header.clone() }
    }

    /// The cell of this column in SI: a finite number.
    fn value(&self, cells: &[&str], line: usize, file: &str) -> Result<f64, RecordError> {
        let cell = cells[self.index];
        let v: f64 = cell.parse().map_err(|_| RecordError::NotANumber {
            file: file.to_string(),
            line,
            column: self.cell_ref(),
            cell: cell.to_string(),
        })?;
        if !v.is_finite() {
            return Err(RecordError::NotFinite {
                file: file.to_string(),
                line,
                column: self.cell_ref(),
                cell: cell.to_string(),
            });
        }
        Ok(v * self.factor)
    }
}

/// The header, resolved.
struct Columns {
    count: usize,
    /// By `Quantity as usize`.
    found: [Option<Column>; 5],
    /// Header cells of the columns not read, as written.
    unused: Vec<String>,
    /// The header's line number.
    line: usize,
}

impl Columns {
    /// The columns of `wanted` quantities; distance is required, the caller checks the rest.
    fn parse(header: &str, line: usize, file: &str, wanted: &[Quantity]) -> Result<Columns, RecordError> {
        if header.contains(';') && !header.contains(',') {
            // A spreadsheet's export in a decimal-comma locale: say so rather than "no distance column".
            let column = ColumnRef { index: 1, header: header.trim().to_string() };
            let message = "the file is `;`-separated; railsim reads comma-separated CSV with a decimal point (`0.5`, not `0,5`): export it with `,` between columns".to_string();
            return Err(RecordError::Invalid { file: file.to_string(), line, column, message });
        }
        let cells: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut found: [Option<Column>; 5] = Default::default();
        let mut unused = Vec::new();
        for (index, raw) in cells.iter().enumerate() {
            let column = ColumnRef { index: index + 1, header: raw.to_string() };
            let Some((quantity, unit)) = classify(raw).filter(|(q, _)| wanted.contains(q)) else {
                unused.push(raw.to_string());
                continue;
            };
            let slot = &mut found[quantity as usize];
            if let Some(first) = slot {
                return Err(RecordError::DuplicateColumn {
                    file: file.to_string(),
                    line,
                    quantity,
                    first: first.cell_ref(),
                    second: column,
                });
            }
            let Some(unit) = unit else {
                return Err(RecordError::MissingUnit { file: file.to_string(), line, column, quantity });
            };
            let Some(&(_, factor)) = quantity.units().iter().find(|(u, _)| *u == unit) else {
                return Err(RecordError::UnknownUnit { file: file.to_string(), line, column, quantity, unit });
            };
            *slot = Some(Column { index, header: raw.to_string(), factor, height: quantity == Quantity::Cant && unit == "mm" });
        }
        if found[Quantity::Distance as usize].is_none() {
            return Err(RecordError::MissingColumn { file: file.to_string(), line, quantity: Quantity::Distance });
        }
        if let (Some(a), Some(b)) = (&found[Quantity::Curvature as usize], &found[Quantity::Radius as usize]) {
            return Err(RecordError::DuplicateColumn { file: file.to_string(), line, quantity: Quantity::Curvature, first: a.cell_ref(), second: b.cell_ref() });
        }
        Ok(Columns { count: cells.len(), found, unused, line })
    }

    fn get(&self, q: Quantity) -> Option<&Column> {
        self.found[q as usize].as_ref()
    }
}

/// One data row: its line number and cells.
type Row<'a> = (usize, Vec<&'a str>);

/// The data rows of a CSV text after its header, each with the header's
/// cell count; comments and blank lines skipped.
fn data_rows<'a>(text: &'a str, file: &'a str, wanted: &[Quantity]) -> Result<(Columns, Vec<Row<'a>>), RecordError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_start_matches('\u{feff}').trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or_else(|| RecordError::Empty { file: file.to_string() })?;
    let columns = Columns::parse(header, header_line, file, wanted)?;
    let mut rows = Vec::new();
    for (line, row) in lines {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != columns.count {
            return Err(RecordError::ColumnCount { file: file.to_string(), line, expected: columns.count, found: cells.len() });
        }
        rows.push((line, cells));
    }
    Ok((columns, rows))
}

/// Strictly increasing distances, at least two rows.
fn read_distance(columns: &Columns, rows: &[Row], file: &str) -> Result<Vec<f64>, RecordError> {
    let col = columns.get(Quantity::Distance).expect("distance is required");
    let mut distance: Vec<f64> = Vec::with_capacity(rows.len());
    for (line, cells) in rows {
        let x = col.value(cells, *line, file)?;
        if let Some(&previous) = distance.last() {
            if x <= previous {
                return Err(RecordError::NotIncreasing { file: file.to_string(), line: *line, column: col.cell_ref(), previous, value: x });
            }
        }
        distance.push(x);
    }
    if distance.len() < 2 {
        return Err(RecordError::TooFewRows { file: file.to_string(), rows: distance.len() });
    }
    Ok(distance)
}

/// A record read as a whole line: distance and any of lateral alignment,
/// curvature (from a curvature or a radius column) and cant, all in SI and
/// in the FMU's signs (curvature `1/R`, `R > 0` a curve whose outside is
/// `+y`; cant positive raising the `+y` rail). In the file, as in a JSON
/// line, the cant is the outer rail's superelevation, a magnitude: its sign
/// here is the curvature's.
#[derive(Debug, Clone, PartialEq)]
pub struct LineRecord {
    pub distance: Vec<f64>,
    pub lateral: Option<Vec<f64>>,
    pub curvature: Option<Vec<f64>>,
    pub cant: Option<Vec<f64>>,
    /// Header cells of the columns not read.
    pub unused: Vec<String>,
}

impl LineRecord {
    /// Reads a CSV file (see [`LineRecord::parse_csv`]).
    pub fn read_csv(path: &Path, cant_base: f64) -> Result<LineRecord, RecordError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| RecordError::Io { file: file.clone(), source })?;
        LineRecord::parse_csv(&text, &file, cant_base)
    }

    /// As [`TrackRecord::parse_csv`], with the geometry columns too:
    /// `curvature [1/m]` (or `1/km`), or `radius [m]` (or `km`; `inf` or a
    /// blank cell for straight track, never 0), and `cant [rad]` (`mrad`),
    /// or `cant [mm]`, a height over the rail base `cant_base` [m]
    /// (`θ = asin(h/b)`, sign kept). At least one of lateral, curvature or
    /// radius, and cant.
    pub fn parse_csv(text: &str, file: &str, cant_base: f64) -> Result<LineRecord, RecordError> {
        let (columns, rows) = data_rows(text, file, &Quantity::ALL)?;
        if [Quantity::Lateral, Quantity::Curvature, Quantity::Radius, Quantity::Cant].iter().all(|q| columns.get(*q).is_none()) {
            return Err(RecordError::MissingColumn { file: file.to_string(), line: columns.line, quantity: Quantity::Lateral });
        }
        let distance = read_distance(&columns, &rows, file)?;
        let read = |q: Quantity, convert: &dyn Fn(f64, &Column, usize) -> Result<f64, RecordError>| -> Result<Option<Vec<f64>>, RecordError> {
            let Some(col) = columns.get(q) else { return Ok(None) };
            rows.iter().map(|(line, cells)| convert(col.value(cells, *line, file)?, col, *line)).collect::<Result<Vec<f64>, _>>().map(Some)
        };
        let invalid = |col: &Column, line: usize, message: String| RecordError::Invalid { file: file.to_string(), line, column: col.cell_ref(), message };
        let lateral = read(Quantity::Lateral, &|v, _, _| Ok(v))?;
        let curvature = match columns.get(Quantity::Radius) {
            Some(col) => Some(
                rows.iter()
                    .map(|(line, cells)| {
                        let cell = cells[col.index];
                        if cell.is_empty() || cell.eq_ignore_ascii_case("inf") || cell.eq_ignore_ascii_case("-inf") {
                            return Ok(0.0);
                        }
                        let r = col.value(cells, *line, file)?;
                        if r == 0.0 {
                            return Err(invalid(col, *line, "a radius of 0 m is not a curve; write inf or leave the cell blank for straight track".into()));
                        }
                        if r.abs() < MIN_RADIUS {
                            return Err(invalid(col, *line, format!("a radius of {r} m is not a track curve: at least {MIN_RADIUS} m either way")));
                        }
                        Ok(1.0 / r)
                    })
                    .collect::<Result<Vec<f64>, _>>()?,
            ),
            None => read(Quantity::Curvature, &|v, col, line| {
                if v.abs() > 1.0 / MIN_RADIUS {
                    return Err(invalid(col, line, format!("a curvature of {v} 1/m is not a track curve: at most {} 1/m (a radius of {MIN_RADIUS} m)", 1.0 / MIN_RADIUS)));
                }
                Ok(v)
            })?,
        };
        let cant = read(Quantity::Cant, &|v, col, line| {
            let theta = if col.height {
                // Divided, not multiplied by 1e-3: "150" mm is then 0.15 m exactly as in a JSON line.
                let h = v / 1000.0;
                if h.abs() >= cant_base {
                    return Err(invalid(col, line, format!("a cant of {v} mm is not below the rail base {} mm", cant_base * 1e3)));
                }
                (h / cant_base).asin()
            } else {
                v
            };
            if theta.abs() > MAX_RECORD_CANT {
                let hint = if col.height { String::new() } else { "; did you mean mm (`cant [mm]`)?".to_string() };
                return Err(invalid(col, line, format!("a cant of {theta} rad is above {MAX_RECORD_CANT} rad{hint}")));
            }
            Ok(theta)
        })?;
        // A cant is the outer rail's superelevation: a magnitude, signed by the curvature.
        let cant = match (cant, columns.get(Quantity::Cant)) {
            (Some(c), Some(col)) => Some(
                c.iter()
                    .zip(&rows)
                    .enumerate()
                    .map(|(i, (&c, (line, _)))| {
                        let k = curvature.as_ref().map_or(0.0, |k| k[i]);
                        if c < 0.0 {
                            return Err(invalid(col, *line, format!("a cant of {c} is not allowed: a cant is the outer rail's superelevation, ≥ 0 (a curve the other way has a negative radius or curvature)")));
                        }
                        if c > 0.0 && k == 0.0 {
                            return Err(invalid(col, *line, "a cant on straight track (no curvature): it has no outer rail; cant and curvature ramp together in a transition".into()));
                        }
                        Ok(c * k.signum())
                    })
                    .collect::<Result<Vec<f64>, _>>()?,
            ),
            _ => None,
        };
        Ok(LineRecord { distance, lateral, curvature, cant, unused: columns.unused })
    }
}

/// Smallest radius of a line [m]: far below any railway's (tram curves are
/// about 20 m), it keeps curvatures finite and refuses numbers that cannot be radii.
pub const MIN_RADIUS: f64 = 1.0;

/// Largest cant a record may give [rad] (as for JSON lines).
pub const MAX_RECORD_CANT: f64 = 0.25;

/// Which quantity a header cell names, and its unit if it gives one;
/// `None` for a column no record reads.
fn classify(raw: &str) -> Option<(Quantity, Option<String>)> {
    let cell = raw.trim().trim_matches('"').trim().to_ascii_lowercase();
    let normalise = |s: &str| s.trim().replace([' ', '-'], "_");
    let quantity_of = |name: &str| Quantity::ALL.into_iter().find(|q| q.names().contains(&name));

    // `name [unit]` or `name (unit)`.
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(body) = cell.strip_suffix(close) {
            if let Some((name, unit)) = body.rsplit_once(open) {
                return quantity_of(&normalise(name)).map(|q| (q, Some(unit.trim().to_string())));
            }
        }
    }
    let name = normalise(&cell);
    if let Some(q) = quantity_of(&name) {
        return Some((q, None));
    }
    // `name_unit`.
    let (name, unit) = name.rsplit_once('_')?;
    quantity_of(name).map(|q| (q, Some(unit.to_string())))
}

/// Why [`TrackRecord::new`] refused its vectors.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum InvalidRecord {
    LengthMismatch { distance: usize, lateral: usize },
    TooFewPoints(usize),
    NotFinite { index: usize },
    NotIncreasing { index: usize },
}

impl fmt::Display for InvalidRecord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InvalidRecord::LengthMismatch { distance, lateral } => {
                write!(f, "track record has {distance} distances but {lateral} lateral values")
            }
            InvalidRecord::TooFewPoints(n) => write!(f, "track record has {n} points; it needs at least 2"),
            InvalidRecord::NotFinite { index } => write!(f, "track record point {index} is not a finite number"),
            InvalidRecord::NotIncreasing { index } => {
                write!(f, "track record distance at point {index} does not increase")
            }
        }
    }
}

impl std::error::Error for InvalidRecord {}

/// Why a track record file could not be read or written. Every variant
/// names the file; those about content name the (1-based) line and column.
#[derive(Debug)]
pub enum RecordError {
    Io {
        file: String,
        source: io::Error,
    },
    /// No header: the file is empty or holds only comments.
    Empty {
        file: String,
    },
    /// A distance or lateral column without a unit.
    MissingUnit {
        file: String,
        line: usize,
        column: ColumnRef,
        quantity: Quantity,
    },
    /// A distance or lateral column whose unit is not one of the accepted ones.
    UnknownUnit {
        file: String,
        line: usize,
        column: ColumnRef,
        quantity: Quantity,
        unit: String,
    },
    MissingColumn {
        file: String,
        line: usize,
        quantity: Quantity,
    },
    DuplicateColumn {
        file: String,
        line: usize,
        quantity: Quantity,
        first: ColumnRef,
        second: ColumnRef,
    },
    ColumnCount {
        file: String,
        line: usize,
        expected: usize,
        found: usize,
    },
    NotANumber {
        file: String,
        line: usize,
        column: ColumnRef,
        cell: String,
    },
    /// NaN or infinity.
    NotFinite {
        file: String,
        line: usize,
        column: ColumnRef,
        cell: String,
    },
    /// Distance equal to or below the previous row's.
    NotIncreasing {
        file: String,
        line: usize,
        column: ColumnRef,
        previous: f64,
        value: f64,
    },
    TooFewRows {
        file: String,
        rows: usize,
    },
    /// A value outside what its column allows (a zero radius, a cant that is too large …).
    Invalid {
        file: String,
        line: usize,
        column: ColumnRef,
        message: String,
    },
}

impl RecordError {
    /// The 1-based line the error is about, if it is about one.
    pub fn line(&self) -> Option<usize> {
        use RecordError::*;
        match self {
            MissingUnit { line, .. }
            | UnknownUnit { line, .. }
            | MissingColumn { line, .. }
            | DuplicateColumn { line, .. }
            | ColumnCount { line, .. }
            | NotANumber { line, .. }
            | NotFinite { line, .. }
            | NotIncreasing { line, .. }
            | Invalid { line, .. } => Some(*line),
            Io { .. } | Empty { .. } | TooFewRows { .. } => None,
        }
    }
}

/// The header forms a reader of the error can copy.
const ACCEPTED_HEADERS: &str = "a header such as `distance [m],lateral [mm]` or `distance_km,lateral_m`: \
distance (also `chainage`, `position`) in m or km, lateral (also `alignment`, `lateral alignment`) in m or mm";

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use RecordError::*;
        match self {
            Io { file, source } => write!(f, "{file}: {source}"),
            Empty { file } => write!(f, "{file}: no header line; expected {ACCEPTED_HEADERS}"),
            MissingUnit { file, line, column, quantity } => write!(
                f,
                "{file}, line {line}, {column}: the {quantity} column has no unit; write it as `{quantity} [{}]`, \
                 accepted units {}; expected {ACCEPTED_HEADERS}",
                quantity.units()[0].0,
                quantity.unit_list()
            ),
            UnknownUnit { file, line, column, quantity, unit } => write!(
                f,
                "{file}, line {line}, {column}: unit '{unit}' is not accepted for {quantity}; use {}",
                quantity.unit_list()
            ),
            MissingColumn { file, line, quantity } => {
                write!(f, "{file}, line {line}: the header has no {quantity} column; expected {ACCEPTED_HEADERS}")
            }
            DuplicateColumn { file, line, quantity, first, second } => {
                write!(f, "{file}, line {line}: {first} and {second} both give {quantity}; keep one")
            }
            ColumnCount { file, line, expected, found } => {
                write!(f, "{file}, line {line}: {found} cells where the header has {expected} columns")
            }
            NotANumber { file, line, column, cell } => {
                write!(f, "{file}, line {line}, {column}: '{cell}' is not a number")
            }
            NotFinite { file, line, column, cell } => {
                write!(f, "{file}, line {line}, {column}: '{cell}' is not finite; values must be finite numbers")
            }
            NotIncreasing { file, line, column, previous, value } => write!(
                f,
                "{file}, line {line}, {column}: distance {value} m does not increase past the previous row's {previous} m; \
                 distance must strictly increase"
            ),
            TooFewRows { file, rows } => write!(f, "{file}: {rows} data rows; a record needs at least 2"),
            Invalid { file, line, column, message } => write!(f, "{file}, line {line}, {column}: {message}"),
        }
    }
}

impl std::error::Error for RecordError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RecordError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The remainder skipped inside the first period: the same bits as with it, everywhere.
    #[test]
    fn wrapping_is_the_euclidean_remainder_bit_for_bit() {
        let r = TrackRecord::new(vec![0.1, 0.35, 1.7], vec![0.0, 2.0, 6.0]).unwrap();
        let (first, last) = r.span();
        let mut xs = vec![first, last, -0.0, 0.0, f64::INFINITY, -f64::INFINITY, f64::NAN, first.next_down(), last.next_down(), last.next_up()];
        xs.extend((-4000..4000).map(|k| k as f64 * 7.3e-4 + 0.1));
        for x in xs {
            let expected = first + (x - first).rem_euclid(last - first);
            assert_eq!(r.wrap(x).to_bits(), expected.to_bits(), "x = {x}");
        }
    }

    #[test]
    fn interpolation_is_linear_and_holds_the_ends() {
        let r = TrackRecord::new(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 6.0]).unwrap();
        assert_eq!(r.lateral_at(0.5), 1.0);
        assert_eq!(r.lateral_at(2.0), 4.0);
        assert_eq!(r.lateral_at(-5.0), 0.0);
        assert_eq!(r.lateral_at(9.0), 6.0);
        assert_eq!(r.lateral_at(1.0), 2.0);
    }

    #[test]
    fn uniform_and_searched_interpolation_agree() {
        let n = 1001;
        let d: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = d.iter().map(|x| (x * 1.3).sin()).collect();
        let uniform = TrackRecord::new(d.clone(), y.clone()).unwrap();
        assert!(uniform.spacing.is_some());
        let searched = TrackRecord { spacing: None, ..uniform.clone() };
        for k in 0..5000 {
            let x = k as f64 * 0.0201 - 0.3;
            assert_eq!(uniform.lateral_at(x), searched.lateral_at(x), "x = {x}");
        }
    }

    #[test]
    fn wrapped_interpolation_repeats_the_record() {
        let r = TrackRecord::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.0]).unwrap();
        assert!(r.is_periodic());
        assert!((r.lateral_at_wrapped(-0.5) - 0.5).abs() < 1e-15);
        assert!((r.lateral_at_wrapped(4.25) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn header_forms() {
        let q = |s: &str| classify(s);
        assert_eq!(q("distance [m]"), Some((Quantity::Distance, Some("m".into()))));
        assert_eq!(q("Lateral Alignment (mm)"), Some((Quantity::Lateral, Some("mm".into()))));
        assert_eq!(q("distance_km"), Some((Quantity::Distance, Some("km".into()))));
        assert_eq!(q("lateral_alignment_mm"), Some((Quantity::Lateral, Some("mm".into()))));
        assert_eq!(q("lateral"), Some((Quantity::Lateral, None)));
        assert_eq!(q("vertical [mm]"), None);
        assert_eq!(q("gauge"), None);
    }

    #[test]
    fn invalid_vectors_are_refused() {
        assert_eq!(TrackRecord::new(vec![0.0], vec![0.0]), Err(InvalidRecord::TooFewPoints(1)));
        assert_eq!(
            TrackRecord::new(vec![0.0, 1.0], vec![0.0]),
            Err(InvalidRecord::LengthMismatch { distance: 2, lateral: 1 })
        );
        assert_eq!(TrackRecord::new(vec![0.0, 0.0], vec![0.0, 1.0]), Err(InvalidRecord::NotIncreasing { index: 1 }));
        assert_eq!(TrackRecord::new(vec![0.0, 1.0], vec![f64::NAN, 1.0]), Err(InvalidRecord::NotFinite { index: 0 }));
    }
}
