//! A sweep's results as a file: the HDF5 points table (`run_kind = "sweep"`, layout in
//! `docs/hdf5.md`, section "Sweeps"), the CSV summary beside it, reading a result back, and
//! joining shards ([`merge`]).
//!
//! The JSON document `/analysis/sweep_points` (one [`PointOutcome`] per point) is the table of
//! record; the numeric series under `/analysis/sweep/` are the same numbers as columns (NaN where
//! a point has no value) for h5py and plotting.
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::io::hdf5::{OutputError, Provenance, ResultFile, ResultWriter, RunKind};
use crate::scene::sweep_spec::{Shard, SweepSpec};
use crate::scene::units::{parse_quantity, Dimension};

/// The result of one point (the rows of the sweep's points table).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointOutcome {
    pub index: usize,
    /// `{key: value as given in the sweep file}`.
    pub values: serde_json::Map<String, serde_json::Value>,
    pub swim_speed_m_s: Option<f64>,
    #[serde(rename = "thrust_N")]
    pub thrust_n: Option<[f64; 2]>,
    pub error: Option<String>,
    /// Field frequency of the point's scene (None: constant field), Hz.
    pub frequency_hz: Option<f64>,
    pub viscosity_m2_s: f64,
    pub dynamic_viscosity_pa_s: f64,
    pub periodic_from_period: Option<usize>,
    pub r_nor: Option<f64>,
    pub steps: Option<i64>,
    pub wall_s: f64,
    pub warnings: Vec<String>,
}

impl PointOutcome {
    /// The `--json` object of a sweep point: values, swim speed, thrust, error.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "values": self.values,
            "swim_speed_m_s": self.swim_speed_m_s,
            "thrust_N": self.thrust_n,
            "error": self.error,
        })
    }
}

/// What identifies a sweep and which of its points a file holds (`/analysis/sweep_definition`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepDefinition {
    pub sweep_file: String,
    pub sweep_text: String,
    /// [`SweepSpec::hash`].
    pub sweep_hash: String,
    pub scene_file: String,
    pub keys: Vec<String>,
    pub grid: serde_json::Value,
    /// Points of the whole grid.
    pub point_count: usize,
    /// The shards this file holds (empty: the whole sweep run at once).
    pub shards: Vec<Shard>,
    pub slicing: String,
}

/// Text of [`SweepDefinition::slicing`].
pub const SLICING: &str =
    "shard i/n holds the points k with k mod n = i - 1 (k = 0..point_count-1, \
                           mixed radix over the keys in alphabetical order, last key fastest)";

impl SweepDefinition {
    pub fn new(spec: &SweepSpec, shard: Option<Shard>) -> SweepDefinition {
        SweepDefinition {
            sweep_file: spec.origin.clone(),
            sweep_text: spec.text.clone(),
            sweep_hash: spec.hash(),
            scene_file: spec.scene_path.display().to_string(),
            keys: spec.keys(),
            grid: spec.grid_json(),
            point_count: spec.point_count(),
            shards: shard.into_iter().collect(),
            slicing: SLICING.into(),
        }
    }
}

/// A sweep's definition and the outcomes of its points (sorted by index).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    pub definition: SweepDefinition,
    pub points: Vec<PointOutcome>,
}

/// Errors of writing, reading or merging sweep results.
#[derive(thiserror::Error, Debug)]
pub enum SweepResultError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("{path}: not a sweep result ({reason})")]
    NotASweep { path: PathBuf, reason: String },
    #[error("{path}: {action}")]
    Csv {
        path: PathBuf,
        action: &'static str,
        #[source]
        source: std::io::Error,
    },
    #[error("{path} is from another sweep (hash {got}, {first} has {expected}: different sweep or scene text)")]
    OtherSweep {
        path: PathBuf,
        first: PathBuf,
        got: String,
        expected: String,
    },
    #[error("{path}: point {index} is also in {other}: the shards overlap")]
    Overlap {
        path: PathBuf,
        other: PathBuf,
        index: usize,
    },
    #[error("nothing to merge: give at least one shard file")]
    NoShards,
    #[error("cannot resume the sweep from {path}: {reason}")]
    Resume { path: PathBuf, reason: String },
}

