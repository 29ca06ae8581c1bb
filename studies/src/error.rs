//! The studies crate's error type.

use beaver_model::{ModelError, line_of};
use trim_lin::TrimError;

/// Errors of the CLI, the study files and the studies.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A TOML file is malformed or has a missing, unknown or mistyped key.
    #[error(transparent)]
    File(#[from] beaver_model::FileError),
    /// A value is out of its allowed range.
    #[error("{context}: `{field}` {message}")]
    Invalid {
        /// The file or command.
        context: String,
        /// The key or option.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// No study has that name.
    #[error("unknown study `{name}`; known studies: {}", known.join(", "))]
    UnknownStudy {
        /// The name asked for.
        name: String,
        /// Every known study.
        known: Vec<String>,
    },
    /// Trim failed.
    #[error(transparent)]
    Trim(#[from] TrimError),
    /// The model or a simulation failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A runway or VOR file, or a radio-navigation setting, is invalid.
    #[error(transparent)]
    Radionav(#[from] radionav::RadionavError),
    /// The autopilot (gain set, scenario or closed-loop flight) failed.
    #[error(transparent)]
    Autopilot(#[from] autopilot::AutopilotError),
    /// A turbulence or wind setting is invalid.
    #[error(transparent)]
    Atmosphere(#[from] atmosphere_turbulence::AtmosphereError),
    /// A simulation file's flight left the aerodynamic model's validity and was stopped (the
    /// command line's `--allow-outside-validity` flies on, with a warning).
    #[error("{0} (`--allow-outside-validity` flies on, with a warning)")]
    OutsideValidity(beaver_model::ValidityWarning),
    /// A failure described by its message (a study's header, a panic).
    #[error("{0}")]
    Failed(String),
    /// A figure could not be rendered.
    #[error("figure {name}: {message}")]
    Figure {
        /// The figure's file stem.
        name: String,
        /// What went wrong.
        message: String,
    },
}

impl StudyError {
    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, e: std::io::Error) -> Self {
        StudyError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

/// Parses TOML text into `T`, turning errors into a [`beaver_model::FileError`] with file and line;
/// a message that names no key (a wrong type: "invalid type: string, expected f64") gets the
/// dotted key of the value it is about.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, StudyError> {
    toml::from_str(text).map_err(|e| {
        let message = e.message().trim().to_string();
        let key = e
            .span()
            .filter(|_| !message.contains('`'))
            .and_then(|s| key_path_at(text, s.start));
        StudyError::File(beaver_model::FileError::Parse {
            file: file.to_string(),
            line: e.span().map_or(1, |s| line_of(text, s.start)),
            message: match key {
                Some(k) => format!("`{k}`: {message}"),
                None => message,
            },
        })
    })
}

/// A visitor of a TOML document's keys: `(dotted path, key span, value span)`.
type KeyVisitor<'a> = dyn FnMut(&str, std::ops::Range<usize>, std::ops::Range<usize>) + 'a;

/// Calls `visit(path, key span, value span)` for every key of a TOML document, with dotted
/// paths (`simulation.step_s`, `inputs[2].duration_s`).
fn visit_keys(text: &str, visit: &mut KeyVisitor<'_>) {
    use toml::de::{DeTable, DeValue};
    fn walk(table: &DeTable, prefix: &str, visit: &mut KeyVisitor<'_>) {
        for (k, v) in table {
            let path = if prefix.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{prefix}.{}", k.get_ref())
            };
            visit(&path, k.span(), v.span());
            match v.get_ref() {
                DeValue::Table(t) => walk(t, &path, visit),
                DeValue::Array(a) => {
                    for (i, e) in a.iter().enumerate() {
                        let item = format!("{path}[{i}]");
                        visit(&item, e.span(), e.span());
                        if let DeValue::Table(t) = e.get_ref() {
                            walk(t, &item, visit);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    if let Ok(table) = DeTable::parse(text) {
        walk(table.get_ref(), "", visit);
    }
}

/// The dotted path of the innermost key whose key or value holds byte `offset`.
pub fn key_path_at(text: &str, offset: usize) -> Option<String> {
    let mut found = None;
    visit_keys(text, &mut |path, key, value| {
        if key.contains(&offset) || value.contains(&offset) {
            found = Some(path.to_string());
        }
    });
    found
}

/// 1-based line of the key at dotted `path` (`inputs[1].duration_s`), if the text has it.
pub fn key_line(text: &str, path: &str) -> Option<usize> {
    let mut found = None;
    visit_keys(text, &mut |p, key, _| {
        if p == path && found.is_none() {
            found = Some(line_of(text, key.start));
        }
    });
    found
}

/// The first key of a TOML document named `name` (at any depth: `altitude_m` finds
/// `trim.altitude_m`), as its dotted path and 1-based line.
pub fn key_named(text: &str, name: &str) -> Option<(String, usize)> {
    let mut found = None;
    visit_keys(text, &mut |p, key, _| {
        let last = p.rsplit('.').next().unwrap_or(p);
        if last == name && found.is_none() {
            found = Some((p.to_string(), line_of(text, key.start)));
        }
    });
    found
}

/// Reads and parses a TOML file.
pub fn load_toml<T: serde::de::DeserializeOwned>(path: &std::path::Path) -> Result<T, StudyError> {
    let text = std::fs::read_to_string(path).map_err(|e| StudyError::io(path, e))?;
    parse_toml(&text, &path.display().to_string())
}
