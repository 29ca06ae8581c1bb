//! `turbulence-open-loop`: the trimmed Beaver flying open loop (controls held at trim)
//! through MIL-F-8785C turbulence of several levels, at several flight conditions. Each run
//! draws its own seed, serially from the study seed; a condition may be flown several times
//! (`repeats`) so that its response spectra average over independent records.
//!
//! Outputs per condition: time histories of the vertical and lateral gusts and of the
//! deviations of airspeed, angle of attack, pitch angle, bank angle and altitude from the
//! trimmed flight path (first repeat), and their Welch spectra (all repeats averaged; each
//! segment detrended by its least-squares line, which removes the trimmed descent and the
//! slow altitude drift), with the gust spectrum's specification overlaid.

use super::display::display;
use super::turbulence_setup::{check_turbulence, fly, mean_psd, positive, turbulence, welch};
use crate::StudyError;
use crate::base::{Call, StudyOutput};
use crate::figure::{Figure, LineStyle, Panel, Series};
use crate::output::Table;
use crate::trim_options::TrimOptions;
use atmosphere_turbulence::spectral::{Detrend, WelchPsd, aliased_psd};
use atmosphere_turbulence::{
    GustAxis, TurbulenceConfig, TurbulenceIntensity, WindProfile, psd_exact,
};
use beaver_model::{AirMass, InputSchedule, ModelError, STATE_KEYS, SimulationSettings, idx};
use rayon::prelude::*;
use serde::Deserialize;

crate::study_params! {
    /// Parameters of a `turbulence-open-loop` study.
    pub struct Params {
        /// The turbulence model and any fixed overrides; the intensity comes from `levels`.
        pub turbulence: TurbulenceConfig,
        /// MIL-F-8785C levels to fly through.
        pub levels: Vec<TurbulenceIntensity>,
        /// RK4 step and turbulence sample period [s].
        pub step_s: f64,
        /// Interval of the recorded time histories and of the spectra's samples [s].
        pub output_step_s: f64,
        /// Flight conditions.
        pub conditions: Vec<Condition>
    }
}

/// One flight condition.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// Short key for metric names and files (`level_2000m`).
    pub key: String,
    /// Label for figures.
    pub label: String,
    /// Trim condition.
    pub trim: TrimOptions,
    /// Length of each run [s].
    pub duration_s: f64,
    /// Independent runs per level, averaged in the spectra (default 1).
    #[serde(default = "one")]
    pub repeats: usize,
    /// Welch segment length in output samples (a power of two).
    pub segment_samples: usize,
    /// Length of the time histories shown [s] (default: all).
    pub shown_s: Option<f64>,
    /// Mean wind (default calm).
    #[serde(default)]
    pub wind: WindProfile,
}

fn one() -> usize {
    1
}

fn level_name(l: TurbulenceIntensity) -> &'static str {
    match l {
        TurbulenceIntensity::Light => "light",
        TurbulenceIntensity::Moderate => "moderate",
        TurbulenceIntensity::Severe => "severe",
    }
}

/// The responses: key, state index, display factor, unit for the metric name.
const RESPONSES: [(&str, usize); 5] = [
    ("airspeed", idx::AIRSPEED),
    ("alpha", idx::ALPHA),
    ("theta", idx::THETA),
    ("phi", idx::PHI),
    ("altitude", idx::ALTITUDE),
];

/// One run's record: time, gusts v and w, and the five deviations (display units).
struct Record {
    times_s: Vec<f64>,
    gust_v_mps: Vec<f64>,
    gust_w_mps: Vec<f64>,
    deviations: [Vec<f64>; 5],
    airspeed_min_mps: f64,
    valid: bool,
    mean_altitude_m: f64,
    /// When the run left the model's validity, if it did [s].
    departed_s: Option<f64>,
}

