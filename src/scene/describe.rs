//! Descriptions of the scene format generated from the key tables ([`super::keys`]):
//! the commented scene of `magsheet init`, the resolved listing of `magsheet check`, the JSON
//! Schema (`docs/scene.schema.json`) and the key reference (`docs/scene.md`).
use serde_json::{json, Value as Json};
use toml::{Table, Value};

use super::keys::{self, Def, Key, Kind, Section};
use super::units::{value_quantity, Dimension};
use super::{Scene, SceneError, BUILTIN_DEFAULT, SECTIONS};

/// The scenes `magsheet init --example NAME` starts from: name, what it is, its TOML text.
pub const EXAMPLES: &[(&str, &str, &str)] = &[
    (
        "default",
        "the built-in default: the floating Table-1 sheet in a 9 mT field rotating at 40 Hz",
        BUILTIN_DEFAULT,
    ),
    (
        "floating",
        "the floating Table-1 sheet swimming on water (scenes/run_floating_table1.toml)",
        include_str!("../../scenes/run_floating_table1.toml"),
    ),
    (
        "submerged",
        "the Fig. 10 sheet swimming under water (scenes/run_submerged_fig10.toml)",
        include_str!("../../scenes/run_submerged_fig10.toml"),
    ),
    (
        "underwater-frame",
        "the Fig. 12 sheet clamped on a free frame under water (scenes/run_underwater_fig12.toml)",
        include_str!("../../scenes/run_underwater_fig12.toml"),
    ),
    (
        "cantilever",
        "a cantilever for `magsheet response` with the unsteady fluid (scenes/cantilever_fig10.toml)",
        include_str!("../../scenes/cantilever_fig10.toml"),
    ),
];

/// The text of example `name`, or an error listing the names (with the nearest one).
pub fn example(name: &str) -> Result<&'static str, String> {
    EXAMPLES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, text)| *text)
        .ok_or_else(|| {
            let names: Vec<&str> = EXAMPLES.iter().map(|(n, _, _)| *n).collect();
            let hint = keys::closest(name, names.iter().copied())
                .map(|n| format!("; did you mean \"{n}\"?"))
                .unwrap_or_default();
            format!(
                "unknown example \"{name}\": use one of {}{hint}",
                names.join(", ")
            )
        })
}