/// The SI value of a value as given: a number as is, a quantity string in the first dimension
/// whose units accept it (NaN for a word such as "rft"), and its SI unit.
pub fn si_value(v: &serde_json::Value) -> (f64, &'static str) {
    match v {
        serde_json::Value::Number(n) => (n.as_f64().unwrap_or(f64::NAN), ""),
        serde_json::Value::Bool(b) => (f64::from(u8::from(*b)), ""),
        serde_json::Value::String(s) => Dimension::WITH_UNITS
            .into_iter()
            .find_map(|d| parse_quantity(s, d).ok().map(|x| (x, d.si_symbol())))
            .unwrap_or((f64::NAN, "")),
        _ => (f64::NAN, ""),
    }
}

impl SweepResult {
    /// Writes the HDF5 result (see the module doc) under `path`; `base` provides the provenance.
    /// `started`, when given, is when the sweep began: `/provenance@start_time` and `@wall_time`
    /// then cover the whole sweep, not only the writing of its table.
    pub fn write_hdf5(
        &self,
        path: &Path,
        force: bool,
        scene_text: &str,
        resolved: &serde_json::Value,
        command_line: String,
        started: Option<std::time::SystemTime>,
    ) -> Result<PathBuf, SweepResultError> {
        let mut w = ResultWriter::create(path, RunKind::Sweep, force)?;
        if let Some(start) = started {
            w.set_start(start)?;
        }
        write_header(&mut w, &self.definition, scene_text, resolved, command_line)?;
        self.write_table(&mut w)?;
        Ok(w.finish()?)
    }

    /// Writes the points table (`/analysis/sweep_points` and the columns under
    /// `/analysis/sweep/`) into an open sweep result.
    fn write_table(&self, w: &mut ResultWriter) -> Result<(), SweepResultError> {
        let path = w.final_path().to_path_buf();
        let table = serde_json::to_value(&self.points).map_err(|source| OutputError::Json {
            path: path.to_path_buf(),
            what: "the points table".into(),
            source,
        })?;
        w.write_json("analysis", "sweep_points", &table)?;
        let col = |f: &dyn Fn(&PointOutcome) -> Option<f64>| -> Vec<f64> {
            self.points
                .iter()
                .map(|p| f(p).unwrap_or(f64::NAN))
                .collect()
        };
        let g = "analysis/sweep";
        w.write_series(g, "index", &col(&|p| Some(p.index as f64)), "1")?;
        w.write_series(g, "swim_speed", &col(&|p| p.swim_speed_m_s), "m/s")?;
        w.write_series(g, "thrust_x", &col(&|p| p.thrust_n.map(|t| t[0])), "N")?;
        w.write_series(g, "thrust_z", &col(&|p| p.thrust_n.map(|t| t[1])), "N")?;
        w.write_series(
            g,
            "failed",
            &col(&|p| Some(f64::from(u8::from(p.error.is_some())))),
            "1",
        )?;
        w.write_series(g, "frequency", &col(&|p| p.frequency_hz), "Hz")?;
        w.write_series(g, "viscosity", &col(&|p| Some(p.viscosity_m2_s)), "m^2/s")?;
        w.write_series(
            g,
            "dynamic_viscosity",
            &col(&|p| Some(p.dynamic_viscosity_pa_s)),
            "Pa*s",
        )?;
        w.write_series(
            g,
            "periodic_from_period",
            &col(&|p| p.periodic_from_period.map(|v| v as f64)),
            "1",
        )?;
        w.write_series(g, "r_nor", &col(&|p| p.r_nor), "1")?;
        w.write_series(g, "steps", &col(&|p| p.steps.map(|s| s as f64)), "1")?;
        w.write_series(g, "wall_time", &col(&|p| Some(p.wall_s)), "s")?;
        for key in &self.definition.keys {
            let (mut values, mut unit) = (Vec::new(), "");
            for p in &self.points {
                let (x, u) = p.values.get(key).map(si_value).unwrap_or((f64::NAN, ""));
                if !u.is_empty() {
                    unit = u;
                }
                values.push(x);
            }
            w.write_series("analysis/sweep/values", key, &values, unit)?;
        }
        Ok(())
    }

