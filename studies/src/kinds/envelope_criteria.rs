//! `envelope-criteria`: other studies flown at several airspeeds with one gain set, and the
//! criteria each of them judges tabulated per airspeed - where in the envelope the set meets
//! the case study's criteria, study by study.
//!
//! Each study is flown as its own file says except for three keys: its airspeed
//! (`airspeed_mps`, at the top level or in its `[approach]` table), its comparison airspeeds
//! (`other_airspeeds_mps`, emptied) and its gain set (this study's `gains`). One run is one
//! (study, airspeed) pair of a batch, so the runs go in parallel over `--jobs` and shard over
//! `--shard K/N`. A study that cannot fly at an airspeed (no trim, a flight leaving the
//! model's validity) is reported failed there, with its error, and the others go on.

use crate::StudyError;
use crate::base::{Call, CriterionRow, Metric, Runner, StudyContext, StudyDef, StudyOutput};
use crate::batch::{Batch, execute};
use crate::figure::HeatMap;
use crate::output::Table;
use std::path::PathBuf;

crate::study_params! {
    /// Parameters of an `envelope-criteria` study.
    pub struct Params {
        /// The studies judged (study files beside this one, each with its criteria).
        pub studies: Vec<String>,
        /// The gain set they fly, by name in `gains/`.
        pub gains: String,
        /// The airspeeds they fly at [m/s].
        pub airspeeds_mps: Vec<f64>
    }
}

/// One study at one airspeed: the criteria it judged (in its table's order) and its
/// `criteria_met`, or the error that stopped it.
pub type Point = Result<(Vec<CriterionRow>, bool), String>;

/// The data table's columns: a row per study, criterion and airspeed (met: 1, 0, or NaN
/// where the study did not fly).
const COLUMNS: [&str; 5] = [
    "study_index",
    "criterion_index",
    "airspeed_mps",
    "value",
    "met",
];

struct Judged<'a> {
    p: &'a Params,
    targets: Vec<StudyDef>,
    ctx: StudyContext,
    runner: Runner,
}

/// `def` with its airspeed set to `airspeed_mps` and no comparison airspeeds.
fn at_airspeed(def: &StudyDef, airspeed_mps: f64) -> Result<StudyDef, String> {
    let file = def.path.display().to_string();
    let mut table: toml::Table = crate::parse_toml(&def.text, &file).map_err(|e| e.to_string())?;
    let speed = toml::Value::Float(airspeed_mps);
    if table.contains_key("airspeed_mps") {
        table.insert("airspeed_mps".into(), speed);
    } else if let Some(toml::Value::Table(approach)) = table.get_mut("approach") {
        if !approach.contains_key("airspeed_mps") {
            return Err(format!("{file}: `[approach]` has no `airspeed_mps`"));
        }
        approach.insert("airspeed_mps".into(), speed);
    } else {
        return Err(format!(
            "{file}: no `airspeed_mps` (top level or `[approach]`) to set"
        ));
    }
    if table.contains_key("other_airspeeds_mps") {
        table.insert("other_airspeeds_mps".into(), toml::Value::Array(Vec::new()));
    }
    Ok(StudyDef {
        path: def.path.clone(),
        text: toml::to_string(&table).map_err(|e| e.to_string())?,
        header: def.header.clone(),
    })
}