/// The unit of a key as the docs show it.
fn unit_text(k: &Key) -> String {
    match k.kind {
        Kind::Quantity(Dimension::Dimensionless) => "number".into(),
        Kind::Quantity(d) => d.si_symbol().into(),
        Kind::Count { .. } => "integer".into(),
        Kind::Bool => "true/false".into(),
        Kind::Choice(names) => names()
            .iter()
            .map(|n| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(" | "),
        Kind::Path => "path".into(),
        Kind::Grid => "\"NxM\" or [N, M]".into(),
        Kind::Band => "[low, high] Hz".into(),
        Kind::Points => "[[x, y], ...] m".into(),
        Kind::List(d) => format!("[{}, ...]", d.si_symbol()),
        Kind::Choices(names) => format!(
            "[{}, ...]",
            names()
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(" | ")
        ),
    }
}

fn default_text(k: &Key) -> String {
    match k.default {
        Def::Required => "required".into(),
        Def::Toml(src) => src.into(),
        Def::Derived(what) => what.into(),
    }
}

/// A scene file listing every key with its meaning, unit and default: the keys `example_text`
/// sets are written with its values, every other key as a commented default. It parses back to
/// the same scene as `example_text`.
pub fn init_text(example_text: &str, origin: &str) -> Result<String, SceneError> {
    // Validate first: the template is only written for a scene that parses.
    let scene = Scene::from_toml_str(example_text, origin)?;
    let table: Table = toml::from_str(example_text).unwrap_or_default();
    let mut out = String::from(
        "# A magsheet scene written by `magsheet init`. Every key is listed with its unit and\n\
         # default; the keys of this scene are set, the others are commented out at their\n\
         # default. Quantities take a unit (\"4.59 mm\", \"9 mT\") or are plain SI numbers.\n\
         # Check it with `magsheet check FILE`.\n",
    );
    let header: Vec<&str> = example_text
        .lines()
        .take_while(|l| l.trim().is_empty() || l.starts_with('#'))
        .filter(|l| l.starts_with('#'))
        .collect();
    if !header.is_empty() {
        out.push_str("#\n");
        for l in header {
            out.push_str(l);
            out.push('\n');
        }
    }
    for sec in SECTIONS {
        out.push_str(&init_section(
            sec,
            table.get(sec.name).and_then(Value::as_table),
        ));
    }
    debug_assert!(Scene::from_toml_str(&out, origin).is_ok_and(|s| s.sheet == scene.sheet));
    Ok(out)
}

fn init_section(sec: &Section, given: Option<&Table>) -> String {
    let mut out = format!("\n[{}]\n# {}\n", sec.name, sec.doc);
    for k in sec.keys {
        out.push_str(&format!(
            "# {} ({}): {}. Default: {}.\n",
            k.name(),
            unit_text(k),
            k.doc,
            default_text(k)
        ));
        match (given.and_then(|t| t.get(k.name())), k.default) {
            (Some(v), _) => out.push_str(&format!("{} = {v}\n", k.name())),
            (None, Def::Toml(src)) => out.push_str(&format!("# {} = {src}\n", k.name())),
            (None, _) => {}
        }
    }
    out
}

/// Where a key's value came from in `magsheet check`.
fn source(scene_table: &Table, k: &Key) -> (&'static str, Option<Value>) {
    let given = scene_table
        .get(k.section())
        .and_then(Value::as_table)
        .and_then(|t| t.get(k.name()))
        .cloned();
    match (given, k.default_value()) {
        (Some(v), _) => ("file", Some(v)),
        (None, Some(v)) => ("default", Some(v)),
        (None, None) => ("not set", None),
    }
}

/// The SI value of a quantity key's value (None for other kinds).
fn si_value(k: &Key, v: &Value) -> Option<f64> {
    let Kind::Quantity(dim) = k.kind else {
        return None;
    };
    value_quantity(v, dim)?.ok()
}

/// `magsheet check --json`: every key with its value, SI value, unit and source, the resolved
/// parameters `resolved` (`crate::assemble::resolved::resolved_parameters`), the ignored keys
/// and the warnings.
pub fn check_json(scene: &Scene, resolved: Json) -> Json {
    let table: Table = toml::from_str(&scene.text).unwrap_or_default();
    let keys: Vec<Json> = keys::all_keys()
        .map(|k| {
            let (src, v) = source(&table, k);
            json!({
                "key": k.key,
                "value": v.as_ref().map(|v| serde_json::to_value(v).unwrap_or(Json::Null)),
                "si": v.as_ref().and_then(|v| si_value(k, v)),
                "unit": k.si_unit(),
                "source": src,
                "default": default_text(k),
            })
        })
        .collect();
    json!({
        "origin": scene.origin,
        "valid": true,
        "keys": keys,
        "resolved": resolved,
        "ignored_keys": scene.ignored_keys,
        "ignored_by_statics": scene.ignored_by_statics(),
        "warnings": scene.warnings,
    })
}

fn short(x: f64) -> String {
    super::units::number_text(x)
}

/// `magsheet check`: the resolved value of every key, with its unit and where it came from.
pub fn check_text(scene: &Scene) -> String {
    let table: Table = toml::from_str(&scene.text).unwrap_or_default();
    let mut out = format!("{}: valid scene\n", scene.origin);
    for sec in SECTIONS {
        out.push_str(&format!("[{}]\n", sec.name));
        for k in sec.keys {
            let (src, v) = source(&table, k);
            let line = match (&v, v.as_ref().and_then(|v| si_value(k, v))) {
                (Some(v), Some(si)) => format!("{v} = {} {}", short(si), k.si_unit()),
                (Some(v), None) => v.to_string(),
                (None, _) => format!("({})", default_text(k)),
            };
            out.push_str(&format!(
                "  {:<20} {:<40} {src}\n",
                k.name(),
                line.trim_end()
            ));
        }
    }
    for k in &scene.ignored_keys {
        out.push_str(&format!(
            "note: key `{k}` is not used by this scene's physics\n"
        ));
    }
    out
}

/// A regular expression for a quantity string of `dim` ("4.59 mm", "9mT", "1e-3").
fn quantity_pattern(dim: Dimension) -> String {
    let units: Vec<String> = dim.unit_symbols().map(regex_escape).collect();
    format!(
        r"^\s*[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?\s*({})?\s*$",
        units.join("|")
    )
}

fn regex_escape(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            let special = "\\^$.|?*+()[]{}".contains(c);
            special.then_some('\\').into_iter().chain([c])
        })
        .collect()
}