    /// Reads a sweep result written by [`SweepResult::write_hdf5`].
    pub fn read_hdf5(path: &Path) -> Result<SweepResult, SweepResultError> {
        let f = ResultFile::open(path)?;
        let not = |reason: String| SweepResultError::NotASweep {
            path: path.to_path_buf(),
            reason,
        };
        if f.kind() != RunKind::Sweep {
            return Err(not(format!("run_kind is {:?}", f.kind().as_str())));
        }
        if !f.complete() {
            return Err(not("the file is incomplete (complete = false)".into()));
        }
        let def: SweepDefinition =
            serde_json::from_value(f.read_json("analysis/sweep_definition")?)
                .map_err(|e| not(format!("/analysis/sweep_definition: {e}")))?;
        let mut points: Vec<PointOutcome> =
            serde_json::from_value(f.read_json("analysis/sweep_points")?)
                .map_err(|e| not(format!("/analysis/sweep_points: {e}")))?;
        // JSON text does not round-trip every float to the last bit: the numbers come from the
        // binary columns, which hold the same points in the same order.
        let column = |name: &str| f.read_vec(&format!("analysis/sweep/{name}"));
        let (index, speed) = (column("index")?, column("swim_speed")?);
        let (tx, tz) = (column("thrust_x")?, column("thrust_z")?);
        let (wall, r_nor) = (column("wall_time")?, column("r_nor")?);
        let (mu, nu) = (column("dynamic_viscosity")?, column("viscosity")?);
        let freq = column("frequency")?;
        if index.len() != points.len() {
            return Err(not(format!(
                "/analysis/sweep/index has {} points, the points table {}",
                index.len(),
                points.len()
            )));
        }
        let finite = |v: f64| Some(v).filter(|x| x.is_finite());
        for (k, p) in points.iter_mut().enumerate() {
            if index[k] != p.index as f64 {
                return Err(not(format!(
                    "point {} is not row {k} of the columns",
                    p.index
                )));
            }
            p.swim_speed_m_s = finite(speed[k]);
            p.thrust_n = finite(tx[k]).zip(finite(tz[k])).map(|(x, z)| [x, z]);
            p.wall_s = wall[k];
            p.r_nor = finite(r_nor[k]);
            p.dynamic_viscosity_pa_s = mu[k];
            p.viscosity_m2_s = nu[k];
            p.frequency_hz = finite(freq[k]);
        }
        points.sort_by_key(|p| p.index);
        Ok(SweepResult {
            definition: def,
            points,
        })
    }

    /// Writes the CSV summary: one row per point, each swept value as given and as a number in SI
    /// (`<key>_si`, empty for words), then the numbers
    /// (SI; empty where a point has no value) and the error text.
    pub fn write_csv(&self, path: &Path) -> Result<(), SweepResultError> {
        let mut out = csv_header(&self.definition.keys);
        for p in &self.points {
            out.extend(csv_row(&self.definition.keys, p));
        }
        crate::io::output_file::check_regular_or_absent(path)?;
        std::fs::write(path, out).map_err(|source| SweepResultError::Csv {
            path: path.to_path_buf(),
            action: "writing the CSV summary",
            source,
        })
    }

    /// Indices of the grid no shard of this result holds.
    pub fn missing(&self) -> Vec<usize> {
        let have: BTreeSet<usize> = self.points.iter().map(|p| p.index).collect();
        (0..self.definition.point_count)
            .filter(|k| !have.contains(k))
            .collect()
    }
}

/// The CSV header line (with its line break).
fn csv_header(keys: &[String]) -> Vec<u8> {
    let mut header: Vec<String> = vec!["index".into()];
    for k in keys {
        header.push(k.clone());
        header.push(format!("{k}_si"));
    }
    header.extend(
        [
            "frequency_hz",
            "viscosity_m2_s",
            "dynamic_viscosity_pa_s",
            "swim_speed_m_s",
            "thrust_x_n",
            "thrust_z_n",
            "periodic_from_period",
            "r_nor",
            "steps",
            "wall_s",
            "error",
        ]
        .map(String::from),
    );
    csv_line(&header)
}

