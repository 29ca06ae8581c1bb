//! Running studies: in parallel, each isolated (a failure or a panic is recorded, the others
//! go on), outputs rendered in memory and moved into place as a whole folder, then the report
//! (`README.md`) and `manifest.json` rebuilt from every study folder present. Every command
//! that writes into a report folder holds its lock ([`FolderLock`]) from start to end, so two
//! runs into one folder take turns and neither loses the other's output.

use crate::base::{Call, FigureSpec, Metric, Partial, Status, StudyContext, StudyDef, StudyOutput};
use crate::output::folder::{FolderLock, replace_dir};
use crate::output::{compact_numbers, write_atomic};
use crate::{StudyError, figure};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run a batch of studies.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The report folder.
    pub out_dir: PathBuf,
    /// Worker threads (0 = all cores).
    pub jobs: usize,
    /// Settings for every study.
    pub context: StudyContext,
}

/// What the report needs to know of one study; stored as `summary.json` in its folder.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyRecord {
    /// Name.
    pub name: String,
    /// Title.
    pub title: String,
    /// Report order.
    pub order: i64,
    /// Description paragraph.
    pub description: String,
    /// How the run ended.
    pub status: Status,
    /// Figures: stem and caption.
    pub figures: Vec<(String, String)>,
    /// Tables' stems.
    pub tables: Vec<String>,
    /// Headline metric key.
    pub headline: Option<String>,
    /// Metrics.
    pub metrics: BTreeMap<String, serde_json::Value>,
    /// Markdown notes.
    pub notes: Vec<String>,
    /// Seed used, if any.
    pub seed: Option<u64>,
    /// The gain set flown, if the study flies one (see [`gain_set_of`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain_set: Option<String>,
    /// Wall time [s]: printed and written to the untracked `timings.json`, never to
    /// `summary.json` or `manifest.json` (so that a report regenerates byte for byte).
    #[serde(skip)]
    pub wall_time_s: f64,
    /// Project version.
    pub version: String,
}

impl StudyRecord {
    /// A record of a study that has not produced anything yet.
    fn new(
        name: String,
        title: String,
        order: i64,
        description: String,
        seed: Option<u64>,
    ) -> Self {
        StudyRecord {
            name,
            title,
            order,
            description,
            status: Status::Ok,
            figures: Vec::new(),
            tables: Vec::new(),
            headline: None,
            metrics: BTreeMap::new(),
            notes: Vec::new(),
            seed,
            gain_set: None,
            wall_time_s: 0.0,
            version: env!("CARGO_PKG_VERSION").into(),
        }
    }
}

/// The outcome of a batch.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// One record per study run, in report order.
    pub records: Vec<StudyRecord>,
}

impl RunSummary {
    /// The studies that failed: name and error.
    pub fn failures(&self) -> Vec<(&str, &str)> {
        self.records
            .iter()
            .filter_map(|r| match &r.status {
                Status::Failed(e) => Some((r.name.as_str(), e.as_str())),
                _ => None,
            })
            .collect()
    }
}

/// Runs the studies and rewrites the report.
pub fn run_studies(defs: &[StudyDef], options: &RunOptions) -> Result<RunSummary, StudyError> {
    let _lock = FolderLock::acquire(&options.out_dir)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| StudyError::Failed(format!("thread pool: {e}")))?;
    let records: Vec<StudyRecord> = pool.install(|| {
        defs.par_iter()
            .map(|d| run_one(d, &options.context, options))
            .collect()
    });
    for r in &records {
        if r.status.is_ok() {
            eprintln!(
                "study {:<28} {:<7} {:>7.2} s",
                r.name, r.status, r.wall_time_s
            );
        } else {
            eprintln!("study {:<28} FAILED  {}", r.name, r.status);
        }
    }
    if options.context.shard.is_none() {
        write_report(&options.out_dir, &records)?;
    }
    Ok(RunSummary { records })
}

/// Runs one study definition.
pub fn run_def(def: &StudyDef, ctx: &StudyContext) -> Result<StudyOutput, StudyError> {
    let header = def
        .header
        .as_ref()
        .map_err(|e| StudyError::Failed(e.clone()))?;
    let file = def.path.display().to_string();
    let kind = crate::kinds::find(&header.kind, &file)?;
    let call = Call {
        file: &file,
        ctx,
        runner: run_def,
    };
    (kind.run)(&def.text, &call).map_err(|e| locate_setting(e, &def.text, &file))
}