fn key_schema(k: &Key) -> Json {
    let mut s = match k.kind {
        Kind::Quantity(dim) => {
            let mut number = json!({"type": "number"});
            match k.bound {
                keys::Bound::Positive => number["exclusiveMinimum"] = json!(0),
                keys::Bound::NonNegative => number["minimum"] = json!(0),
                keys::Bound::Any => {}
            }
            if dim == Dimension::Dimensionless {
                number
            } else {
                json!({"anyOf": [number,
                    {"type": "string", "pattern": quantity_pattern(dim)}]})
            }
        }
        Kind::Count { min, max } => {
            let mut c = json!({"type": "integer", "minimum": min});
            if max < i64::MAX {
                c["maximum"] = json!(max);
            }
            c
        }
        Kind::Bool => json!({"type": "boolean"}),
        Kind::Choice(names) => json!({"type": "string", "enum": names()}),
        Kind::Path => json!({"type": "string"}),
        Kind::Grid => json!({"anyOf": [
            {"type": "string", "pattern": r"^\s*[0-9]+\s*[xX]\s*[0-9]+\s*$"},
            {"type": "array", "items": {"type": "integer", "minimum": 1},
             "minItems": 2, "maxItems": 2}]}),
        Kind::Band => json!({"type": "array", "minItems": 2, "maxItems": 2, "items": {"anyOf": [
            {"type": "number", "exclusiveMinimum": 0},
            {"type": "string", "pattern": quantity_pattern(Dimension::Frequency)}]}}),
        Kind::Points => json!({"type": "array", "items": {"type": "array", "minItems": 2,
            "maxItems": 2, "items": {"anyOf": [{"type": "number"},
            {"type": "string", "pattern": quantity_pattern(Dimension::Length)}]}}}),
        Kind::List(dim) => json!({"type": "array", "minItems": 1, "items": {"anyOf": [
            {"type": "number"}, {"type": "string", "pattern": quantity_pattern(dim)}]}}),
        Kind::Choices(names) => json!({"type": "array", "minItems": 1,
            "items": {"type": "string", "enum": names()}}),
    };
    let unit = match k.si_unit() {
        "" => String::new(),
        u => format!(" Unit: {u}."),
    };
    s["description"] = json!(format!("{}.{unit} Default: {}.", k.doc, default_text(k)));
    if let Some(v) = k.default_value() {
        s["default"] = serde_json::to_value(v).unwrap_or(Json::Null);
    }
    s
}

/// The JSON Schema (draft 2020-12) of a scene file read as JSON (TOML tables as objects).
pub fn json_schema() -> Json {
    let mut properties = serde_json::Map::new();
    for sec in SECTIONS {
        let props: serde_json::Map<String, Json> = sec
            .keys
            .iter()
            .map(|k| (k.name().to_string(), key_schema(k)))
            .collect();
        let required: Vec<&str> = sec
            .keys
            .iter()
            .filter(|k| matches!(k.default, Def::Required))
            .map(|k| k.name())
            .collect();
        properties.insert(
            sec.name.into(),
            json!({"type": "object", "description": sec.doc, "additionalProperties": false,
                   "required": required, "properties": props}),
        );
    }
    // The experiment sections are read (and their values checked) by their own commands; the
    // schema lists their keys.
    for (sec, command) in [
        (&super::path::SECTION, "track"),
        (&super::mill::SECTION, "mill"),
    ] {
        let props: serde_json::Map<String, Json> = sec
            .keys
            .iter()
            .map(|k| {
                let description = format!("see `magsheet {command}`");
                (k.name().to_string(), json!({ "description": description }))
            })
            .collect();
        properties.insert(
            sec.name.into(),
            json!({"type": "object", "description": sec.doc, "additionalProperties": false,
                   "properties": props}),
        );
    }
    let required: Vec<&str> = SECTIONS
        .iter()
        .filter(|s| s.required)
        .map(|s| s.name)
        .collect();
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "magsheet scene",
        "description": "A magsheet scene file (TOML). Generated from the key tables in src/scene/ \
                        by `magsheet schema`; do not edit by hand.",
        "type": "object",
        "additionalProperties": false,
        "required": required,
        "properties": properties,
    })
}