/// One CSV row (with its line break).
fn csv_row(keys: &[String], p: &PointOutcome) -> Vec<u8> {
    let num = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
    {
        let mut row = vec![p.index.to_string()];
        for k in keys {
            row.push(match p.values.get(k) {
                Some(serde_json::Value::String(s)) => s.clone(),
                Some(v) => v.to_string(),
                None => String::new(),
            });
            // The same value as a number in SI (empty for words such as "rft").
            let si = p.values.get(k).map(si_value).map(|(v, _)| v);
            row.push(num(si.filter(|v| v.is_finite())));
        }
        row.push(num(p.frequency_hz));
        row.push(num(Some(p.viscosity_m2_s)));
        row.push(num(Some(p.dynamic_viscosity_pa_s)));
        row.push(num(p.swim_speed_m_s));
        row.push(num(p.thrust_n.map(|t| t[0])));
        row.push(num(p.thrust_n.map(|t| t[1])));
        row.push(
            p.periodic_from_period
                .map(|v| v.to_string())
                .unwrap_or_default(),
        );
        row.push(num(p.r_nor));
        row.push(p.steps.map(|v| v.to_string()).unwrap_or_default());
        row.push(format!("{:.4}", p.wall_s));
        row.push(p.error.clone().unwrap_or_default());
        csv_line(&row)
    }
}

/// Writes `/provenance` and `/analysis/sweep_definition` of a sweep result.
fn write_header(
    w: &mut ResultWriter,
    definition: &SweepDefinition,
    scene_text: &str,
    resolved: &serde_json::Value,
    command_line: String,
) -> Result<(), SweepResultError> {
    w.write_provenance(&Provenance {
        scene_text,
        scene_origin: &definition.scene_file,
        resolved,
        command_line,
    })?;
    let def = serde_json::to_value(definition).map_err(|source| OutputError::Json {
        path: w.final_path().to_path_buf(),
        what: "the sweep definition".into(),
        source,
    })?;
    w.write_json("analysis", "sweep_definition", &def)?;
    Ok(())
}

/// The record of finished points in a sweep result (`ResultWriter::append_record`): one
/// [`PointOutcome`] per point as it finished, the table a `--resume` continues from.
pub const DONE_RECORD: (&str, &str) = ("analysis", "sweep_done");

/// A sweep being written as its points finish: `"<h5>.partial"` gets each finished point
/// ([`DONE_RECORD`], flushed at once) and `"<csv>.partial"` its CSV row. [`SweepStream::finish`]
/// writes the points table, completes the HDF5 file and the sorted CSV under their final names;
/// an interrupted sweep ([`SweepStream::abandon`]) keeps both `.partial` files, and
/// [`SweepStream::resume`] continues them. A SIGKILL loses only the points in flight.
pub struct SweepStream {
    writer: ResultWriter,
    csv: PathBuf,
    csv_partial: PathBuf,
    definition: SweepDefinition,
    points: Vec<PointOutcome>,
}

impl SweepStream {
    /// Starts a sweep's files (refused when another writer holds the HDF5 output's lock, or when
    /// a final name or a partial file exists and `force` is false).
    pub fn create(
        h5: &Path,
        csv: &Path,
        force: bool,
        definition: SweepDefinition,
        scene_text: &str,
        resolved: &serde_json::Value,
        command_line: String,
    ) -> Result<SweepStream, SweepResultError> {
        let csv_partial = crate::io::hdf5::partial_path(csv);
        crate::io::output_file::check_new_files([csv], force)?;
        crate::io::output_file::check_new_derived_files([csv_partial.as_path()], force)?;
        let mut writer = ResultWriter::create(h5, RunKind::Sweep, force)?;
        write_header(&mut writer, &definition, scene_text, resolved, command_line)?;
        let stream = SweepStream {
            writer,
            csv: csv.to_path_buf(),
            csv_partial,
            definition,
            points: Vec::new(),
        };
        stream.write_csv_partial()?;
        Ok(stream)
    }

