//! Sweep files: a base scene and a grid of dotted scene keys, expanded into a list of points.
//!
//! ```toml
//! scene = "run_floating_table1.toml"       # relative to the sweep file
//! [grid]                                    # dotted scene key -> list of values (as in a scene)
//! "field.frequency" = ["10 Hz", "20 Hz", "40 Hz"]
//! "environment.viscosity" = ["1 cSt", "2 cSt", "3 cSt"]
//! [solver]                                  # optional: scene [solver] keys set for every point
//! periods = 6
//! [output]                                  # optional (the command line's -o wins)
//! file = "sweep.h5"                         # HDF5 result, relative to the working directory
//! csv = "sweep.csv"                         # default: the HDF5 path with extension .csv
//! ```
//!
//! Points are the Cartesian product of the grid, numbered 0..P-1 in mixed radix over the keys in
//! alphabetical order (the order of the parsed TOML table), the last key varying fastest, each
//! key's values in the order written. Each point's scene is the
//! base scene's TOML table with the point's values (and the `[solver]` overrides) set under their
//! dotted keys, validated by [`Scene::from_table`]: any scene key can be swept, and an unknown key
//! or a bad value is the scene's own error, naming the key.
//!
//! A shard `i/n` (1 <= i <= n) holds the points k with k mod n = i - 1 (round robin, so that the
//! slow and the fast points of a grid spread evenly over the shards).
//!
//! The sweep's identity is [`SweepSpec::hash`]: FNV-1a (64 bit) of the sweep text and the base
//! scene text; `magsheet merge` joins only shards of the same hash.
use std::path::{Path, PathBuf};

use toml::{Table, Value};

use crate::scene::overrides::{check_dotted, set_dotted};
use crate::scene::{Scene, SceneError};

/// A sweep file that cannot be used; each variant names the file.
#[derive(thiserror::Error, Debug)]
pub enum SweepSpecError {
    #[error("{file}: cannot read the sweep file")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: key `scene`: cannot read the base scene file {scene}")]
    SceneIo {
        file: String,
        scene: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: not valid TOML: {message}")]
    Syntax { file: String, message: String },
    #[error("{file}: {message}")]
    Invalid { file: String, message: String },
    #[error("{file}: the scene of point {index} ({values}) is not valid")]
    Scene {
        file: String,
        index: usize,
        values: String,
        #[source]
        source: Box<SceneError>,
    },
    #[error("bad shard `{text}`: expected i/n with 1 <= i <= n (e.g. 2/8)")]
    Shard { text: String },
}

/// One point of the grid: its number and one value per key (as written in the sweep file).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    pub index: usize,
    pub values: Vec<(String, Value)>,
}

