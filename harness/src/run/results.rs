//! Recorded outputs, and writing them: CSV (`time,<names…>`), a JSON sidecar
//! with the SI units, and `summary.json`. Every file is written under a
//! temporary name and renamed, so a failed or interrupted write never leaves
//! a file that looks complete.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::HugePageVec;

/// A column for [`Recording::insert_columns`].
#[derive(Debug, Clone, PartialEq)]
pub struct NewColumn {
    /// Before this column of the recording as it stands.
    pub at: usize,
    pub name: String,
    pub unit: String,
    pub values: Vec<f64>,
}

impl NewColumn {
    pub fn new(at: usize, name: &str, unit: &str, values: Vec<f64>) -> NewColumn {
        NewColumn { at, name: name.to_string(), unit: unit.to_string(), values }
    }
}

/// Outputs at every communication point, in memory.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recording {
    pub names: Vec<String>,
    /// SI unit of each name (`""` for dimensionless).
    pub units: Vec<String>,
    pub time: Vec<f64>,
    /// Row-major: `names.len()` values per time; a long run's tens of
    /// megabytes on huge pages (see [`HugePageVec`]).
    pub data: HugePageVec,
}

impl Recording {
    pub fn new(names: Vec<String>, units: Vec<String>, capacity: usize) -> Recording {
        let width = names.len();
        Recording { names, units, time: Vec::with_capacity(capacity), data: HugePageVec::with_capacity(capacity.saturating_mul(width)) }
    }

    pub fn width(&self) -> usize {
        self.names.len()
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Inlined into the communication loop, as it was with a `Vec`.
    #[inline]
    pub fn push(&mut self, t: f64, row: &[f64]) {
        debug_assert_eq!(row.len(), self.width());
        self.time.push(t);
        self.data.extend_from_slice(row);
    }

    /// Inserts `columns` (one value per recorded time each), each before
    /// column `at` of the recording as it stands (past the last: at the end;
    /// several at one `at` in their order). In place, rows moved from the
    /// last: a long run's recording is tens of megabytes, and a fresh buffer
    /// for it costs more in page faults than the copying itself.
    pub fn insert_columns(&mut self, mut columns: Vec<NewColumn>) {
        let (n, w, k) = (self.len(), self.width(), columns.len());
        for c in &mut columns {
            assert_eq!(c.values.len(), n, "one value per recorded time: {}", c.name);
            c.at = c.at.min(w);
        }
        columns.sort_by_key(|c| c.at); // stable: one position keeps its order
        self.data.resize(n * (w + k), 0.0);
        // Row i moves from i·w to i·(w + k), never onto a row not yet moved;
        // within it, the pieces between new columns go right first.
        for i in (0..n).rev() {
            let (from, to) = (i * w, i * (w + k));
            let mut end = w;
            for (j, c) in columns.iter().enumerate().rev() {
                self.data.copy_within(from + c.at..from + end, to + c.at + j + 1);
                self.data[to + c.at + j] = c.values[i];
                end = c.at;
            }
            self.data.copy_within(from..from + end, to);
        }
        for (j, c) in columns.into_iter().enumerate() {
            // Each earlier insertion moved the later positions by one.
            self.names.insert(c.at + j, c.name);
            self.units.insert(c.at + j, c.unit);
        }
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// One column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.index(name)?;
        Some(self.data.iter().skip(j).step_by(self.width()).copied().collect())
    }

    pub fn last(&self, name: &str) -> Option<f64> {
        let j = self.index(name)?;
        let w = self.width();
        (!self.is_empty()).then(|| self.data[(self.len() - 1) * w + j])
    }

    /// `time,<names…>`, one row per communication point, shortest round-trip decimals.
    pub fn write_csv(&self, out: &mut impl Write) -> io::Result<()> {
        let mut buf = ryu::Buffer::new();
        out.write_all(b"time")?;
        for n in &self.names {
            write!(out, ",{}", csv_field(n))?;
        }
        out.write_all(b"\n")?;
        let w = self.width();
        for (i, t) in self.time.iter().enumerate() {
            out.write_all(buf.format(*t).as_bytes())?;
            for v in &self.data[i * w..(i + 1) * w] {
                out.write_all(b",")?;
                out.write_all(buf.format(*v).as_bytes())?;
            }
            out.write_all(b"\n")?;
        }
        Ok(())
    }

    /// `{"time": "s", "<name>": "<unit>", …}`.
    pub fn units_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        m.insert("time".into(), "s".into());
        for (n, u) in self.names.iter().zip(&self.units) {
            m.insert(n.clone(), u.clone().into());
        }
        serde_json::Value::Object(m)
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// Writes `path` through `write`, via `path.partial` and a rename.
pub fn write_atomically(path: &Path, write: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>) -> Result<(), WriteError> {
    let fail = |e: io::Error| WriteError { path: path.to_path_buf(), source: e.to_string() };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".partial");
    let tmp = PathBuf::from(tmp);
    let result = (|| {
        let mut w = BufWriter::new(fs::File::create(&tmp)?);
        write(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(fail)
}

/// A JSON document, pretty, written atomically.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), WriteError> {
    write_atomically(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(io::Error::other)?;
        w.write_all(b"\n")
    })
}

/// A file that could not be written.
#[derive(Debug, Clone, PartialEq)]
pub struct WriteError {
    pub path: PathBuf,
    pub source: String,
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.source)
    }
}