/// A setting the kind, the autopilot or the trim refused, located in the study file
/// (`pah-step.toml:12: `duration_s` must be ...`; the file alone when the value is a default
/// the file does not write). Kinds name the study file and the dotted key
/// ([`crate::base::Call::invalid`]); the line is found here, from the text already read.
fn locate_setting(e: StudyError, text: &str, file: &str) -> StudyError {
    match e {
        StudyError::Invalid {
            context,
            field,
            message,
        } if context == file => StudyError::Invalid {
            context: crate::key_line(text, &field).map_or(context, |line| format!("{file}:{line}")),
            field,
            message,
        },
        StudyError::Trim(trim_lin::TrimError::InvalidSpec { field, message }) => {
            match crate::error::key_named(text, field) {
                Some((path, line)) => StudyError::Invalid {
                    context: format!("{file}:{line}"),
                    field: path,
                    message,
                },
                None => StudyError::Invalid {
                    context: file.to_string(),
                    field: field.into(),
                    message,
                },
            }
        }
        StudyError::Autopilot(autopilot::AutopilotError::InvalidSetting { field, message }) => {
            StudyError::Invalid {
                context: crate::key_line(text, field)
                    .map_or_else(|| file.to_string(), |line| format!("{file}:{line}")),
                field: field.into(),
                message,
            }
        }
        other => other,
    }
}

/// The gain set a study flies, as the manifest and a shard's partial result record it: the
/// `--gains` file's name if one is given, else the study file's `gains` (or its `gain_sets`,
/// joined), followed by the sets it analyses besides (`other_gains`); none for a study that
/// flies no gain set.
pub fn gain_set_of(def: &StudyDef, ctx: &StudyContext) -> Option<String> {
    let table: toml::Table = toml::from_str(&def.text).ok()?;
    let names = |key: &str| -> Option<Vec<String>> {
        let sets = table.get(key)?.as_array()?;
        Some(
            sets.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect(),
        )
    };
    if let Some(sets) = names("gain_sets") {
        return Some(sets.join(", "));
    }
    let own = table.get("gains")?.as_str()?;
    let flown = ctx
        .gains
        .as_deref()
        .map_or_else(|| own.to_string(), crate::kinds::gain_compare::set_name);
    let others = names("other_gains").unwrap_or_default();
    Some([vec![flown], others].concat().join(", "))
}

pub(super) fn run_one(def: &StudyDef, context: &StudyContext, options: &RunOptions) -> StudyRecord {
    let start = Instant::now();
    let name = def.name();
    let header = def.header.as_ref().ok();
    let seed = context.seed.or(header.and_then(|h| h.seed));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_def(def, context)))
        .unwrap_or_else(|panic| {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()));
            Err(StudyError::Failed(format!(
                "the study panicked: {}",
                msg.unwrap_or_default()
            )))
        });
    let mut record = StudyRecord::new(
        name.clone(),
        header
            .map(|h| h.title.clone())
            .unwrap_or_else(|| name.clone()),
        header.map_or(i64::MAX, |h| h.order),
        header.map(|h| h.description.clone()).unwrap_or_default(),
        seed,
    );
    record.gain_set = gain_set_of(def, context);
    let dir = options.out_dir.join(&name);
    let result = result.and_then(|out| match (&out.partial, context.shard) {
        (Some(partial), _) => {
            let mut partial = partial.clone();
            partial.settings.gain_set = record.gain_set.clone();
            let text = serde_json::to_string(&partial)
                .map_err(|e| StudyError::Failed(e.to_string()))?
                + "\n";
            write_atomic(
                &dir.join(Partial::file_name(partial.shard)),
                text.as_bytes(),
            )?;
            record.wall_time_s = start.elapsed().as_secs_f64();
            record.status = Status::Shard {
                shard: partial.shard,
                runs: partial.runs.len(),
                total: partial.total,
            };
            Ok(())
        }
        (None, Some(_)) => Err(StudyError::Failed(format!(
            "study `{name}` has no runs to shard; run it without --shard"
        ))),
        (None, None) => write_study(&dir, &mut record, out, start),
    });
    match result {
        Ok(()) => {}
        Err(e) => {
            // Never leave stale results under the study's name: the report says it failed
            // (the folder's lock is held, so this is no other run's output).
            let _ = std::fs::remove_dir_all(&dir);
            record.status = Status::Failed(compact_numbers(&e.to_string()));
            record.wall_time_s = start.elapsed().as_secs_f64();
        }
    }
    record
}