impl SweepPoint {
    /// `key = value, key = value` for messages and plot labels.
    pub fn describe(&self) -> String {
        self.values
            .iter()
            .map(|(k, v)| format!("{k} = {}", value_text(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The values as a JSON object `{key: value as given}`.
    pub fn values_json(&self) -> serde_json::Map<String, serde_json::Value> {
        self.values
            .iter()
            .map(|(k, v)| (k.clone(), toml_to_json(v)))
            .collect()
    }
}

/// A value as the user wrote it: strings without quotes, numbers in TOML form.
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A scalar TOML value as JSON.
pub fn toml_to_json(v: &Value) -> serde_json::Value {
    match v {
        Value::String(s) => serde_json::Value::String(s.clone()),
        Value::Integer(i) => serde_json::json!(i),
        Value::Float(f) => serde_json::json!(f),
        Value::Boolean(b) => serde_json::json!(b),
        other => serde_json::Value::String(other.to_string()),
    }
}

/// Which slice of the points a run computes (`--shard i/n`, 1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Parses `i/n` with 1 <= i <= n.
    pub fn parse(text: &str) -> Result<Shard, SweepSpecError> {
        let bad = || SweepSpecError::Shard { text: text.into() };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether point `k` belongs to this shard (round robin).
    pub fn contains(&self, k: usize) -> bool {
        k % self.count == self.index - 1
    }
}

/// A parsed sweep file.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// The sweep file's path as given.
    pub origin: String,
    pub text: String,
    /// The base scene's path (resolved against the sweep file's directory).
    pub scene_path: PathBuf,
    pub scene_text: String,
    base: Table,
    /// Swept keys, in alphabetical order, with their values.
    pub grid: Vec<(String, Vec<Value>)>,
    /// `[solver]` keys set for every point.
    pub solver: Vec<(String, Value)>,
    pub output_file: Option<PathBuf>,
    pub output_csv: Option<PathBuf>,
}

impl SweepSpec {
    /// Reads a sweep file and its base scene.
    pub fn from_file(path: &Path) -> Result<SweepSpec, SweepSpecError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| SweepSpecError::Io {
            file: origin.clone(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        SweepSpec::from_str_in(&text, &origin, dir)
    }

    /// Parses sweep text; the scene path is resolved against `dir`.
    pub fn from_str_in(text: &str, origin: &str, dir: &Path) -> Result<SweepSpec, SweepSpecError> {
        let invalid = |message: String| SweepSpecError::Invalid {
            file: origin.into(),
            message,
        };
        let table: Table = toml::from_str(text).map_err(|e| SweepSpecError::Syntax {
            file: origin.into(),
            message: crate::scene::toml_error_message(text, &e),
        })?;
        for key in table.keys() {
            if !["scene", "grid", "solver", "output"].contains(&key.as_str()) {
                return Err(invalid(format!(
                    "unknown key `{key}` (a sweep file has scene, [grid], [solver], [output])"
                )));
            }
        }
        let scene_rel = table
            .get("scene")
            .ok_or_else(|| invalid("missing key `scene` (the base scene file)".into()))?
            .as_str()
            .ok_or_else(|| invalid("key `scene`: expected a path string".into()))?;
        let scene_path = dir.join(scene_rel);
        let scene_text =
            std::fs::read_to_string(&scene_path).map_err(|source| SweepSpecError::SceneIo {
                file: origin.into(),
                scene: scene_path.display().to_string(),
                source,
            })?;
        let base: Table = toml::from_str(&scene_text).map_err(|e| SweepSpecError::Syntax {
            file: scene_path.display().to_string(),
            message: crate::scene::toml_error_message(&scene_text, &e),
        })?;
        let grid_table = match table.get("grid") {
            None => {
                return Err(invalid(
                    "missing [grid] (dotted scene keys -> lists of values)".into(),
                ))
            }
            Some(Value::Table(t)) => t,
            Some(_) => return Err(invalid("`grid` must be a table [grid]".into())),
        };
        if grid_table.is_empty() {
            return Err(invalid(
                "[grid] is empty: give at least one dotted key with a list of values".into(),
            ));
        }
        let grid = grid_entries(grid_table.iter()).map_err(invalid)?;
        let solver = match table.get("solver") {
            None => Vec::new(),
            Some(Value::Table(t)) => t
                .iter()
                .map(|(k, v)| (format!("solver.{k}"), v.clone()))
                .collect(),
            Some(_) => return Err(invalid("`solver` must be a table [solver]".into())),
        };
        let (mut output_file, mut output_csv) = (None, None);
        match table.get("output") {
            None => {}
            Some(Value::Table(t)) => {
                for (k, v) in t {
                    let p = v.as_str().map(PathBuf::from).ok_or_else(|| {
                        invalid(format!("[output] key `{k}`: expected a path string"))
                    })?;
                    match k.as_str() {
                        "file" => output_file = Some(p),
                        "csv" => output_csv = Some(p),
                        _ => return Err(invalid(format!("unknown key `output.{k}` (file, csv)"))),
                    }
                }
            }
            Some(_) => return Err(invalid("`output` must be a table [output]".into())),
        }
        Ok(SweepSpec {
            origin: origin.into(),
            text: text.into(),
            scene_path,
            scene_text,
            base,
            grid,
            solver,
            output_file,
            output_csv,
        })
    }

    /// A sweep of `scene` over `grid` (dotted key -> list of values, as a sweep file's `[grid]`)
    /// without files: keys sorted alphabetically as in a file, `origin` naming the sweep in
    /// errors, the sweep text the grid as TOML (so [`Self::hash`] identifies it).
    pub fn over_scene(
        scene: &Scene,
        grid: &Table,
        origin: &str,
    ) -> Result<SweepSpec, SweepSpecError> {
        let invalid = |message: String| SweepSpecError::Invalid {
            file: origin.into(),
            message,
        };
        if grid.is_empty() {
            return Err(invalid(
                "the grid is empty: give at least one dotted key with a list of values".into(),
            ));
        }
        let mut entries: Vec<(&String, &Value)> = grid.iter().collect();
        entries.sort_by(|a, b| a.0.cmp(b.0));
        let grid_list = grid_entries(entries.into_iter()).map_err(invalid)?;
        let base: Table = toml::from_str(&scene.text).map_err(|e| SweepSpecError::Syntax {
            file: scene.origin.clone(),
            message: e.message().to_string(),
        })?;
        let mut wrapper = Table::new();
        wrapper.insert("grid".into(), Value::Table(grid.clone()));
        Ok(SweepSpec {
            origin: origin.into(),
            text: toml::to_string(&wrapper).unwrap_or_default(),
            scene_path: PathBuf::from(&scene.origin),
            scene_text: scene.text.clone(),
            base,
            grid: grid_list,
            solver: Vec::new(),
            output_file: None,
            output_csv: None,
        })
    }

    /// Number of points of the whole grid.
    pub fn point_count(&self) -> usize {
        // Saturating: a grid too large to count is refused by its memory estimate.
        self.grid
            .iter()
            .fold(1usize, |n, (_, v)| n.saturating_mul(v.len()))
    }

    /// The swept keys in order.
    pub fn keys(&self) -> Vec<String> {
        self.grid.iter().map(|(k, _)| k.clone()).collect()
    }

    /// Point `index` (mixed radix, last key fastest).
    pub fn point(&self, index: usize) -> SweepPoint {
        let mut rest = index;
        let mut values = vec![(String::new(), Value::Boolean(false)); self.grid.len()];
        for (slot, (key, list)) in values.iter_mut().zip(&self.grid).rev() {
            *slot = (key.clone(), list[rest % list.len()].clone());
            rest /= list.len();
        }
        SweepPoint { index, values }
    }

    /// The points of a shard (all points without one).
    pub fn points(&self, shard: Option<Shard>) -> Vec<SweepPoint> {
        (0..self.point_count())
            .filter(|&k| shard.is_none_or(|s| s.contains(k)))
            .map(|k| self.point(k))
            .collect()
    }

    /// Sets dotted keys in the base scene (`magsheet sweep --set`), for every point; the base
    /// scene's text (recorded in the results and hashed for `--resume`) becomes the changed
    /// table, so a resumed sweep with other values is refused.
    pub fn set_base_values(&mut self, values: &[(String, Value)]) -> Result<(), SweepSpecError> {
        let origin = self.scene_path.display().to_string();
        for (key, value) in values {
            crate::scene::overrides::check_dotted(key).map_err(|message| {
                SweepSpecError::Invalid {
                    file: origin.clone(),
                    message: format!("--set {key}: {message}"),
                }
            })?;
            set_dotted(&mut self.base, key, value.clone());
            // The command line wins over the sweep file's [solver] keys.
            self.solver.retain(|(k, _)| k != key);
        }
        self.scene_text = toml::to_string(&self.base).unwrap_or_default();
        Ok(())
    }

    /// The scene of a point: the base table with the `[solver]` overrides and the point's values
    /// ([`point_scene`]).
    pub fn scene(&self, point: &SweepPoint) -> Result<Scene, SweepSpecError> {
        point_scene(
            &self.base,
            &self.solver,
            point,
            &self.scene_path.display().to_string(),
            &self.origin,
        )
    }

    /// The `[solver]` keys of the sweep file, set at every point before its values.
    pub fn solver_values(&self) -> &[(String, Value)] {
        &self.solver
    }

    /// FNV-1a 64-bit hash of the sweep text and the base scene text, as 16 hex digits.
    pub fn hash(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in self
            .text
            .bytes()
            .chain([0u8])
            .chain(self.scene_text.bytes())
        {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// The grid as JSON `{key: [values as given]}`.
    pub fn grid_json(&self) -> serde_json::Value {
        serde_json::Value::Object(
            self.grid
                .iter()
                .map(|(k, v)| {
                    (
                        k.clone(),
                        serde_json::Value::Array(v.iter().map(toml_to_json).collect()),
                    )
                })
                .collect(),
        )
    }
}

/// The scene of `point` of a sweep: the base scene table `base` (of the scene named
/// `scene_name`) with `fixed` (a sweep file's `[solver]` keys) and then the point's values set,
/// validated; `sweep` names the sweep in the scene's origin and in the error. Every sweep point's
/// scene is built here, whether the point runs in this process or elsewhere (the Python
/// package's sweeps on an executor send the base scene's text and the values).
pub fn point_scene(
    base: &Table,
    fixed: &[(String, Value)],
    point: &SweepPoint,
    scene_name: &str,
    sweep: &str,
) -> Result<Scene, SweepSpecError> {
    let mut table = base.clone();
    for (key, value) in fixed.iter().chain(&point.values) {
        set_dotted(&mut table, key, value.clone());
    }
    let text = toml::to_string(&table).unwrap_or_default();
    let origin = format!("{scene_name} (point {} of sweep {sweep})", point.index);
    Scene::from_table(table, text, &origin).map_err(|source| SweepSpecError::Scene {
        file: sweep.into(),
        index: point.index,
        values: point.describe(),
        source: Box::new(source),
    })
}

/// Checks the entries of a grid (dotted key -> non-empty list of scalar values) and returns
/// them in the order given; the message names the bad key.
fn grid_entries<'v>(
    entries: impl Iterator<Item = (&'v String, &'v Value)>,
) -> Result<Vec<(String, Vec<Value>)>, String> {
    let mut grid = Vec::new();
    for (key, v) in entries {
        check_dotted(key).map_err(|m| format!("[grid] key `{key}`: {m}"))?;
        let list = v.as_array().ok_or_else(|| {
            format!("[grid] key `{key}`: expected a list of values, e.g. [\"10 Hz\", \"20 Hz\"]")
        })?;
        if list.is_empty() {
            return Err(format!("[grid] key `{key}` has an empty list of values"));
        }
        if let Some(bad) = list.iter().find(|x| x.is_table() || x.is_array()) {
            return Err(format!(
                "[grid] key `{key}`: value {bad} is not a number, string or boolean"
            ));
        }
        grid.push((key.clone(), list.clone()));
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(grid: &str) -> Result<SweepSpec, SweepSpecError> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("base.toml"), crate::scene::BUILTIN_DEFAULT).unwrap();
        let text = format!("scene = \"base.toml\"\n{grid}");
        SweepSpec::from_str_in(&text, "s.toml", dir.path())
    }

    #[test]
    fn points_are_the_cartesian_product_last_key_fastest() {
        let s = spec(
            "[grid]\n\"field.frequency\" = [\"10 Hz\", \"20 Hz\"]\n\"environment.viscosity\" = [\"1 cSt\", \"2 cSt\", \"3 cSt\"]\n",
        )
        .unwrap();
        assert_eq!(s.point_count(), 6);
        assert_eq!(s.keys(), vec!["environment.viscosity", "field.frequency"]);
        // 5 = 2 * 2 + 1: viscosity index 2, frequency index 1.
        let p = s.point(5);
        assert_eq!(
            p.describe(),
            "environment.viscosity = 3 cSt, field.frequency = 20 Hz"
        );
        let p = s.point(3);
        let scene = s.scene(&p).unwrap();
        assert!((scene.environment.viscosity - 2e-6).abs() < 1e-18);
        match scene.field.kind {
            crate::scene::FieldKind::Rotating { frequency, .. } => assert_eq!(frequency, 20.0),
            _ => panic!("rotating expected"),
        }
    }

    #[test]
    fn shards_partition_the_points() {
        let s = spec("[grid]\n\"field.frequency\" = [1, 2, 3, 4, 5, 6, 7]\n").unwrap();
        let mut seen: Vec<usize> = (1..=3)
            .flat_map(|i| s.points(Some(Shard { index: i, count: 3 })))
            .map(|p| p.index)
            .collect();
        seen.sort();
        assert_eq!(seen, (0..7).collect::<Vec<_>>());
        assert!(Shard::parse("0/3").is_err());
        assert!(Shard::parse("4/3").is_err());
        assert!(Shard::parse("x").is_err());
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
    }

    #[test]
    fn bad_sweep_files_are_named_errors() {
        assert!(spec("[grid]\n").unwrap_err().to_string().contains("empty"));
        assert!(spec("").unwrap_err().to_string().contains("[grid]"));
        assert!(spec("[grid]\n\"field.frequency\" = []\n")
            .unwrap_err()
            .to_string()
            .contains("empty list"));
        assert!(spec("[grid]\nfrequency = [1]\n")
            .unwrap_err()
            .to_string()
            .contains("dotted"));
        let s = spec("[grid]\n\"field.frequncy\" = [\"1 Hz\"]\n").unwrap();
        let e = s.scene(&s.point(0)).unwrap_err();
        let chain = crate::error_chain(&e);
        assert!(chain.contains("field.frequncy"), "{chain}");
    }

    #[test]
    fn a_sweep_over_a_scene_equals_the_sweep_file() {
        let file = spec(
            "[grid]\n\"field.frequency\" = [\"10 Hz\", \"20 Hz\"]\n\"environment.viscosity\" = [\"1 cSt\", 2e-6]\n",
        )
        .unwrap();
        let scene = Scene::builtin_default();
        let grid: Table = toml::from_str(
            "\"field.frequency\" = [\"10 Hz\", \"20 Hz\"]\n\"environment.viscosity\" = [\"1 cSt\", 2e-6]\n",
        )
        .unwrap();
        let over = SweepSpec::over_scene(&scene, &grid, "<grid>").unwrap();
        assert_eq!(over.keys(), file.keys());
        for k in 0..file.point_count() {
            assert_eq!(over.point(k), file.point(k));
            let (a, b) = (
                over.scene(&over.point(k)).unwrap(),
                file.scene(&file.point(k)).unwrap(),
            );
            assert_eq!((a.field, a.environment), (b.field, b.environment));
        }
        let bad: Table = toml::from_str("\"field.frequncy\" = [1]\n").unwrap();
        let over = SweepSpec::over_scene(&scene, &bad, "<grid>").unwrap();
        let e = crate::error_chain(&over.scene(&over.point(0)).unwrap_err());
        assert!(e.contains("field.frequncy"), "{e}");
        let empty: Table = toml::from_str("\"field.frequency\" = []\n").unwrap();
        let e = SweepSpec::over_scene(&scene, &empty, "<grid>").unwrap_err();
        assert!(e.to_string().contains("field.frequency"), "{e}");
    }

    #[test]
    fn hash_changes_with_the_text() {
        let a = spec("[grid]\n\"field.frequency\" = [1]\n").unwrap();
        let b = spec("[grid]\n\"field.frequency\" = [2]\n").unwrap();
        assert_ne!(a.hash(), b.hash());
        assert_eq!(a.hash(), a.clone().hash());
    }
}