/// The JSON Schema as the text of docs/scene.schema.json (pretty-printed, newline-terminated).
pub fn json_schema_text() -> String {
    let mut text = serde_json::to_string_pretty(&json_schema()).unwrap_or_default();
    text.push('\n');
    text
}

/// The key reference docs/scene.md.
pub fn markdown() -> String {
    let mut out = String::from(
        "# Scene files\n\n\
         Generated by `magsheet schema --markdown` from the key tables in `src/scene/` (a test \
         checks that this file matches them). The JSON Schema of the same tables is \
         [scene.schema.json](scene.schema.json).\n\n\
         A scene is a TOML file of the sections below. Quantities take a unit as a string \
         (\"4.59 mm\", \"9 mT\", \"40 Hz\", \"1 cSt\", \"45 kA/m\", \"0.165 MPa\", \"36 deg\") or \
         are plain SI numbers; a plain number outside the key's plausible range is accepted with \
         a warning naming the unit it was probably meant in. Unknown keys are refused with the \
         nearest known key; keys the chosen physics does not use are accepted and listed. \
         `magsheet init` writes a scene with every key, `magsheet check SCENE` prints the \
         resolved values, and `--set section.key=value` changes a key on the command line.\n\n\
         Used by: S = statics (`magsheet statics`), D = dynamics (`run`, `sweep`, `response`).\n",
    );
    for sec in SECTIONS {
        let req = if sec.required { " (required)" } else { "" };
        out.push_str(&format!(
            "\n## `[{}]`{req}\n\n{}\n\n| key | unit / values | default | used by | plain-number range | meaning |\n|---|---|---|---|---|---|\n",
            sec.name, sec.doc
        ));
        for k in sec.keys {
            let used = match (k.statics, k.dynamics) {
                (true, true) => "S, D",
                (true, false) => "S",
                (false, true) => "D",
                (false, false) => "-",
            };
            let range = k
                .plausible
                .map(|p| format!("{:e} to {:e} {}", p.low, p.high, k.si_unit()))
                .unwrap_or_default();
            out.push_str(&format!(
                "| `{}` | {} | {} | {used} | {range} | {} |\n",
                k.name(),
                unit_text(k).replace('|', "or"),
                default_text(k).replace('|', "or"),
                k.doc.replace('|', "\\|")
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_init_text_parses_back_to_the_example() {
        for (name, _, text) in EXAMPLES {
            let origin = format!("{name}.toml");
            let original = Scene::from_toml_str(text, &origin).unwrap();
            let written = init_text(text, &origin).unwrap();
            let mut again = Scene::from_toml_str(&written, &origin)
                .unwrap_or_else(|e| panic!("{name}: {e}\n{written}"));
            again.text = original.text.clone();
            assert_eq!(again, original, "{name}");
            // Every key of every section is in the text (set or described).
            for k in keys::all_keys() {
                assert!(
                    written.contains(&format!("\n# {} (", k.name())),
                    "{name}: {}",
                    k.key
                );
            }
        }
    }

    /// docs/scene.schema.json and docs/scene.md are the generated text of the key tables
    /// (regenerate with `magsheet schema -o docs/scene.schema.json --force` and
    /// `magsheet schema --markdown -o docs/scene.md --force`).
    #[test]
    fn docs_match_the_key_tables() {
        let docs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
        for (file, text) in [
            ("scene.schema.json", json_schema_text()),
            ("scene.md", markdown()),
        ] {
            let on_disk = std::fs::read_to_string(docs.join(file)).unwrap_or_default();
            assert!(
                on_disk == text,
                "docs/{file} is not what the key tables generate: regenerate it with `magsheet schema`"
            );
        }
    }

    #[test]
    fn unknown_example_names_the_nearest() {
        let e = example("cantilevr").unwrap_err();
        assert!(e.contains("\"cantilever\""), "{e}");
    }

    #[test]
    fn quantity_pattern_escapes_units() {
        assert_eq!(regex_escape("m^2/s"), r"m\^2/s");
        assert_eq!(regex_escape("Pa*s"), r"Pa\*s");
    }
}