impl std::error::Error for WriteError {}

/// Every how many steps a row is written for an output interval `dt` with
/// step `h`; `dt` must be a whole multiple of `h` (to a part in 10⁹).
pub fn every(dt: f64, h: f64) -> Result<usize, String> {
    let n = (dt / h).round();
    if n < 1.0 || ((n * h - dt) / dt).abs() > 1e-9 {
        return Err(format!("{dt} s is not allowed: the output interval must be a whole multiple of the step {h} s"));
    }
    Ok(n as usize)
}

impl Recording {
    /// Every `n`-th row from the first (the run's start), for writing.
    pub fn every_nth(&self, n: usize) -> Recording {
        let w = self.width();
        let mut out = Recording::new(self.names.clone(), self.units.clone(), self.len() / n.max(1) + 1);
        for (k, t) in self.time.iter().enumerate().step_by(n.max(1)) {
            out.push(*t, &self.data[k * w..(k + 1) * w]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_every_bit() {
        let mut r = Recording::new(vec!["a".into(), "b,c".into()], vec!["m".into(), "".into()], 2);
        r.push(0.0, &[0.1, 1e-300]);
        r.push(0.001, &[-2.5e7, f64::MIN_POSITIVE]);
        let mut out = Vec::new();
        r.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time,a,\"b,c\""));
        let row: Vec<f64> = lines.next().unwrap().split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(row, vec![0.0, 0.1, 1e-300]);
        let row: Vec<f64> = lines.next().unwrap().split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(row, vec![0.001, -2.5e7, f64::MIN_POSITIVE]);
    }

    #[test]
    fn columns_are_inserted_where_asked() {
        let mut r = Recording::new(vec!["a".into(), "b".into()], vec!["m".into(), "s".into()], 2);
        r.push(0.0, &[1.0, 2.0]);
        r.push(1.0, &[3.0, 4.0]);
        r.insert_columns(vec![
            NewColumn::new(9, "end", "", vec![50.0, 51.0]),
            NewColumn::new(1, "mid", "N", vec![30.0, 31.0]),
            NewColumn::new(0, "first", "m", vec![10.0, 11.0]),
            NewColumn::new(0, "second", "rad", vec![20.0, 21.0]),
        ]);
        assert_eq!(r.names, ["first", "second", "a", "mid", "b", "end"]);
        assert_eq!(r.units, ["m", "rad", "m", "N", "s", ""]);
        assert_eq!(r.data[..], [10.0, 20.0, 1.0, 30.0, 2.0, 50.0, 11.0, 21.0, 3.0, 31.0, 4.0, 51.0]);
        assert_eq!(r.column("mid"), Some(vec![30.0, 31.0]));
        // Into an empty-width recording: the columns alone.
        let mut e = Recording::new(Vec::new(), Vec::new(), 1);
        e.push(0.0, &[]);
        e.insert_columns(vec![NewColumn::new(0, "x", "m", vec![7.0])]);
        assert_eq!((e.names.clone(), e.data.to_vec()), (vec!["x".to_string()], vec![7.0]));
    }

    /// In place, against building each row anew.
    #[test]
    fn columns_inserted_in_place_are_the_rows_built_anew() {
        let (n, w) = (57, 7);
        let names: Vec<String> = (0..w).map(|j| format!("c{j}")).collect();
        let mut r = Recording::new(names, vec![String::new(); w], n);
        for i in 0..n {
            r.push(i as f64, &(0..w).map(|j| (i * w + j) as f64).collect::<Vec<_>>());
        }
        let ats = [3, 0, 7, 3, 5];
        let new: Vec<Vec<f64>> = (0..ats.len()).map(|k| (0..n).map(|i| -((k * 1000 + i) as f64)).collect()).collect();
        let mut expected = Vec::new();
        for i in 0..n {
            for j in 0..=w {
                // New columns before column j, in the order given.
                expected.extend(ats.iter().zip(&new).filter(|(&at, _)| at == j).map(|(_, v)| v[i]));
                if j < w {
                    expected.push((i * w + j) as f64);
                }
            }
        }
        r.insert_columns(ats.iter().zip(&new).enumerate().map(|(k, (&at, v))| NewColumn::new(at, &format!("n{k}"), "", v.clone())).collect());
        assert_eq!(r.data[..], expected[..]);
        assert_eq!(r.names, ["n1", "c0", "c1", "c2", "n0", "n3", "c3", "c4", "n4", "c5", "c6", "n2"]);
    }

    #[test]
    fn failed_write_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        let r = write_atomically(&path, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("disk full"))
        });
        assert!(r.is_err());
        assert!(!path.exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