    /// Continues the `"<h5>.partial"` of an interrupted sweep: refused unless it holds the same
    /// sweep (`definition`'s hash of the sweep and scene text, and the same shard).
    pub fn resume(
        h5: &Path,
        csv: &Path,
        definition: SweepDefinition,
    ) -> Result<SweepStream, SweepResultError> {
        let partial = crate::io::hdf5::partial_path(h5);
        let refuse = |reason: String| SweepResultError::Resume {
            path: partial.clone(),
            reason,
        };
        let lock = crate::io::output_lock::OutputLock::acquire(h5)?;
        if h5.exists() {
            return Err(refuse(format!(
                "{} already exists: the sweep is complete",
                h5.display()
            )));
        }
        if !partial.exists() {
            return Err(refuse(
                "the file does not exist (nothing to resume; run without --resume)".into(),
            ));
        }
        let file = ResultFile::open(&partial)?;
        let stored: SweepDefinition =
            serde_json::from_value(file.read_json("analysis/sweep_definition")?)
                .map_err(|e| refuse(format!("/analysis/sweep_definition: {e}")))?;
        if stored.sweep_hash != definition.sweep_hash {
            return Err(refuse(format!(
                "it holds another sweep (hash {}, this sweep {}: the sweep or the scene text \
                 changed)",
                stored.sweep_hash, definition.sweep_hash
            )));
        }
        if stored.shards != definition.shards {
            return Err(refuse(format!(
                "it holds shards {:?}, this run {:?}",
                stored.shards, definition.shards
            )));
        }
        let (records, torn) = file.read_records(&format!("{}/{}", DONE_RECORD.0, DONE_RECORD.1))?;
        if torn > 0 {
            eprintln!(
                "warning: {}: {torn} torn point record(s) (a kill during a write); those points run again",
                partial.display()
            );
        }
        let mut points: Vec<PointOutcome> = Vec::new();
        let mut seen = BTreeSet::new();
        for r in records {
            let p: PointOutcome = serde_json::from_value(r)
                .map_err(|e| refuse(format!("a record of /analysis/sweep_done: {e}")))?;
            if seen.insert(p.index) {
                points.push(p);
            }
        }
        drop(file);
        let writer = ResultWriter::reopen(h5, RunKind::Sweep, lock)?;
        let stream = SweepStream {
            writer,
            csv: csv.to_path_buf(),
            csv_partial: crate::io::hdf5::partial_path(csv),
            definition,
            points,
        };
        stream.write_csv_partial()?;
        Ok(stream)
    }

    /// Indices of the points already finished.
    pub fn done(&self) -> BTreeSet<usize> {
        self.points.iter().map(|p| p.index).collect()
    }

    /// Records one finished point (HDF5 record flushed, CSV row appended).
    pub fn record(&mut self, point: &PointOutcome) -> Result<(), SweepResultError> {
        let value = serde_json::to_value(point).map_err(|source| OutputError::Json {
            path: self.writer.partial_path().to_path_buf(),
            what: format!("point {}", point.index),
            source,
        })?;
        self.writer
            .append_record(DONE_RECORD.0, DONE_RECORD.1, &value)?;
        use std::io::Write;
        std::fs::OpenOptions::new()
            .append(true)
            .open(&self.csv_partial)
            .and_then(|mut f| f.write_all(&csv_row(&self.definition.keys, point)))
            .map_err(|source| SweepResultError::Csv {
                path: self.csv_partial.clone(),
                action: "appending a row",
                source,
            })?;
        self.points.push(point.clone());
        Ok(())
    }

    fn write_csv_partial(&self) -> Result<(), SweepResultError> {
        let mut text = csv_header(&self.definition.keys);
        for p in &self.points {
            text.extend(csv_row(&self.definition.keys, p));
        }
        std::fs::write(&self.csv_partial, text).map_err(|source| SweepResultError::Csv {
            path: self.csv_partial.clone(),
            action: "writing the CSV rows so far",
            source,
        })
    }