impl Batch for Judged<'_> {
    type Run = Point;

    fn count(&self) -> usize {
        self.targets.len() * self.p.airspeeds_mps.len()
    }

    fn run(&self, index: usize) -> Result<Point, StudyError> {
        let n = self.p.airspeeds_mps.len();
        let (def, v) = (&self.targets[index / n], self.p.airspeeds_mps[index % n]);
        let flown = at_airspeed(def, v)
            .and_then(|d| (self.runner)(&d, &self.ctx).map_err(|e| e.to_string()));
        Ok(flown.map(|out| {
            let met = out.metrics.get("criteria_met") == Some(&Metric::Flag(true));
            (out.criteria, met)
        }))
    }

    fn finish(&self, runs: Vec<Point>) -> Result<StudyOutput, StudyError> {
        let p = self.p;
        let speeds = &p.airspeeds_mps;
        let n = speeds.len();
        let mut out = StudyOutput::default();
        let mut table = Table::new(&COLUMNS);
        let mut values = Vec::new();
        let mut note = format!(
            "Criteria of each study flown at {} m/s with the gain set `{}` (yes / **no** and the measured value; rows are the heat map's, from the bottom):\n\n| row | study | criterion | limit |{}\n|---|---|---|---|{}\n",
            speeds
                .iter()
                .map(|v| format!("{v}"))
                .collect::<Vec<_>>()
                .join(", "),
            p.gains,
            speeds
                .iter()
                .map(|v| format!(" {v} m/s |"))
                .collect::<String>(),
            "---|".repeat(n),
        );
        let mut failures = Vec::new();
        for (i, study) in p.studies.iter().enumerate() {
            let at = &runs[i * n..(i + 1) * n];
            for (j, r) in at.iter().enumerate() {
                let key = format!("{study}_criteria_met_at_{:.0}mps", speeds[j]);
                out.flag(key, matches!(r, Ok((_, true))));
                if let Err(e) = r {
                    failures.push(format!("- `{study}` at {} m/s: {e}", speeds[j]));
                }
            }
            // The criteria are the ones of the first airspeed that flew (the same study
            // judges the same criteria at every airspeed).
            let Some(Ok((names, _))) = at.iter().find(|r| r.is_ok()) else {
                continue;
            };
            for (c, row) in names.iter().enumerate() {
                let mut cells = Vec::with_capacity(n);
                let mut line = Vec::with_capacity(n);
                for (j, r) in at.iter().enumerate() {
                    let found = (r.as_ref().ok())
                        .and_then(|(rows, _)| rows.iter().find(|x| x.label == row.label));
                    let (value, met) = found.map_or((f64::NAN, f64::NAN), |x| {
                        (x.value, f64::from(u8::from(x.met)))
                    });
                    table.push(vec![i as f64, c as f64, speeds[j], value, met]);
                    line.push(met);
                    cells.push(match found {
                        Some(x) if x.met => format!("yes ({:.3})", x.value),
                        Some(x) => format!("**no** ({:.3})", x.value),
                        None => "failed".into(),
                    });
                }
                values.push(line);
                note.push_str(&format!(
                    "| {} | {study} | {} | {} | {} |\n",
                    values.len(),
                    row.label.replace('|', "\\|"),
                    row.limit,
                    cells.join(" | ")
                ));
            }
        }
        let met = runs.iter().filter(|r| matches!(r, Ok((_, true)))).count();
        out.metric("runs_total", runs.len() as f64);
        out.metric("runs_meeting_criteria", met as f64);
        out.flag("criteria_met", met == runs.len());
        out.headline = Some("runs_meeting_criteria".into());
        out.notes.push(note);
        if !failures.is_empty() {
            out.notes
                .push(format!("Runs that did not fly:\n\n{}", failures.join("\n")));
        }
        let rows = values.len();
        out.heat(
            "criteria",
            &format!("Each criterion of each study (a row, numbered from the bottom as in the table below) at each airspeed, gain set `{}`: met (1) or not (0); grey where the study did not fly.", p.gains),
            HeatMap {
                title: format!("Criteria over the airspeed range, gain set {}", p.gains),
                x_label: "airspeed [m/s]".into(),
                y_label: "criterion (row of the table)".into(),
                colorbar_label: "met (1) / not met (0)".into(),
                x: speeds.clone(),
                y: (1..=rows).map(|r| r as f64).collect(),
                values,
                value_range: Some((0.0, 1.0)),
                ..HeatMap::default()
            },
            table,
        );
        Ok(out)
    }
}

/// Runs the study.
pub fn run(p: &Params, call: &Call) -> Result<StudyOutput, StudyError> {
    let Call { file, ctx, runner } = *call;
    let invalid = |field: &str, message: String| call.invalid(field, message);
    if p.studies.is_empty() || p.studies.contains(&p.name) {
        return Err(invalid("studies", "needs one or more other studies".into()));
    }
    if p.airspeeds_mps.is_empty() || p.airspeeds_mps.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
        return Err(invalid(
            "airspeeds_mps",
            "needs one or more positive, finite airspeeds".into(),
        ));
    }
    let targets = (p.studies.iter())
        .map(|s| call.sibling("studies", s))
        .collect::<Result<Vec<_>, _>>()?;
    let gains: PathBuf = super::autopilot::gains_path(file, &p.gains, ctx);
    let judged = Judged {
        p,
        targets,
        // The studies judged run whole (this batch is what shards) with this study's set.
        ctx: StudyContext {
            gains: Some(gains),
            gain_set: None,
            shard: None,
            merged_runs: None,
            ..ctx.clone()
        },
        runner,
    };
    execute(&p.name, &judged, ctx)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn def(text: &str) -> StudyDef {
        StudyDef {
            path: PathBuf::from("s.toml"),
            text: text.into(),
            header: Err("not read".into()),
        }
    }

    fn value(def: &StudyDef, table: Option<&str>, key: &str) -> toml::Value {
        let t: toml::Table = toml::from_str(&def.text).unwrap();
        match table {
            Some(name) => t[name].as_table().unwrap()[key].clone(),
            None => t[key].clone(),
        }
    }

    #[test]
    fn the_airspeed_is_set_where_the_study_keeps_it_and_its_comparisons_are_dropped() {
        let top = def("airspeed_mps = 45.0\nother_airspeeds_mps = [35.0, 55.0]\nx = 1\n");
        let flown = at_airspeed(&top, 35.0).unwrap();
        assert_eq!(value(&flown, None, "airspeed_mps").as_float(), Some(35.0));
        let others = value(&flown, None, "other_airspeeds_mps");
        assert_eq!(others.as_array().map(Vec::len), Some(0));
        assert_eq!(value(&flown, None, "x").as_integer(), Some(1));
        let approach = def("[approach]\nairspeed_mps = 45.0\ndistance_m = 13000.0\n");
        let flown = at_airspeed(&approach, 55.0).unwrap();
        let v = value(&flown, Some("approach"), "airspeed_mps");
        assert_eq!(v.as_float(), Some(55.0));
    }

    #[test]
    fn a_study_without_an_airspeed_is_refused_naming_the_file() {
        for text in ["x = 1\n", "[approach]\ndistance_m = 1.0\n"] {
            let e = at_airspeed(&def(text), 35.0).unwrap_err();
            assert!(
                e.starts_with("s.toml: ") && e.contains("airspeed_mps"),
                "{e}"
            );
        }
    }
}
