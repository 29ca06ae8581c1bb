//! `wind-shear-descent`: the Beaver trimmed on a descent (air-relative) and flown open loop
//! down through mean-wind profiles - FDC's boundary layer and MIL-F-8785C's logarithmic
//! shear, or a table - each with and without a steady crosswind, against calm air. The
//! shear is met at `dW/dH * H_dot`; the airspeed it takes away, the sink it adds, and the
//! drift and bank the crosswind brings are the metrics. A run ends at its first output
//! sample at or below the ground (H <= 0, "touchdown") or at `duration_s`.

use super::display::display;
use super::turbulence_setup::{check_turbulence, fly, positive, turbulence};
use crate::StudyError;
use crate::base::{Call, StudyOutput};
use crate::figure::{Figure, LineStyle, Panel, Series};
use crate::output::Table;
use crate::trim_options::TrimOptions;
use atmosphere_turbulence::{TurbulenceConfig, WindProfile};
use beaver_model::{AirMass, InputSchedule, STATE_KEYS, SimulationSettings, idx};
use nalgebra::Vector3;
use rayon::prelude::*;
use serde::Deserialize;

crate::study_params! {
    /// Parameters of a `wind-shear-descent` study.
    pub struct Params {
        /// The trimmed descent (air-relative flight-path angle).
        pub trim: TrimOptions,
        /// Longest run [s].
        pub duration_s: f64,
        /// RK4 step [s].
        pub step_s: f64,
        /// Interval of the recorded time histories [s].
        pub output_step_s: f64,
        /// The shear profiles.
        pub profiles: Vec<ProfileCase>,
        /// The steady crosswind added to each profile in the second run.
        pub crosswind: WindProfile,
        /// Optional turbulence on top, the same gusts in every case (seeded from the study
        /// seed; none by default).
        pub turbulence: Option<TurbulenceConfig>
    }
}

/// One mean-wind profile of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileCase {
    /// Short key for metric names (`fdc_boundary_layer`).
    pub key: String,
    /// Label for figures.
    pub label: String,
    /// The profile.
    pub wind: WindProfile,
}

struct Case {
    key: String,
    label: String,
    air: AirMass,
    colour: usize,
    crosswind: bool,
}

