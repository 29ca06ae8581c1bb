//! `gain-sweep`: a grid over two gains of a gain set, flying another study at every grid
//! point, with a heat map of one of its metrics.
//!
//! Each axis names a gain by its dotted key in the gain file (`glideslope.k_d`) and lists
//! scale factors applied to the base set's value (to every design airspeed of a scheduled
//! gain). Every grid point flies the target study with the same seed (common random numbers),
//! so the map shows the gains' effect, not the draws'. A point is one run of a batch: it
//! parallelises over `--jobs` and shards over `--shard K/N` like a Monte Carlo.

use crate::StudyError;
use crate::base::{Call, Metric, Runner, StudyContext, StudyDef, StudyOutput};
use crate::batch::{Batch, execute};
use crate::figure::HeatMap;
use crate::output::Table;
use ::autopilot::GainSet;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// One axis of the grid.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Dotted key of the gain in the gain file, e.g. `glideslope.k_d`.
    pub key: String,
    /// Scale factors applied to the base value.
    pub scales: Vec<f64>,
}

crate::study_params! {
    /// Parameters of a `gain-sweep` study.
    pub struct Params {
        /// The study flown at every grid point (a study file beside this one).
        pub study: String,
        /// The base gain set.
        #[serde(default = "super::autopilot::default_gains")]
        pub gains: String,
        /// The target study's metric mapped (a number in its metrics.json).
        pub metric: String,
        /// Horizontal axis.
        pub x: Axis,
        /// Vertical axis.
        pub y: Axis,
    }
}

/// The target study's result at one grid point.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Point {
    /// The mapped metric.
    pub value: f64,
    /// The target study's `criteria_met` (false when it has none).
    pub criteria_met: bool,
}

struct Sweep<'a> {
    p: &'a Params,
    file: &'a str,
    /// The base gain file's text and path.
    base: (String, PathBuf),
    target: StudyDef,
    ctx: StudyContext,
    runner: Runner,
}

/// Multiplies the number, or every number of the array, at dotted `key` of `table`.
fn scale_gain(table: &mut toml::Table, key: &str, factor: f64) -> Result<(), String> {
    let (path, last) = match key.rsplit_once('.') {
        Some((p, l)) => (p.split('.').collect::<Vec<_>>(), l),
        None => (Vec::new(), key),
    };
    let mut t = table;
    for part in path {
        t = t
            .get_mut(part)
            .and_then(toml::Value::as_table_mut)
            .ok_or_else(|| format!("the gain file has no table `{part}` (key `{key}`)"))?;
    }
    let scale = |v: &mut toml::Value| match v {
        toml::Value::Float(x) => {
            *x *= factor;
            Ok(())
        }
        toml::Value::Integer(i) => {
            *v = toml::Value::Float(*i as f64 * factor);
            Ok(())
        }
        _ => Err(format!("gain `{key}` is not a number")),
    };
    match t.get_mut(last) {
        Some(toml::Value::Array(a)) => a.iter_mut().try_for_each(scale),
        Some(v) => scale(v),
        None => Err(format!("the gain file has no gain `{key}`")),
    }
}

impl Sweep<'_> {
    fn invalid(&self, field: &str, message: String) -> StudyError {
        StudyError::Invalid {
            context: self.file.into(),
            field: field.into(),
            message,
        }
    }

    /// The base gain set with both axes scaled.
    fn gains(&self, sx: f64, sy: f64) -> Result<GainSet, StudyError> {
        let (text, path) = &self.base;
        let file = path.display().to_string();
        let mut table: toml::Table = crate::parse_toml(text, &file)?;
        scale_gain(&mut table, &self.p.x.key, sx).map_err(|m| self.invalid("x.key", m))?;
        scale_gain(&mut table, &self.p.y.key, sy).map_err(|m| self.invalid("y.key", m))?;
        let scaled = toml::to_string(&table).map_err(|e| self.invalid("gains", e.to_string()))?;
        let label = format!("{file} ({} x{sx}, {} x{sy})", self.p.x.key, self.p.y.key);
        let mut g = GainSet::from_toml_str(&scaled, &label, &self.p.gains)?;
        g.name = format!("{} {}x{sx} {}x{sy}", g.name, self.p.x.key, self.p.y.key);
        Ok(g)
    }
}

