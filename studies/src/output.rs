//! Writing results: atomic files and CSV tables.
//!
//! Every file is written to a temporary sibling (`.NAME.tmp-PID`) and renamed into place, so an
//! interrupted run never leaves a half-written figure or table under its final name; a report
//! folder is shared between runs through [`folder`] (a lock, safe replacement, stale
//! temporaries removed).

pub mod folder;

use crate::StudyError;
use std::path::Path;

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StudyError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| {
        // A write that fails part-way (a full disk) leaves no temporary file behind.
        let _ = std::fs::remove_file(&tmp);
        StudyError::io(&tmp, e)
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        StudyError::io(path, e)
    })
}

/// A table of named numeric columns, written as CSV with a header row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Column names (with units).
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// An empty table with the given column names.
    pub fn new<S: AsRef<str>>(header: &[S]) -> Self {
        Table {
            header: header.iter().map(|s| s.as_ref().to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row; it must have one value per column.
    pub fn push(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.header.len());
        self.rows.push(row);
    }

    /// The CSV text. Numbers use Rust's shortest round-trip formatting, so the file is
    /// byte-identical for identical results.
    pub fn to_csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|v| format_number(*v)).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    /// Writes the CSV atomically.
    pub fn write(&self, path: &Path) -> Result<(), StudyError> {
        write_atomic(path, self.to_csv().as_bytes())
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// Shortest round-trip representation; NaN as `nan`.
pub fn format_number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else {
        format!("{v}")
    }
}

/// `text` with every decimal number longer than 21 characters in exponent form, the same
/// value: Rust writes 1e308 with all its 309 digits, a message shows `1e308`.
pub fn compact_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let end = tail
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(tail.len());
        // A full stop after a number ends the sentence.
        let token = tail[..end].strip_suffix('.').unwrap_or(&tail[..end]);
        match token.parse::<f64>() {
            Ok(v) if token.len() > 21 => out.push_str(&format!("{v:e}")),
            _ => out.push_str(token),
        }
        rest = &tail[token.len()..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::{compact_numbers, write_atomic};

    #[test]
    fn extreme_values_are_printed_in_exponent_form() {
        let huge = format!("altitude_m {} is outside; -{}.", 1e308, 1e300);
        assert!(
            huge.len() > 600,
            "Rust's Display writes every digit: {huge}"
        );
        assert_eq!(
            compact_numbers(&huge),
            "altitude_m 1e308 is outside; -1e300."
        );
        let tiny = format!("step {} s, 45.5 m/s at t = 12.25 s", 1.5e-300);
        assert_eq!(
            compact_numbers(&tiny),
            "step 1.5e-300 s, 45.5 m/s at t = 12.25 s"
        );
        let ordinary = "file.toml:12: range 35 .. 55 m/s, 1.2.3, 123456789012345678901";
        assert_eq!(compact_numbers(ordinary), ordinary);
    }

    /// A reader polling the final name while a large file is written three times sees no
    /// file (before the first rename) or the whole file, never a prefix or an empty file -
    /// and it has read the whole file at least once (its last read, after the writes); a
    /// failed write leaves no temporary file behind.
    #[test]
    fn an_interrupted_write_leaves_no_partial_file() {
        let dir = std::env::temp_dir().join(format!("atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.csv");
        let content: Vec<u8> = (0..20_000_000u32).map(|i| b'0' + (i % 10) as u8).collect();
        let stop = std::sync::atomic::AtomicBool::new(false);
        std::thread::scope(|s| {
            let reader = s.spawn(|| {
                let mut whole = 0;
                loop {
                    let last = stop.load(std::sync::atomic::Ordering::Acquire);
                    if let Ok(seen) = std::fs::read(&path) {
                        assert!(seen == content, "saw a file of {} bytes", seen.len());
                        whole += 1;
                    }
                    if last {
                        return whole;
                    }
                }
            });
            for _ in 0..3 {
                write_atomic(&path, &content).unwrap();
            }
            stop.store(true, std::sync::atomic::Ordering::Release);
            assert!(reader.join().unwrap() >= 1, "the reader never saw the file");
        });
        // Writing onto a folder fails at the rename: the temporary file must be gone.
        let folder = dir.join("a-folder");
        std::fs::create_dir_all(folder.join("inside")).unwrap();
        assert!(write_atomic(&folder, b"x").is_err());
        let names = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name());
        assert_eq!(names.count(), 2, "only big.csv and a-folder");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