    /// Completes the sweep: the points table into the HDF5 file, which gets its final name, and
    /// the CSV sorted by point under its final name. Returns the result and the two paths.
    pub fn finish(mut self) -> Result<(SweepResult, PathBuf, PathBuf), SweepResultError> {
        self.points.sort_by_key(|p| p.index);
        let result = SweepResult {
            definition: self.definition,
            points: self.points,
        };
        result.write_table(&mut self.writer)?;
        result.write_csv(&self.csv_partial)?;
        let h5 = self.writer.finish()?;
        crate::io::output_file::rename_onto_output(&self.csv_partial, &self.csv)?;
        Ok((result, h5, self.csv))
    }

    /// Ends an interrupted sweep: both files stay under their `.partial` names, the HDF5 file
    /// marked incomplete with `reason`. Returns the HDF5 partial path.
    pub fn abandon(self, reason: &str) -> Result<PathBuf, SweepResultError> {
        Ok(self.writer.abandon(reason)?)
    }

    /// The points recorded so far (a resumed sweep's first), in the order they finished.
    pub fn points(&self) -> &[PointOutcome] {
        &self.points
    }

    /// Points finished so far.
    pub fn finished(&self) -> usize {
        self.points.len()
    }
}

/// One CSV record ending in `\n`, by the `csv` crate's writer: a field is quoted when it holds a
/// comma, a quote or a line break, its quotes doubled (RFC 4180); a record of several fields
/// never needs another quote.
fn csv_line(fields: &[String]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(&mut out);
    let written = writer
        .write_record(fields)
        .map_err(std::io::Error::from)
        .and_then(|()| writer.flush());
    drop(writer);
    // Writing into memory does not fail (the only errors are the sink's and a field count
    // changing between records of one writer, and this writer writes one record).
    written.expect("a CSV record written into memory");
    out
}

/// Joins shard results of one sweep: they must have the same sweep hash and no common point.
pub fn merge(shards: &[(PathBuf, SweepResult)]) -> Result<SweepResult, SweepResultError> {
    let (first_path, first) = shards.first().ok_or(SweepResultError::NoShards)?;
    let mut owner: std::collections::BTreeMap<usize, &PathBuf> = Default::default();
    let mut points = Vec::new();
    let mut def = first.definition.clone();
    def.shards.clear();
    for (path, r) in shards {
        if r.definition.sweep_hash != first.definition.sweep_hash {
            return Err(SweepResultError::OtherSweep {
                path: path.clone(),
                first: first_path.clone(),
                got: r.definition.sweep_hash.clone(),
                expected: first.definition.sweep_hash.clone(),
            });
        }
        for p in &r.points {
            if let Some(other) = owner.insert(p.index, path) {
                return Err(SweepResultError::Overlap {
                    path: path.clone(),
                    other: other.clone(),
                    index: p.index,
                });
            }
            points.push(p.clone());
        }
        def.shards.extend(r.definition.shards.iter().copied());
    }
    points.sort_by_key(|p| p.index);
    def.shards.sort_by_key(|s| (s.count, s.index));
    Ok(SweepResult {
        definition: def,
        points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_values_of_given_values() {
        let (f, u) = si_value(&serde_json::json!("40 Hz"));
        assert_eq!((f, u), (40.0, "Hz"));
        let (nu, u) = si_value(&serde_json::json!("3 cSt"));
        assert!((nu - 3e-6).abs() < 1e-20 && u == "m^2/s");
        assert!(si_value(&serde_json::json!("rft")).0.is_nan());
        assert_eq!(si_value(&serde_json::json!(64)).0, 64.0);
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        // RFC 4180 section 2: fields with a comma, quote or line break in double quotes, an
        // inner quote doubled; the rest bare, empty fields empty.
        let line = |fields: &[&str]| {
            String::from_utf8(csv_line(
                &fields.iter().map(|f| f.to_string()).collect::<Vec<_>>(),
            ))
            .unwrap()
        };
        assert_eq!(line(&["a", "", "1e-3"]), "a,,1e-3\n");
        assert_eq!(
            line(&["0", "IDA failed, t = 1"]),
            "0,\"IDA failed, t = 1\"\n"
        );
        assert_eq!(line(&["say \"x\"", "b"]), "\"say \"\"x\"\"\",b\n");
        assert_eq!(line(&["two\nlines", ""]), "\"two\nlines\",\n");
    }
}
