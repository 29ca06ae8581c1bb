//! `gain-compare`: another study flown once per gain set, as `studies compare` does, so that
//! the report's comparison is regenerated with the rest by `studies run --all`.

use crate::StudyError;
use crate::base::{Call, FigureSpec, Metric, Runner, StudyContext, StudyDef, StudyOutput};
use crate::figure::LineStyle;
use std::path::{Path, PathBuf};

crate::study_params! {
    /// Parameters of a `gain-compare` study.
    pub struct Params {
        /// The study compared (a study file beside this one).
        pub study: String,
        /// The gain sets, by name in `gains/` (two or more).
        pub gain_sets: Vec<String>
    }
}

/// Runs the study.
pub fn run(p: &Params, call: &Call) -> Result<StudyOutput, StudyError> {
    let Call { file, ctx, .. } = *call;
    let invalid = |field: &str, message: String| call.invalid(field, message);
    if p.gain_sets.len() < 2 {
        return Err(invalid("gain_sets", "needs two or more gain sets".into()));
    }
    if p.study == p.name {
        return Err(invalid(
            "study",
            "a comparison cannot compare itself".into(),
        ));
    }
    let target = call.sibling("study", &p.study)?;
    let dir = Path::new(file).parent().unwrap_or(Path::new("."));
    let gains: Vec<_> = p
        .gain_sets
        .iter()
        .map(|g| dir.join("gains").join(format!("{g}.toml")))
        .collect();
    compare_output(&target, &gains, ctx, call.runner)
}

/// A gain set's name in comparisons: its file stem.
pub fn set_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Runs study `def` once per gain file and combines the results: every figure overlaid (one
/// colour per set), the data tables side by side, a metrics table with one column per set
/// and the verdicts, and `gain_sets_meeting_criteria` (no verdict of its own). Each run's
/// gain set is its file, whatever `context` overrode.
pub fn compare_output(
    def: &StudyDef,
    gains: &[PathBuf],
    context: &StudyContext,
    runner: Runner,
) -> Result<StudyOutput, StudyError> {
    let name = def.name();
    let outputs: Vec<StudyOutput> = gains
        .iter()
        .map(|g| {
            let context = StudyContext {
                gains: Some(g.clone()),
                gain_set: None,
                ..context.clone()
            };
            runner(def, &context)
                .map_err(|e| StudyError::Failed(format!("{name} with {}: {e}", g.display())))
        })
        .collect::<Result<_, _>>()?;
    let sets: Vec<String> = gains.iter().map(|p| set_name(p)).collect();
    let mut out = StudyOutput::default();
    // Overlaid figures: the panels of the first set, with every set's series.
    for (k, (stem, caption, spec)) in outputs[0].figures.iter().enumerate() {
        let FigureSpec::Plot(first) = spec else {
            continue;
        };
        let mut fig = first.clone();
        fig.title = format!("{} - gain sets {}", first.title, sets.join(" vs "));
        for (pi, panel) in fig.panels.iter_mut().enumerate() {
            panel.series.clear();
            for (si, o) in outputs.iter().enumerate() {
                if let Some((_, _, FigureSpec::Plot(f))) = o.figures.get(k)
                    && let Some(p) = f.panels.get(pi)
                {
                    // One colour per gain set; within a set, the panel's curves are told
                    // apart by line style (solid, dashed, dotted in turn), markers stay.
                    const STYLES: [LineStyle; 3] =
                        [LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted];
                    for (ci, s) in p.series.iter().enumerate() {
                        let mut s = s.clone();
                        s.label = format!("{}: {}", sets[si], s.label);
                        s.color = Some(si);
                        if s.style != LineStyle::Markers {
                            s.style = STYLES[ci % STYLES.len()];
                        }
                        panel.series.push(s);
                    }
                }
            }
        }
        let mut table = crate::output::Table::default();
        for (si, o) in outputs.iter().enumerate() {
            if let Some((_, t)) = o.tables.iter().find(|(s, _)| s == stem) {
                if table.header.is_empty() {
                    table.header = t
                        .header
                        .iter()
                        .map(|h| format!("{}:{h}", sets[si]))
                        .collect();
                    table.rows = t.rows.clone();
                } else {
                    table
                        .header
                        .extend(t.header.iter().map(|h| format!("{}:{h}", sets[si])));
                    for (r, extra) in table.rows.iter_mut().zip(&t.rows) {
                        r.extend(extra);
                    }
                }
            }
        }
        out.plot(
            stem,
            &format!("{caption} Gain sets: {}.", sets.join(", ")),
            fig,
            table,
        );
    }
    // Metrics: set:key, and a comparison table.
    let mut keys: Vec<&String> = outputs.iter().flat_map(|o| o.metrics.keys()).collect();
    keys.sort();
    keys.dedup();
    let mut note = format!(
        "| metric | {} |\n|---|{}\n",
        sets.join(" | "),
        "---|".repeat(sets.len())
    );
    for key in keys {
        let cells: Vec<String> = outputs
            .iter()
            .map(|o| match o.metrics.get(key) {
                Some(Metric::Number(x)) => format!("{x:.4}"),
                Some(Metric::Flag(b)) => (if *b { "met" } else { "**not met**" }).to_string(),
                None => "-".into(),
            })
            .collect();
        note.push_str(&format!("| `{key}` | {} |\n", cells.join(" | ")));
        for (si, o) in outputs.iter().enumerate() {
            if let Some(m) = o.metrics.get(key) {
                out.metrics
                    .insert(format!("{}_{key}", sets[si].replace('-', "_")), m.clone());
            }
        }
    }
    out.notes.push(format!(
        "Metrics per gain set (flags: whether the criterion is met):\n\n{note}"
    ));
    // A comparison has no verdict of its own: it reports which sets meet the study's.
    let meeting: Vec<&str> = outputs
        .iter()
        .zip(&sets)
        .filter(|(o, _)| matches!(o.metrics.get("criteria_met"), Some(Metric::Flag(true))))
        .map(|(_, s)| s.as_str())
        .collect();
    out.metric("gain_sets_meeting_criteria", meeting.len() as f64);
    out.notes.push(format!(
        "Gain sets meeting the criteria of `{name}`: {}.",
        if meeting.is_empty() {
            "none".to_string()
        } else {
            meeting.join(", ")
        }
    ));
    out.headline = Some("gain_sets_meeting_criteria".into());
    Ok(out)
}
