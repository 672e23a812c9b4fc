//! Reads typed values out of a scene table, driven by the [`Key`] tables: the key gives the
//! dimension, the bound and the default; errors name the key and the file. Plain numbers outside
//! a key's plausible range are collected as warnings.
use std::cell::RefCell;
use std::path::PathBuf;

use toml::{Table, Value};

use super::keys::{self, Bound, Key, Kind};
use super::units::{value_quantity, Dimension};
use super::SceneError;
use crate::names::Named;

/// A scene table with its file name (for errors) and the warnings found while reading.
pub struct Reader<'a> {
    pub table: &'a Table,
    pub file: &'a str,
    pub warnings: RefCell<Vec<String>>,
}

impl<'a> Reader<'a> {
    pub fn new(table: &'a Table, file: &'a str) -> Reader<'a> {
        Reader {
            table,
            file,
            warnings: RefCell::new(Vec::new()),
        }
    }

    /// The value of a dotted key as written in the file.
    pub fn get(&self, key: &str) -> Option<&Value> {
        let (sec, name) = key.split_once('.')?;
        self.table.get(sec)?.as_table()?.get(name)
    }

    pub fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    /// The value as written, or the key's default.
    fn value(&self, key: &Key) -> Option<Value> {
        self.get(key.key).cloned().or_else(|| key.default_value())
    }

    pub fn bad(
        &self,
        key: &str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> SceneError {
        SceneError::BadValue {
            file: self.file.into(),
            key: key.into(),
            value: value_text(value),
            reason: reason.into(),
        }
    }

    pub fn missing(&self, key: &str) -> SceneError {
        SceneError::MissingKey {
            file: self.file.into(),
            key: key.into(),
        }
    }

    pub fn wrong(&self, key: &str, expected: &'static str) -> SceneError {
        SceneError::WrongType {
            file: self.file.into(),
            key: key.into(),
            expected,
        }
    }

    fn unit_error(&self, key: &str, source: super::units::UnitError) -> SceneError {
        SceneError::BadUnit {
            file: self.file.into(),
            key: key.into(),
            reason: source,
        }
    }

    /// A quantity key (its default when absent; None when absent without a default).
    pub fn quantity(&self, key: &Key) -> Result<Option<f64>, SceneError> {
        let Kind::Quantity(dim) = key.kind else {
            unreachable!("{} is not a quantity key", key.key)
        };
        let Some(v) = self.value(key) else {
            return Ok(None);
        };
        let x = match value_quantity(&v, dim) {
            Some(x) => x.map_err(|e| self.unit_error(key.key, e))?,
            None => {
                return Err(self.wrong(key.key, "a number or a quantity string such as \"4.59 mm\""))
            }
        };
        if !x.is_finite() {
            return Err(self.bad(key.key, x, "must be finite"));
        }
        match key.bound {
            Bound::Positive if x <= 0.0 => return Err(self.bad(key.key, &v, "must be positive")),
            Bound::NonNegative if x < 0.0 => {
                return Err(self.bad(key.key, &v, "must not be negative"))
            }
            _ => {}
        }
        if matches!(v, Value::Integer(_) | Value::Float(_)) && self.has(key.key) {
            if let Some(w) = key.plausibility_warning(x) {
                self.warnings.borrow_mut().push(w);
            }
        }
        Ok(Some(x))
    }

    /// A quantity key that is present or has a default.
    pub fn required(&self, key: &Key) -> Result<f64, SceneError> {
        self.quantity(key)?.ok_or_else(|| self.missing(key.key))
    }

    /// A choice among the spellings of `T` (its default when absent).
    pub fn choice<T: Named>(&self, key: &Key) -> Result<Option<T>, SceneError> {
        let Some(v) = self.value(key) else {
            return Ok(None);
        };
        let s = v.as_str().ok_or_else(|| self.wrong(key.key, "a string"))?;
        T::from_name(s).map(Some).ok_or_else(|| {
            let names = keys::names::<T>();
            let hint = match keys::closest(s, names.iter().copied()) {
                Some(n) => format!("; did you mean \"{n}\"?"),
                None => String::new(),
            };
            self.bad(
                key.key,
                format!("\"{s}\""),
                format!("must be one of {}{hint}", names.join(", ")),
            )
        })
    }

    /// A choice that must be present.
    pub fn required_choice<T: Named>(&self, key: &Key) -> Result<T, SceneError> {
        self.choice(key)?.ok_or_else(|| self.missing(key.key))
    }

    /// An integer key within the key's `min..=max` (its default when absent).
    pub fn count(&self, key: &Key) -> Result<Option<usize>, SceneError> {
        let Kind::Count { min, .. } = key.kind else {
            unreachable!("{} is not a count key", key.key)
        };
        let Some(v) = self.value(key) else {
            return Ok(None);
        };
        let i = v
            .as_integer()
            .ok_or_else(|| self.wrong(key.key, "an integer"))?;
        if i < min {
            return Err(self.bad(key.key, i, format!("must be at least {min}")));
        }
        Ok(Some(i as usize))
    }

    pub fn boolean(&self, key: &Key) -> Result<Option<bool>, SceneError> {
        let Some(v) = self.value(key) else {
            return Ok(None);
        };
        v.as_bool()
            .map(Some)
            .ok_or_else(|| self.wrong(key.key, "true or false"))
    }

    pub fn path(&self, key: &Key) -> Result<Option<PathBuf>, SceneError> {
        let Some(v) = self.value(key) else {
            return Ok(None);
        };
        v.as_str()
            .map(|s| Some(PathBuf::from(s)))
            .ok_or_else(|| self.wrong(key.key, "a path string"))
    }

    /// A Stokeslet grid, `"48x12"` or `[48, 12]`.
    pub fn grid(&self, key: &Key) -> Result<Option<(usize, usize)>, SceneError> {
        match self.get(key.key) {
            None => Ok(None),
            Some(v @ Value::String(text)) => {
                let mut it = text.split(['x', 'X']).map(|p| p.trim().parse::<usize>());
                match (it.next(), it.next(), it.next()) {
                    (Some(Ok(a)), Some(Ok(b)), None) if a > 0 && b > 0 => Ok(Some((a, b))),
                    _ => Err(self.bad(key.key, v, "\"NxM\" or [N, M], positive")),
                }
            }
            Some(v) => {
                let a = v
                    .as_array()
                    .filter(|a| a.len() == 2)
                    .ok_or_else(|| self.wrong(key.key, "[n_length, n_width]"))?;
                let n: Vec<i64> = a.iter().filter_map(|x| x.as_integer()).collect();
                if n.len() != 2 || n.iter().any(|&k| k < 1) {
                    return Err(self.bad(key.key, v, "two positive integers"));
                }
                Ok(Some((n[0] as usize, n[1] as usize)))
            }
        }
    }

    /// A frequency band `[low, high]`, 0 < low < high.
    pub fn band(&self, key: &Key) -> Result<Option<(f64, f64)>, SceneError> {
        let Some(v) = self.get(key.key) else {
            return Ok(None);
        };
        let expected = "[low, high] frequencies";
        let pair = v
            .as_array()
            .filter(|a| a.len() == 2)
            .ok_or_else(|| self.wrong(key.key, expected))?;
        let mut f = [0.0; 2];
        for (i, item) in pair.iter().enumerate() {
            f[i] = value_quantity(item, Dimension::Frequency)
                .ok_or_else(|| self.wrong(key.key, expected))?
                .map_err(|e| self.unit_error(key.key, e))?;
        }
        if !(f[0] > 0.0 && f[1] > f[0] && f[1].is_finite()) {
            return Err(self.bad(key.key, v, "needs 0 < low < high"));
        }
        Ok(Some((f[0], f[1])))
    }
}

/// A refused value as the message shows it; a number that f64's `Display` writes out in full
/// (it never uses an exponent: 1e300 is 301 digits) is shortened ([`super::units::number_text`]).
fn value_text(value: impl std::fmt::Display) -> String {
    let text = value.to_string();
    match text.parse::<f64>() {
        Ok(x) if text.len() > 16 => super::units::number_text(x),
        _ => text,
    }
}