/// Runs the study.
pub fn run(p: &Params, call: &Call) -> Result<StudyOutput, StudyError> {
    let Call { file, ctx, .. } = *call;
    let duration_s = positive(file, "duration_s", p.duration_s)?;
    let step_s = positive(file, "step_s", p.step_s)?;
    let output_step_s = positive(file, "output_step_s", p.output_step_s)?;
    if p.profiles.is_empty() {
        return Err(StudyError::Invalid {
            context: file.into(),
            field: "profiles".into(),
            message: "needs at least one [[profiles]] table".into(),
        });
    }
    let (aircraft, trim) = p.trim.trim()?;
    if let Some(t) = &p.turbulence {
        check_turbulence(file, "turbulence", t, aircraft.data())?;
    }
    let mut cases = vec![Case {
        key: "calm".into(),
        label: "calm air".into(),
        air: AirMass::calm(),
        colour: 0,
        crosswind: false,
    }];
    for (i, profile) in p.profiles.iter().enumerate() {
        for crosswind in [false, true] {
            let mut air = AirMass::new(profile.wind.clone());
            if crosswind {
                air = air.with_profile(p.crosswind.clone());
            }
            cases.push(Case {
                key: if crosswind {
                    format!("{}_crosswind", profile.key)
                } else {
                    profile.key.clone()
                },
                label: if crosswind {
                    format!("{} + crosswind", profile.label)
                } else {
                    profile.label.clone()
                },
                air,
                colour: i + 1,
                crosswind,
            });
        }
    }
    // With turbulence every case meets the same gusts (common random numbers), so the
    // cases differ by their mean wind only.
    let seed = super::seeds::sequence(p.seed_in(ctx), 1)[0];
    for case in &mut cases {
        if let Some(t) = &p.turbulence {
            let generator = turbulence(file, "turbulence", t, aircraft.data(), seed)?;
            case.air = case.air.clone().with_turbulence(generator, step_s)?;
        }
    }
    let settings = SimulationSettings::rk4(duration_s, step_s, output_step_s);
    let inputs = InputSchedule::held(trim.controls);
    let flights = cases
        .par_iter()
        .map(|case| {
            let mut air = case.air.clone();
            fly(&aircraft, &trim.state, &inputs, &mut air, &settings)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = StudyOutput::default();
    // Profiles against altitude.
    let top = p.trim.altitude_m.max(1.0);
    let heights: Vec<f64> = (0..=300).map(|k| top * k as f64 / 300.0).collect();
    let heading = trim.state[idx::PSI];
    let ahead = Vector3::new(heading.cos(), heading.sin(), 0.0);
    let right = Vector3::new(-heading.sin(), heading.cos(), 0.0);
    let mut speed_panel = Panel::new("headwind component", "headwind [m/s]", "altitude H [m]");
    let mut side_panel = Panel::new(
        "side component, from the right",
        "crosswind [m/s]",
        "altitude H [m]",
    );
    let mut gradient_panel = Panel::new("headwind shear", "d(headwind)/dH [1/s]", "altitude H [m]");
    let mut profile_table_header = vec!["altitude_m".to_string()];
    let mut profile_columns = vec![heights.clone()];
    for (i, profile) in p.profiles.iter().enumerate() {
        let air = AirMass::new(profile.wind.clone());
        let head: Vec<f64> = heights
            .iter()
            .map(|&h| -air.earth_mean_wind_mps(h).dot(&ahead))
            .collect();
        let side: Vec<f64> = heights
            .iter()
            .map(|&h| -air.earth_mean_wind_mps(h).dot(&right))
            .collect();
        let grad: Vec<f64> = heights
            .iter()
            .map(|&h| -air.earth_mean_wind_gradient_per_s(h).dot(&ahead))
            .collect();
        speed_panel
            .series
            .push(Series::line("", head.clone(), heights.clone()).with_color(i + 1));
        side_panel.series.push(
            Series::line(profile.label.clone(), side.clone(), heights.clone()).with_color(i + 1),
        );
        gradient_panel
            .series
            .push(Series::line("", grad.clone(), heights.clone()).with_color(i + 1));
        profile_table_header.push(format!("{}_headwind_mps", profile.key));
        profile_columns.push(head);
        profile_table_header.push(format!("{}_crosswind_from_right_mps", profile.key));
        profile_columns.push(side);
        profile_table_header.push(format!("{}_headwind_gradient_per_s", profile.key));
        profile_columns.push(grad);
    }
    gradient_panel.x_log = true;
    let mut table = Table::new(&profile_table_header);
    for n in 0..heights.len() {
        table.push(profile_columns.iter().map(|c| c[n]).collect());
    }
    let cross = AirMass::new(p.crosswind.clone()).earth_mean_wind_mps(0.0);
    out.plot(
        "profiles",
        &format!(
            "The mean-wind profiles: components along the approach (heading {:.0} deg) and from \
             the right, and the headwind's shear (log scale); the steady crosswind adds {:.1} m/s \
             from the right at every height.",
            p.trim.heading_deg,
            -cross.dot(&right)
        ),
        Figure {
            columns: 3,
            width_px: 1500,
            height_px: 650,
            ..Figure::new(
                "Mean-wind profiles",
                vec![speed_panel, side_panel, gradient_panel],
            )
        },
        table,
    );
    // Time histories.
    let mut long = Histories::new(&[idx::AIRSPEED, idx::ALPHA, idx::THETA, idx::ALTITUDE]);
    let mut lat = Histories::new(&[idx::BETA, idx::PHI, idx::PSI]);
    let mut track = Panel::new("ground track", "east y_e [m]", "north x_e [m]");
    let mut note = String::from(
        "| case | min airspeed [m/s] | airspeed loss [m/s] | touchdown [s] | ground distance [m] | cross-track [m] | heading change [deg] | max bank [deg] |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    let v_trim = trim.state[idx::AIRSPEED];
    for (case, flight) in cases.iter().zip(&flights) {
        let r = &flight.result;
        let end = r
            .states
            .iter()
            .position(|x| x[idx::ALTITUDE] <= 0.0)
            .map_or(r.states.len(), |k| k + 1);
        let times = &r.times_s[..end];
        let states = &r.states[..end];
        let style = if case.crosswind {
            LineStyle::Dashed
        } else {
            LineStyle::Solid
        };
        let series = |i: usize| {
            let (_, factor) = display(STATE_KEYS[i]);
            states.iter().map(|x| x[i] * factor).collect::<Vec<f64>>()
        };
        let rows = r.times_s.len();
        long.add(case, times, style, &series, rows);
        lat.add(case, times, style, &series, rows);
        let xe = series(idx::XE);
        let ye = series(idx::YE);
        track.series.push(
            Series::line("", ye.clone(), xe.clone())
                .with_style(style)
                .with_color(case.colour),
        );
        lat.column(case, "xe_m", &xe, rows);
        lat.column(case, "ye_m", &ye, rows);
        let v_min = states
            .iter()
            .fold(f64::INFINITY, |m, x| m.min(x[idx::AIRSPEED]));
        let last = states[states.len() - 1];
        let touchdown = (last[idx::ALTITUDE] <= 0.0).then(|| times[times.len() - 1]);
        let heading_change = (last[idx::PSI] - trim.state[idx::PSI]).to_degrees();
        let bank_max = states
            .iter()
            .fold(0.0_f64, |m, x| m.max(x[idx::PHI].abs()))
            .to_degrees();
        let k = &case.key;
        out.metric(format!("{k}_airspeed_min_mps"), v_min);
        out.metric(format!("{k}_airspeed_loss_mps"), v_trim - v_min);
        out.metric(
            format!("{k}_touchdown_time_s"),
            touchdown.unwrap_or(f64::NAN),
        );
        out.metric(format!("{k}_altitude_end_m"), last[idx::ALTITUDE]);
        out.metric(format!("{k}_ground_distance_m"), last[idx::XE]);
        out.metric(format!("{k}_cross_track_m"), last[idx::YE]);
        out.metric(format!("{k}_heading_change_deg"), heading_change);
        out.metric(format!("{k}_bank_max_deg"), bank_max);
        note.push_str(&format!(
            "| {} | {v_min:.2} | {:.2} | {} | {:.0} | {:.1} | {heading_change:.2} | {bank_max:.2} |\n",
            case.label,
            v_trim - v_min,
            touchdown.map_or("-".to_string(), |t| format!("{t:.1}")),
            last[idx::XE],
            last[idx::YE],
        ));
    }
    // A uniform wind added to any wind field leaves the air-relative motion as it is (the
    // wind-force terms see only dW/dt): the largest difference of the air-relative states
    // with and without the steady crosswind.
    for (i, profile) in p.profiles.iter().enumerate() {
        let (a, b) = (&flights[1 + 2 * i].result, &flights[2 + 2 * i].result);
        let mut worst = 0.0_f64;
        for (x, y) in a.states.iter().zip(&b.states) {
            for k in (0..9).chain([idx::ALTITUDE]) {
                worst = worst.max((x[k] - y[k]).abs());
            }
        }
        out.metric(
            format!("{}_crosswind_air_relative_max_difference", profile.key),
            worst,
        );
    }
    let times = flights[0].result.times_s.clone();
    let table = time_table(&times, long.header, &long.columns);
    out.plot(
        "longitudinal",
        &format!(
            "Open-loop descent from the {:.1} deg trim at {} m/s, {} m (controls fixed): \
             airspeed, angle of attack, pitch and altitude in each profile until touchdown. \
             The runs with the steady crosswind (dashed) lie exactly on those without.",
            trim.flight_path_angle_rad.to_degrees(),
            p.trim.airspeed_mps,
            p.trim.altitude_m
        ),
        Figure::new("Descent through wind shear: longitudinal", long.panels),
        table,
    );
    lat.panels.push(track);
    let table = time_table(&times, lat.header, &lat.columns);
    out.plot(
        "lateral",
        "Sideslip, bank, heading and ground track. A steady crosswind (dashed) changes only the \
         ground track: the air-relative motion is the same as without it (metrics \
         `*_crosswind_air_relative_max_difference`); β, φ and ψ move only where the wind's \
         side component changes with height (a shear not along the flight path).",
        Figure::new("Descent through wind shear: lateral", lat.panels),
        table,
    );
    out.notes.push(note);
    out.headline = p
        .profiles
        .first()
        .map(|pr| format!("{}_airspeed_loss_mps", pr.key));
    Ok(out)
}

/// Time histories of some states, one panel each with every case, and their table columns.
struct Histories {
    keys: Vec<usize>,
    panels: Vec<Panel>,
    header: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Histories {
    /// Empty panels for the states `keys` (indices into the state).
    fn new(keys: &[usize]) -> Self {
        let panels = keys
            .iter()
            .map(|&i| {
                let (label, _) = display(STATE_KEYS[i]);
                Panel::new(
                    label.split(" [").next().unwrap_or("").to_string(),
                    "time [s]",
                    label.clone(),
                )
            })
            .collect();
        Histories {
            keys: keys.to_vec(),
            panels,
            header: Vec::new(),
            columns: Vec::new(),
        }
    }

    /// Adds `case`'s column `y` as `<case>_<name>`, padded to `rows`.
    fn column(&mut self, case: &Case, name: &str, y: &[f64], rows: usize) {
        self.header.push(format!("{}_{name}", case.key));
        self.columns.push(pad(y, rows));
    }

    /// Adds `case` at `times` to every panel (its label on the first) and to the table;
    /// `series(i)` is state `i` in display units.
    fn add(
        &mut self,
        case: &Case,
        times: &[f64],
        style: LineStyle,
        series: &dyn Fn(usize) -> Vec<f64>,
        rows: usize,
    ) {
        for k in 0..self.keys.len() {
            let i = self.keys[k];
            let y = series(i);
            let label = if k == 0 {
                case.label.clone()
            } else {
                String::new()
            };
            self.panels[k].series.push(
                Series::line(label, times.to_vec(), y.clone())
                    .with_style(style)
                    .with_color(case.colour),
            );
            self.column(case, STATE_KEYS[i], &y, rows);
        }
    }
}

/// `y` padded with NaN to `n` (runs that touched down early).
fn pad(y: &[f64], n: usize) -> Vec<f64> {
    let mut v = y.to_vec();
    v.resize(n, f64::NAN);
    v
}

/// A table of `time_s` and the named columns (each as long as `times`).
fn time_table(times: &[f64], header: Vec<String>, columns: &[Vec<f64>]) -> Table {
    let mut table = Table::new(
        &std::iter::once("time_s".to_string())
            .chain(header)
            .collect::<Vec<_>>(),
    );
    for (n, t) in times.iter().enumerate() {
        table.push(
            std::iter::once(*t)
                .chain(columns.iter().map(|c| c[n]))
                .collect(),
        );
    }
    table
}