impl Batch for Sweep<'_> {
    type Run = Point;

    fn count(&self) -> usize {
        self.p.x.scales.len() * self.p.y.scales.len()
    }

    fn run(&self, index: usize) -> Result<Point, StudyError> {
        let nx = self.p.x.scales.len();
        let (sx, sy) = (self.p.x.scales[index % nx], self.p.y.scales[index / nx]);
        let ctx = StudyContext {
            gain_set: Some(self.gains(sx, sy)?),
            ..self.ctx.clone()
        };
        let out = (self.runner)(&self.target, &ctx).map_err(|e| {
            StudyError::Failed(format!(
                "{} x{sx}, {} x{sy}: {e}",
                self.p.x.key, self.p.y.key
            ))
        })?;
        let value = match out.metrics.get(&self.p.metric) {
            Some(Metric::Number(v)) => *v,
            _ => {
                let known: Vec<_> = out
                    .metrics
                    .iter()
                    .filter(|(_, m)| matches!(m, Metric::Number(_)))
                    .map(|(k, _)| k.as_str())
                    .collect();
                return Err(self.invalid(
                    "metric",
                    format!(
                        "study `{}` has no numeric metric `{}`; it has: {}",
                        self.p.study,
                        self.p.metric,
                        known.join(", ")
                    ),
                ));
            }
        };
        let criteria_met = matches!(out.metrics.get("criteria_met"), Some(Metric::Flag(true)));
        Ok(Point {
            value,
            criteria_met,
        })
    }

    fn finish(&self, runs: Vec<Point>) -> Result<StudyOutput, StudyError> {
        let p = self.p;
        let (nx, ny) = (p.x.scales.len(), p.y.scales.len());
        let mut out = StudyOutput::default();
        let mut table = Table::new(&["x_scale", "y_scale", "value", "criteria_met"]);
        let mut values = vec![vec![f64::NAN; nx]; ny];
        for (k, r) in runs.iter().enumerate() {
            let (ix, iy) = (k % nx, k / nx);
            values[iy][ix] = r.value;
            table.push(vec![
                p.x.scales[ix],
                p.y.scales[iy],
                r.value,
                f64::from(u8::from(r.criteria_met)),
            ]);
        }
        let best = runs
            .iter()
            .enumerate()
            .filter(|(_, r)| r.value.is_finite())
            .min_by(|a, b| a.1.value.total_cmp(&b.1.value))
            .map(|(k, _)| k)
            .ok_or_else(|| StudyError::Failed("no grid point gave a finite metric".into()))?;
        let base =
            (0..runs.len()).find(|&k| p.x.scales[k % nx] == 1.0 && p.y.scales[k / nx] == 1.0);
        let met = runs.iter().filter(|r| r.criteria_met).count();
        out.heat(
            "map",
            &format!("`{}` of study `{}` over the grid of scale factors on the `{}` gains `{}` (x) and `{}` (y); the data table marks where the study's criteria are met.", p.metric, p.study, p.gains, p.x.key, p.y.key),
            HeatMap {
                title: format!("{}: {}", p.study, p.metric),
                x_label: format!("{} scale factor", p.x.key),
                y_label: format!("{} scale factor", p.y.key),
                colorbar_label: p.metric.clone(),
                x: p.x.scales.clone(),
                y: p.y.scales.clone(),
                values,
                ..HeatMap::default()
            },
            table,
        );
        let at = |k: usize| (p.x.scales[k % nx], p.y.scales[k / nx], runs[k].value);
        let (bx, by, bv) = at(best);
        out.metric("best_value", bv);
        out.metric("best_x_scale", bx);
        out.metric("best_y_scale", by);
        out.metric(
            "criteria_met_share_pct",
            100.0 * met as f64 / runs.len() as f64,
        );
        let mut note = format!(
            "Lowest `{}`: {bv:.4} at {} x{bx}, {} x{by}. The study's criteria are met at {met} of {} grid points.",
            p.metric,
            p.x.key,
            p.y.key,
            runs.len()
        );
        if let Some(k) = base {
            out.metric("base_value", runs[k].value);
            note.push_str(&format!(
                " The base set `{}` (x1, x1) gives {:.4}.",
                p.gains, runs[k].value
            ));
        }
        out.notes.push(note);
        out.headline = Some("best_value".into());
        Ok(out)
    }
}

/// Runs the study.
pub fn run(p: &Params, call: &Call) -> Result<StudyOutput, StudyError> {
    let Call { file, ctx, runner } = *call;
    let invalid = |field: &str, message: String| call.invalid(field, message);
    for (name, axis) in [("x", &p.x), ("y", &p.y)] {
        if axis.scales.is_empty() || axis.scales.iter().any(|s| !s.is_finite() || *s < 0.0) {
            return Err(invalid(
                &format!("{name}.scales"),
                "needs at least one finite, non-negative scale factor".into(),
            ));
        }
    }
    if p.study == p.name {
        return Err(invalid("study", "a gain sweep cannot sweep itself".into()));
    }
    let target = call.sibling("study", &p.study)?;
    let path = super::autopilot::gains_path(file, &p.gains, ctx);
    let text = std::fs::read_to_string(&path).map_err(|e| StudyError::io(&path, e))?;
    // Validate the base set once, so a bad file is reported as itself.
    GainSet::from_toml_str(&text, &path.display().to_string(), &p.gains)?;
    let sweep = Sweep {
        p,
        file,
        base: (text, path),
        target,
        // The target study keeps its own seed unless `--seed` is given; its batches are
        // not sharded (the sweep's points are).
        ctx: StudyContext {
            shard: None,
            merged_runs: None,
            gains: None,
            gain_set: None,
            ..ctx.clone()
        },
        runner,
    };
    execute(&p.name, &sweep, ctx)
}
