//! A TOML table reader that knows the key path it is at.
//!
//! serde's TOML errors name a line but not the full key path, and they cannot say "must be
//! positive". This reader walks a parsed [`toml::Table`], records which keys were read and
//! reports unknown keys, so every error says `file: key 'uplift[1].m_r' must be positive, got
//! -5.4e6`.

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::path::Path;

use crate::error::ModelError;

/// A view of one TOML table at a known key path.
pub(crate) struct TableReader<'a> {
    file: &'a Path,
    prefix: String,
    table: &'a toml::Table,
    used: RefCell<BTreeSet<String>>,
}

impl<'a> TableReader<'a> {
    /// The root table of `file`.
    pub(crate) fn root(file: &'a Path, table: &'a toml::Table) -> Self {
        TableReader {
            file,
            prefix: String::new(),
            table,
            used: RefCell::new(BTreeSet::new()),
        }
    }

    /// The full dotted path of `key` in this table.
    pub(crate) fn path_of(&self, key: &str) -> String {
        if self.prefix.is_empty() {
            key.to_string()
        } else {
            format!("{}.{}", self.prefix, key)
        }
    }

    /// An error about `key` of this table.
    pub(crate) fn error(&self, key: &str, problem: impl Into<String>) -> ModelError {
        ModelError::Key {
            path: self.file.to_path_buf(),
            key: self.path_of(key),
            problem: problem.into(),
        }
    }

    fn get(&self, key: &str) -> Option<&'a toml::Value> {
        self.used.borrow_mut().insert(key.to_string());
        self.table.get(key)
    }

    /// An optional number (integers are accepted as numbers). NaN and infinities are errors.
    pub(crate) fn number_opt(&self, key: &str) -> Result<Option<f64>, ModelError> {
        match self.get(key) {
            None => Ok(None),
            Some(toml::Value::Float(x)) => {
                if x.is_finite() {
                    Ok(Some(*x))
                } else {
                    Err(self.error(key, format!("must be a finite number, got {x}")))
                }
            }
            Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
            Some(other) => {
                Err(self.error(key, format!("must be a number, got a {}", other.type_str())))
            }
        }
    }

    /// A required number.
    pub(crate) fn number(&self, key: &str, what: &str) -> Result<f64, ModelError> {
        self.number_opt(key)?
            .ok_or_else(|| self.error(key, format!("is missing ({what})")))
    }

    /// A required, strictly positive number.
    pub(crate) fn positive(&self, key: &str, what: &str) -> Result<f64, ModelError> {
        let x = self.number(key, what)?;
        self.check_positive(key, x)
    }

    /// An optional, strictly positive number.
    pub(crate) fn positive_opt(&self, key: &str) -> Result<Option<f64>, ModelError> {
        match self.number_opt(key)? {
            None => Ok(None),
            Some(x) => self.check_positive(key, x).map(Some),
        }
    }

    /// An optional number that must not be negative.
    pub(crate) fn non_negative_opt(&self, key: &str) -> Result<Option<f64>, ModelError> {
        match self.number_opt(key)? {
            Some(x) if x < 0.0 => Err(self.error(key, format!("must not be negative, got {x}"))),
            other => Ok(other),
        }
    }

    /// A required number in the half-open range `[lo, hi)`.
    pub(crate) fn in_range(
        &self,
        key: &str,
        what: &str,
        lo: f64,
        hi: f64,
    ) -> Result<f64, ModelError> {
        let x = self.number(key, what)?;
        if x < lo || x >= hi {
            return Err(self.error(key, format!("must be in [{lo}, {hi}), got {x}")));
        }
        Ok(x)
    }

    fn check_positive(&self, key: &str, x: f64) -> Result<f64, ModelError> {
        if x <= 0.0 {
            Err(self.error(key, format!("must be positive, got {x}")))
        } else {
            Ok(x)
        }
    }

    /// An optional string.
    pub(crate) fn string_opt(&self, key: &str) -> Result<Option<&'a str>, ModelError> {
        match self.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.as_str())),
            Some(other) => {
                Err(self.error(key, format!("must be a string, got a {}", other.type_str())))
            }
        }
    }

    /// An optional sub-table `[key]`.
    pub(crate) fn table_opt(&self, key: &str) -> Result<Option<TableReader<'a>>, ModelError> {
        match self.get(key) {
            None => Ok(None),
            Some(toml::Value::Table(t)) => Ok(Some(TableReader {
                file: self.file,
                prefix: self.path_of(key),
                table: t,
                used: RefCell::new(BTreeSet::new()),
            })),
            Some(other) => Err(self.error(
                key,
                format!("must be a table [{key}], got a {}", other.type_str()),
            )),
        }
    }

    /// A required sub-table `[key]`.
    pub(crate) fn table(&self, key: &str, what: &str) -> Result<TableReader<'a>, ModelError> {
        self.table_opt(key)?
            .ok_or_else(|| self.error(key, format!("is missing: add a [{key}] table ({what})")))
    }

    /// A required, non-empty array of tables `[[key]]`.
    pub(crate) fn array_of_tables(
        &self,
        key: &str,
        what: &str,
    ) -> Result<Vec<TableReader<'a>>, ModelError> {
        let arr = match self.get(key) {
            None => {
                return Err(self.error(
                    key,
                    format!("is missing: add at least one [[{key}]] table ({what})"),
                ))
            }
            Some(toml::Value::Array(a)) => a,
            Some(other) => {
                return Err(self.error(
                    key,
                    format!(
                        "must be an array of tables [[{key}]], got a {}",
                        other.type_str()
                    ),
                ))
            }
        };
        if arr.is_empty() {
            return Err(self.error(key, format!("must hold at least one entry ({what})")));
        }
        arr.iter()
            .enumerate()
            .map(|(i, v)| match v {
                toml::Value::Table(t) => Ok(TableReader {
                    file: self.file,
                    prefix: format!("{}[{}]", self.path_of(key), i),
                    table: t,
                    used: RefCell::new(BTreeSet::new()),
                }),
                other => Err(self.error(
                    &format!("{key}[{i}]"),
                    format!("must be a table, got a {}", other.type_str()),
                )),
            })
            .collect()
    }

    /// Fails on the first key of this table that was never read: an unknown key is a typo
    /// until proven otherwise. Call it after every key of the table has been asked for.
    pub(crate) fn finish(self) -> Result<(), ModelError> {
        let used = self.used.borrow();
        for key in self.table.keys() {
            if !used.contains(key.as_str()) {
                let known: Vec<&str> = used.iter().map(String::as_str).collect();
                return Err(self.error(
                    key,
                    format!("is not a known key here (known keys: {})", known.join(", ")),
                ));
            }
        }
        Ok(())
    }
}