/// How long before a departure a departed run is ended [s].
const DEPARTURE_MARGIN_S: f64 = 5.0;
/// A bank angle beyond which an open-loop run counts as departed [rad].
const DEPARTURE_BANK_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// Runs the study.
pub fn run(p: &Params, call: &Call) -> Result<StudyOutput, StudyError> {
    let Call { file, ctx, .. } = *call;
    let step_s = positive(file, "step_s", p.step_s)?;
    let output_step_s = positive(file, "output_step_s", p.output_step_s)?;
    if p.turbulence.intensity.is_some() {
        return Err(StudyError::Invalid {
            context: file.into(),
            field: "turbulence.intensity".into(),
            message: "is set by `levels`; leave it out of [turbulence]".into(),
        });
    }
    if p.levels.is_empty() || p.conditions.is_empty() {
        return Err(StudyError::Invalid {
            context: file.into(),
            field: if p.levels.is_empty() {
                "levels"
            } else {
                "conditions"
            }
            .into(),
            message: "must not be empty".into(),
        });
    }
    let trims = p
        .conditions
        .iter()
        .map(|c| c.trim.trim())
        .collect::<Result<Vec<_>, _>>()?;
    let configs: Vec<TurbulenceConfig> = p
        .levels
        .iter()
        .map(|&level| {
            let mut c = p.turbulence.clone();
            c.intensity = Some(level);
            for (aircraft, _) in &trims {
                check_turbulence(file, "turbulence", &c, aircraft.data())?;
            }
            Ok(c)
        })
        .collect::<Result<_, StudyError>>()?;
    // Every run (condition, level, repeat) in a fixed order, each with its own seed.
    let mut runs = Vec::new();
    for (ci, c) in p.conditions.iter().enumerate() {
        let field = |f: &str| format!("conditions[{ci}].{f}");
        positive(file, &field("duration_s"), c.duration_s)?;
        if c.repeats == 0 {
            return Err(StudyError::Invalid {
                context: file.into(),
                field: field("repeats"),
                message: "must be at least 1".into(),
            });
        }
        let samples = (c.duration_s / output_step_s).round() as usize + 1;
        if !c.segment_samples.is_power_of_two()
            || c.segment_samples < 64
            || c.segment_samples > samples
        {
            return Err(StudyError::Invalid {
                context: file.into(),
                field: field("segment_samples"),
                message: format!(
                    "must be a power of two >= 64 and at most the {samples} samples of a run, got {}",
                    c.segment_samples
                ),
            });
        }
        for li in 0..p.levels.len() {
            for r in 0..c.repeats {
                runs.push((ci, li, r));
            }
        }
    }
    let seeds = super::seeds::sequence(p.seed_in(ctx), runs.len());
    let records: Vec<Record> = runs
        .par_iter()
        .zip(&seeds)
        .map(|(&(ci, li, _), &seed)| {
            let c = &p.conditions[ci];
            let (aircraft, trim) = &trims[ci];
            let generator = turbulence(file, "turbulence", &configs[li], aircraft.data(), seed)?;
            let air = AirMass::new(c.wind.clone()).with_turbulence(generator, step_s)?;
            let settings = SimulationSettings::rk4(c.duration_s, step_s, output_step_s);
            let inputs = InputSchedule::held(trim.controls);
            // An open-loop aircraft in strong turbulence may depart: roll past 90 deg, hit
            // the ground, or dive past the equations' attitude limit (an error of the run).
            // Such a run is flown again, with the same seed, up to `DEPARTURE_MARGIN_S`
            // before it departed, and marked.
            let mut duration_s = c.duration_s;
            let mut departed_s: Option<f64> = None;
            let flight =
                loop {
                    let settings = SimulationSettings {
                        duration_s,
                        ..settings
                    };
                    let departure =
                        match fly(aircraft, &trim.state, &inputs, &mut air.clone(), &settings) {
                            Ok(f) => match f.result.times_s.iter().zip(&f.result.states).find(
                                |(_, x)| {
                                    x[idx::PHI].abs() >= DEPARTURE_BANK_RAD
                                        || x[idx::ALTITUDE] <= 0.0
                                },
                            ) {
                                None => break f,
                                Some((t, _)) => *t,
                            },
                            Err(StudyError::Model(ModelError::StateOutOfRange {
                                time_s, ..
                            })) => time_s,
                            Err(e) => return Err(e),
                        };
                    departed_s = Some(departure);
                    // Shorter each time: a departure found in the shortened run is earlier.
                    duration_s = ((departure - DEPARTURE_MARGIN_S) / output_step_s)
                        .floor()
                        .max(1.0)
                        * output_step_s;
                };
            let x0 = trim.state;
            let climb_mps = x0[idx::AIRSPEED] * trim.flight_path_angle_rad.sin();
            let r = &flight.result;
            let deviations = RESPONSES.map(|(_, i)| {
                let (_, factor) = display(STATE_KEYS[i]);
                r.times_s
                    .iter()
                    .zip(&r.states)
                    .map(|(t, x)| {
                        let reference = if i == idx::ALTITUDE {
                            x0[i] + climb_mps * t
                        } else {
                            x0[i]
                        };
                        (x[i] - reference) * factor
                    })
                    .collect()
            });
            Ok(Record {
                times_s: r.times_s.clone(),
                gust_v_mps: flight.gust_body_mps.iter().map(|g| g.y).collect(),
                gust_w_mps: flight.gust_body_mps.iter().map(|g| g.z).collect(),
                deviations,
                airspeed_min_mps: r
                    .states
                    .iter()
                    .fold(f64::INFINITY, |m, x| m.min(x[idx::AIRSPEED])),
                valid: r.warnings.is_empty(),
                mean_altitude_m: r.states.iter().map(|x| x[idx::ALTITUDE]).sum::<f64>()
                    / r.states.len() as f64,
                departed_s,
            })
        })
        .collect::<Result<_, StudyError>>()?;
    let mut out = StudyOutput::default();
    let mut note = String::from(
        "rms of the deviations from the trimmed flight path over all runs of a condition \
         (altitude: from the trimmed straight path), and the rms of the vertical gust met.\n\n\
         | condition | level | runs | σ_w gust [m/s] | V [m/s] | α [deg] | θ [deg] | φ [deg] | H [m] | min V [m/s] | in validity range | departed |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (ci, c) in p.conditions.iter().enumerate() {
        let shown = c
            .shown_s
            .map_or(usize::MAX, |s| (s / output_step_s).round() as usize + 1);
        let mut history: Vec<Panel> = Vec::new();
        let mut spectra: Vec<Panel> = Vec::new();
        let history_panels = [
            ("vertical gust w_g", "w_g [m/s]".to_string()),
            ("lateral gust v_g", "v_g [m/s]".to_string()),
        ];
        for (title, label) in &history_panels {
            history.push(Panel::new(*title, "time [s]", label.clone()));
        }
        let mut spectrum_gust =
            Panel::new("vertical gust w_g", "ω [rad/s]", "Φ_w [(m/s)²/(rad/s)]");
        spectrum_gust.x_log = true;
        spectrum_gust.y_log = true;
        spectra.push(spectrum_gust);
        for (key, i) in RESPONSES {
            let (label, _) = display(STATE_KEYS[i]);
            let unit = label
                .rsplit('[')
                .next()
                .unwrap_or("]")
                .trim_end_matches(']');
            let name = label.split(" [").next().unwrap_or(key).to_string();
            history.push(Panel::new(
                format!("Δ {name}"),
                "time [s]",
                format!("Δ {label}"),
            ));
            let mut s = Panel::new(
                name.clone(),
                "ω [rad/s]",
                if unit.contains('/') {
                    format!("Φ [({unit})²/(rad/s)]")
                } else {
                    format!("Φ [{unit}²/(rad/s)]")
                },
            );
            s.x_log = true;
            s.y_log = true;
            spectra.push(s);
        }
        let mut history_header = vec!["time_s".to_string()];
        let mut history_columns: Vec<Vec<f64>> = Vec::new();
        let mut spectrum_header = vec!["omega_radps".to_string()];
        let mut spectrum_columns: Vec<Vec<f64>> = Vec::new();
        for (li, &level) in p.levels.iter().enumerate() {
            let lname = level_name(level);
            let mine: Vec<&Record> = runs
                .iter()
                .zip(&records)
                .filter(|((rc, rl, _), _)| *rc == ci && *rl == li)
                .map(|(_, rec)| rec)
                .collect();
            let first = mine[0];
            let n = first.times_s.len().min(shown);
            // The table's time column spans the whole shown interval; a departed run's
            // columns are padded with NaN.
            let n_table = ((c.duration_s / output_step_s).round() as usize + 1).min(shown);
            if history_columns.is_empty() {
                history_columns.push((0..n_table).map(|k| k as f64 * output_step_s).collect());
            }
            let color = li;
            let t = first.times_s[..n].to_vec();
            let shown_series = [&first.gust_w_mps, &first.gust_v_mps]
                .into_iter()
                .chain(first.deviations.iter());
            let names = ["gust_w_mps", "gust_v_mps"]
                .into_iter()
                .map(String::from)
                .chain(RESPONSES.iter().map(|(k, i)| {
                    let (label, _) = display(STATE_KEYS[*i]);
                    let unit = label.rsplit('[').next().unwrap_or("").trim_end_matches(']');
                    let unit = match unit {
                        "m/s" => "mps",
                        "deg" => "deg",
                        _ => "m",
                    };
                    format!("delta_{k}_{unit}")
                }));
            for ((panel, values), name) in history.iter_mut().zip(shown_series).zip(names) {
                panel
                    .series
                    .push(Series::line(lname, t.clone(), values[..n].to_vec()).with_color(color));
                history_header.push(format!("{name}_{lname}"));
                let mut column = values[..n].to_vec();
                column.resize(n_table, f64::NAN);
                history_columns.push(column);
            }
            // Spectra: every run of this level long enough for a segment, averaged (NaN
            // where none is).
            let dt = output_step_s;
            let seg = c.segment_samples;
            let long_enough: Vec<&Record> = mine
                .iter()
                .copied()
                .filter(|r| r.times_s.len() >= seg)
                .collect();
            let averaged = |pick: &dyn Fn(&Record) -> &Vec<f64>,
                            detrend: Detrend|
             -> Result<Vec<f64>, StudyError> {
                if long_enough.is_empty() {
                    return Ok(vec![f64::NAN; seg / 2]);
                }
                let estimates = long_enough
                    .iter()
                    .map(|r| welch(file, pick(r), dt, seg, detrend))
                    .collect::<Result<Vec<WelchPsd>, _>>()?;
                Ok(mean_psd(&estimates).psd[1..].to_vec())
            };
            let omega: Vec<f64> = (1..=seg / 2)
                .map(|m| 2.0 * std::f64::consts::PI * m as f64 / (seg as f64 * dt))
                .collect();
            let w_psd = averaged(&|r| &r.gust_w_mps, Detrend::None)?;
            if spectrum_columns.is_empty() {
                spectrum_columns.push(omega.clone());
            }
            // The gust specification at the mean height flown (the descent's intensities
            // and scale lengths change on the way down).
            let mean_h = mine.iter().map(|r| r.mean_altitude_m).sum::<f64>() / mine.len() as f64;
            let probe = turbulence(file, "turbulence", &configs[li], trims[ci].0.data(), 0)?;
            let spec = probe.spectrum_parameters(GustAxis::W, c.trim.airspeed_mps, mean_h);
            let model = configs[li].model;
            let theory: Vec<f64> = omega
                .iter()
                .map(|&w| aliased_psd(|w| psd_exact(model, GustAxis::W, w, &spec), dt, w))
                .collect();
            spectra[0]
                .series
                .push(Series::line(lname, omega.clone(), w_psd.clone()).with_color(color));
            spectra[0].series.push(
                Series::line("", omega.clone(), theory.clone())
                    .with_style(LineStyle::Dashed)
                    .with_color(color),
            );
            spectrum_header.push(format!("gust_w_psd_{lname}"));
            spectrum_columns.push(w_psd);
            spectrum_header.push(format!("gust_w_psd_theory_{lname}"));
            spectrum_columns.push(theory);
            let mut rms = [0.0; 5];
            for (k, (key, _)) in RESPONSES.iter().enumerate() {
                let psd = averaged(&|r| &r.deviations[k], Detrend::Linear)?;
                spectra[k + 1]
                    .series
                    .push(Series::line(lname, omega.clone(), psd.clone()).with_color(color));
                spectrum_header.push(format!("{key}_psd_{lname}"));
                spectrum_columns.push(psd);
                let (sum2, count) = mine.iter().fold((0.0, 0usize), |(s, n), r| {
                    (
                        s + r.deviations[k].iter().map(|v| v * v).sum::<f64>(),
                        n + r.deviations[k].len(),
                    )
                });
                rms[k] = (sum2 / count as f64).sqrt();
            }
            let (sum2, count) = mine.iter().fold((0.0, 0usize), |(s, n), r| {
                (
                    s + r.gust_w_mps.iter().map(|v| v * v).sum::<f64>(),
                    n + r.gust_w_mps.len(),
                )
            });
            let sigma_w = (sum2 / count as f64).sqrt();
            let prefix = format!("{}_{lname}", c.key);
            out.metric(format!("{prefix}_gust_w_rms_mps"), sigma_w);
            out.metric(format!("{prefix}_airspeed_rms_mps"), rms[0]);
            out.metric(format!("{prefix}_alpha_rms_deg"), rms[1]);
            out.metric(format!("{prefix}_theta_rms_deg"), rms[2]);
            out.metric(format!("{prefix}_phi_rms_deg"), rms[3]);
            out.metric(format!("{prefix}_altitude_rms_m"), rms[4]);
            let v_min = mine
                .iter()
                .fold(f64::INFINITY, |m, r| m.min(r.airspeed_min_mps));
            out.metric(format!("{prefix}_airspeed_min_mps"), v_min);
            let valid = mine.iter().all(|r| r.valid && r.departed_s.is_none());
            out.flag(format!("{prefix}_within_validity_range"), valid);
            let departures: Vec<String> = mine
                .iter()
                .filter_map(|r| r.departed_s.map(|t| format!("{t:.0} s")))
                .collect();
            out.metric(format!("{prefix}_departed_runs"), departures.len() as f64);
            note.push_str(&format!(
                "| {} | {lname} | {} | {sigma_w:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {v_min:.2} | {} | {} |\n",
                c.label,
                mine.len(),
                rms[0],
                rms[1],
                rms[2],
                rms[3],
                rms[4],
                if valid { "yes" } else { "no" },
                if departures.is_empty() {
                    "-".to_string()
                } else {
                    departures.join(", ")
                }
            ));
        }
        let mut table = Table::new(&history_header);
        for n in 0..history_columns[0].len() {
            table.push(history_columns.iter().map(|col| col[n]).collect());
        }
        let caption = format!(
            "{}: open-loop response to {} turbulence (first run of each level): gusts and \
             deviations from the trimmed flight path, controls fixed at trim.",
            c.label,
            p.turbulence.model.name()
        );
        let mut figure = Figure::new(format!("{} - time histories", c.label), history);
        figure.height_px = 1200;
        out.plot(
            &format!("{}_time_histories", c.key),
            &caption,
            figure,
            table,
        );
        let mut table = Table::new(&spectrum_header);
        for n in 0..spectrum_columns[0].len() {
            table.push(spectrum_columns.iter().map(|col| col[n]).collect());
        }
        let caption = format!(
            "{}: Welch spectra ({} run(s) per level, segments of {} samples at {} s, each \
             detrended by its line) of the vertical gust (dashed: specification at the mean \
             height) and of the responses.",
            c.label, c.repeats, c.segment_samples, output_step_s
        );
        let mut figure = Figure::new(format!("{} - response spectra", c.label), spectra);
        figure.height_px = 1200;
        out.plot(&format!("{}_spectra", c.key), &caption, figure, table);
    }
    out.notes.push(note);
    out.headline = p.conditions.first().map(|c| {
        let level = p
            .levels
            .iter()
            .find(|&&l| l == TurbulenceIntensity::Moderate)
            .unwrap_or(&p.levels[0]);
        format!("{}_{}_alpha_rms_deg", c.key, level_name(*level))
    });
    Ok(out)
}