/// Renders and writes a study's files into a temporary folder, then moves it into place.
fn write_study(
    dir: &Path,
    record: &mut StudyRecord,
    out: StudyOutput,
    start: Instant,
) -> Result<(), StudyError> {
    let parent = dir.parent().unwrap_or(Path::new("."));
    let tmp = parent.join(format!(".{}.partial-{}", record.name, std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| StudyError::io(&tmp, e))?;
    let written = (|| -> Result<(), StudyError> {
        for (stem, caption, spec) in &out.figures {
            let rendered = match spec {
                FigureSpec::Plot(f) => figure::render(f),
                FigureSpec::Heat(h) => figure::render_heatmap(h),
            }
            .map_err(|e| StudyError::Figure {
                name: stem.clone(),
                message: e.to_string(),
            })?;
            write_atomic(&tmp.join(format!("{stem}.svg")), rendered.svg.as_bytes())?;
            write_atomic(&tmp.join(format!("{stem}.png")), &rendered.png)?;
            record.figures.push((stem.clone(), caption.clone()));
        }
        for (stem, table) in &out.tables {
            table.write(&tmp.join(format!("{stem}.csv")))?;
            record.tables.push(stem.clone());
        }
        record.metrics = out
            .metrics
            .iter()
            .map(|(k, v)| {
                let value = match v {
                    Metric::Number(x) if x.is_finite() => serde_json::json!(x),
                    Metric::Number(_) => serde_json::Value::Null,
                    Metric::Flag(b) => serde_json::json!(b),
                };
                (k.clone(), value)
            })
            .collect();
        let metrics = serde_json::to_string_pretty(&record.metrics).unwrap_or_default() + "\n";
        write_atomic(&tmp.join("metrics.json"), metrics.as_bytes())?;
        record.headline = out.headline.clone();
        record.notes = out.notes.clone();
        record.wall_time_s = start.elapsed().as_secs_f64();
        let summary = serde_json::to_string_pretty(&record).unwrap_or_default() + "\n";
        write_atomic(&tmp.join("summary.json"), summary.as_bytes())
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    replace_dir(&tmp, dir)
}

/// Rebuilds `README.md` and `manifest.json` from every study folder in `out_dir`, plus the
/// failures of this run.
pub(super) fn write_report(out_dir: &Path, this_run: &[StudyRecord]) -> Result<(), StudyError> {
    let mut records: BTreeMap<String, StudyRecord> = BTreeMap::new();
    if let Ok(entries) = std::fs::read_dir(out_dir) {
        for e in entries.flatten() {
            let summary = e.path().join("summary.json");
            if let Ok(text) = std::fs::read_to_string(&summary)
                && let Ok(r) = serde_json::from_str::<StudyRecord>(&text)
            {
                records.insert(r.name.clone(), r);
            }
        }
    }
    for r in this_run {
        records.insert(r.name.clone(), r.clone());
    }
    let mut list: Vec<&StudyRecord> = records.values().collect();
    list.sort_by(|a, b| (a.order, &a.name).cmp(&(b.order, &b.name)));
    write_atomic(&out_dir.join("README.md"), render_readme(&list).as_bytes())?;
    let manifest: Vec<serde_json::Value> = list
        .iter()
        .map(|r| {
            serde_json::json!({
                "name": r.name, "status": r.status, "seed": r.seed,
                "gain_set": r.gain_set,
                "version": r.version,
            })
        })
        .collect();
    let text = serde_json::to_string_pretty(&serde_json::json!({ "studies": manifest }))
        .unwrap_or_default()
        + "\n";
    write_atomic(&out_dir.join("manifest.json"), text.as_bytes())?;
    // Wall times vary from run to run: kept apart in an untracked file (gitignored), this
    // run's times merged with the last known times of the other studies present.
    let path = out_dir.join(TIMINGS_FILE);
    let mut timings: BTreeMap<String, f64> = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    for r in this_run {
        timings.insert(r.name.clone(), r.wall_time_s);
    }
    timings.retain(|name, _| records.contains_key(name));
    let text = serde_json::to_string_pretty(&timings).unwrap_or_default() + "\n";
    write_atomic(&path, text.as_bytes())
}

/// The report folder's file of wall times per study [s] (not tracked by git).
pub const TIMINGS_FILE: &str = "timings.json";

fn format_metric(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
                format!("{x:.4e}")
            } else {
                format!("{x:.4}")
            }
        }
        other => other.to_string(),
    }
}

fn render_readme(list: &[&StudyRecord]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "# beaver-fdc report\n");
    let _ = writeln!(
        s,
        "Generated by `cargo run --release -p studies -- run --all`. Every figure is here as PNG and SVG, \
         with the data behind it as CSV and the study's numbers in `metrics.json`.\n"
    );
    let _ = writeln!(
        s,
        "## Overview\n\n| study | title | headline | criteria met |\n|---|---|---|---|"
    );
    for r in list {
        let headline = if !r.status.is_ok() {
            "**failed**".to_string()
        } else {
            r.headline
                .as_ref()
                .and_then(|k| {
                    r.metrics
                        .get(k)
                        .map(|v| format!("`{k}` = {}", format_metric(v)))
                })
                .unwrap_or_default()
        };
        let criteria = match r.metrics.get("criteria_met") {
            Some(serde_json::Value::Bool(true)) => "yes",
            Some(serde_json::Value::Bool(false)) => "**no**",
            _ => "-",
        };
        let _ = writeln!(
            s,
            "| [{}](#{}) | {} | {} | {} |",
            r.name, r.name, r.title, headline, criteria
        );
    }
    for r in list {
        let _ = writeln!(
            s,
            "\n<a id=\"{}\"></a>\n## {}\n\n`{}`",
            r.name, r.title, r.name
        );
        if let Status::Failed(e) = &r.status {
            let _ = writeln!(s, "\n**This study failed:** {e}");
            continue;
        }
        if !r.description.is_empty() {
            let _ = writeln!(s, "\n{}", r.description.trim());
        }
        for (stem, caption) in &r.figures {
            let _ = writeln!(
                s,
                "\n![{caption}]({}/{stem}.png)\n\n*{caption}* ([SVG]({}/{stem}.svg), [data]({}/{stem}.csv))",
                r.name, r.name, r.name
            );
        }
        for n in &r.notes {
            let _ = writeln!(s, "\n{n}");
        }
        if !r.metrics.is_empty() {
            // Short tables are shown; long ones fold away (all values are in metrics.json).
            let fold = r.metrics.len() > 24;
            let intro = format!(
                "metrics ({} values, [metrics.json]({}/metrics.json))",
                r.metrics.len(),
                r.name
            );
            if fold {
                let _ = writeln!(s, "\n<details><summary>{intro}</summary>\n");
            } else {
                let _ = writeln!(s, "\n{intro}:\n");
            }
            let _ = writeln!(s, "| metric | value |\n|---|---|");
            for (k, v) in &r.metrics {
                let _ = writeln!(s, "| `{k}` | {} |", format_metric(v));
            }
            if fold {
                let _ = writeln!(s, "\n</details>");
            }
        }
    }
    s
}

/// Runs one study once per gain set and writes `compare-NAME/`: the time-history figures
/// overlaid (one colour per gain set), a metrics table with one column per set, and which
/// set meets which criterion; the report picks it up like any study.
pub fn compare_gain_sets(
    def: &StudyDef,
    gains: &[PathBuf],
    options: &RunOptions,
) -> Result<RunSummary, StudyError> {
    let _lock = FolderLock::acquire(&options.out_dir)?;
    let start = Instant::now();
    let name = def.name();
    let sets: Vec<String> = gains
        .iter()
        .map(|p| crate::kinds::gain_compare::set_name(p))
        .collect();
    let out = crate::kinds::gain_compare::compare_output(def, gains, &options.context, run_def)?;
    let header = def.header.as_ref().ok();
    let compare_name = format!("compare-{name}");
    let mut record = StudyRecord::new(
        compare_name.clone(),
        format!(
            "Gain-set comparison: {} ({})",
            header.map_or(name.as_str(), |h| h.title.as_str()),
            sets.join(" vs ")
        ),
        header.map_or(i64::MAX, |h| h.order) + 1,
        format!(
            "The study `{name}` flown once with each gain set: {}.",
            sets.join(", ")
        ),
        options.context.seed.or(header.and_then(|h| h.seed)),
    );
    record.gain_set = Some(sets.join(", "));
    write_study(
        &options.out_dir.join(&compare_name),
        &mut record,
        out,
        start,
    )?;
    write_report(&options.out_dir, std::slice::from_ref(&record))?;
    Ok(RunSummary {
        records: vec![record],
    })
}
