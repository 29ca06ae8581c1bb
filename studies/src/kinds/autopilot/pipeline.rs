//! The closed-loop study pipeline every flight kind runs on:
//!
//! scenario -> [`Record::fly`] -> a [`Record`] (the samples and the time-history table with
//! named columns) -> shared panel builders ([`Record::attitude`], [`Record::bank`],
//! [`Record::climb_rate`], [`Record::beam_deviation`], mode marks [`Record::marks`]) ->
//! [`Criteria`] (each limit checked, flagged in the metrics and listed in the criteria table).
//!
//! A new closed-loop kind supplies its scenario, its metrics and its limits; the rest is here.

use super::{beam_deviation_ua, deg, transition_note};
use crate::StudyError;
use crate::base::StudyOutput;
use crate::figure::{Figure, LineStyle, Panel, Series};
use crate::output::Table;
use ::autopilot::{ClosedLoopResult, GainSet, Mode, Sample, Scenario, Transition};
use beaver_model::{cidx, idx};

/// Solid line.
pub const SOLID: LineStyle = LineStyle::Solid;
/// Dashed line (references, commands).
pub const DASHED: LineStyle = LineStyle::Dashed;

/// A flown scenario: the closed-loop result and its time history as a table of named columns.
pub struct Record {
    /// The samples and mode transitions.
    pub result: ClosedLoopResult,
    /// The time history (the study's CSV), columns named with units.
    pub table: Table,
    /// The time column [s].
    pub t: Vec<f64>,
}

impl Record {
    /// Flies `scenario` in calm air with `gains`.
    pub fn fly(scenario: &Scenario, gains: GainSet) -> Result<Self, StudyError> {
        Ok(Self::new(scenario.fly_calm(gains)?))
    }

    /// Records a result.
    pub fn new(result: ClosedLoopResult) -> Self {
        let table = history_table(&result);
        let t = column(&result, |x| x.time_s);
        Record { result, table, t }
    }

    /// Ends a one-flight kind: adds `figure` with the time history as its table to `out`.
    pub fn plot(
        self,
        mut out: StudyOutput,
        stem: &str,
        caption: &str,
        figure: Figure,
    ) -> StudyOutput {
        out.plot(stem, caption, figure, self.table);
        out
    }

    /// The column `name` of the time history (a name of [`history_table`]).
    pub fn col(&self, name: &str) -> Vec<f64> {
        self.table
            .column(name)
            .unwrap_or_else(|| panic!("the time history has no column `{name}`"))
    }

    /// A quantity of every sample.
    pub fn map(&self, f: impl Fn(&Sample) -> f64) -> Vec<f64> {
        column(&self.result, f)
    }

    /// The time of the first transition into `mode`.
    pub fn entered(&self, mode: impl Into<Mode>) -> Option<f64> {
        let mode = mode.into();
        self.result
            .transitions
            .iter()
            .find(|tr| tr.to == mode)
            .map(|tr| tr.time_s)
    }

    /// The mode transitions as figure marks.
    pub fn marks(&self) -> Vec<(f64, String)> {
        vlines(&self.result.transitions)
    }

    /// A time-history panel of named columns: (label, column, style).
    pub fn panel(
        &self,
        title: &str,
        y_label: &str,
        series: &[(&str, &str, LineStyle)],
        marks: &[(f64, String)],
    ) -> Panel {
        let series = series
            .iter()
            .map(|(label, name, style)| (*label, self.col(name), *style))
            .collect();
        panel(title, y_label, &self.t, series, marks)
    }

    /// Pitch attitude and its reference.
    pub fn attitude(&self, title: &str, marks: &[(f64, String)]) -> Panel {
        self.panel(
            title,
            "θ [deg]",
            &[
                ("θ", "theta_deg", SOLID),
                ("θ_ref", "pitch_ref_deg", DASHED),
            ],
            marks,
        )
    }

    /// Bank angle and its reference.
    pub fn bank(&self, marks: &[(f64, String)]) -> Panel {
        self.panel(
            "bank angle",
            "φ [deg]",
            &[("φ", "phi_deg", SOLID), ("φ_ref", "bank_ref_deg", DASHED)],
            marks,
        )
    }

    /// Control-surface deflections, by surface name (`elevator`, `aileron`, `rudder`): one
    /// surface on its own axis (`δe [deg]`), two or three on a common `deflection [deg]`.
    pub fn surfaces(&self, names: &[&str], marks: &[(f64, String)]) -> Panel {
        let symbol = |name: &str| match name {
            "elevator" => "δe",
            "aileron" => "δa",
            "rudder" => "δr",
            other => panic!("no control surface `{other}`"),
        };
        let columns: Vec<String> = names.iter().map(|n| format!("{n}_deg")).collect();
        let series: Vec<(&str, &str, LineStyle)> = names
            .iter()
            .zip(&columns)
            .map(|(n, c)| (symbol(n), c.as_str(), SOLID))
            .collect();
        let y_label = match names {
            [one] => format!("{} [deg]", symbol(one)),
            _ => "deflection [deg]".to_string(),
        };
        self.panel(&names.join(" and "), &y_label, &series, marks)
    }

    /// True airspeed.
    pub fn airspeed(&self, marks: &[(f64, String)]) -> Panel {
        self.panel(
            "airspeed",
            "V [m/s]",
            &[("V", "airspeed_mps", SOLID)],
            marks,
        )
    }

    /// Climb rate and its command.
    pub fn climb_rate(&self, marks: &[(f64, String)]) -> Panel {
        self.panel(
            "climb rate",
            "Ḣ [m/s]",
            &[
                ("Ḣ", "climb_rate_mps", SOLID),
                ("Ḣ command", "climb_rate_cmd_mps", DASHED),
            ],
            marks,
        )
    }

    /// The altitude error H - `h0_m` [m] of every sample, and its panel with the limits
    /// +-`limit_m`.
    pub fn altitude_error(
        &self,
        h0_m: f64,
        limit_m: f64,
        marks: &[(f64, String)],
    ) -> (Vec<f64>, Panel) {
        let dh: Vec<f64> = self.col("altitude_m").iter().map(|h| h - h0_m).collect();
        let series = vec![("ΔH", dh.clone(), SOLID)];
        let mut p = panel("altitude error", "H - H_ref [m]", &self.t, series, marks);
        p.hlines = limits(limit_m, "limit");
        (dh, p)
    }

    /// A beam-deviation panel (glideslope or localizer) with its limit: the indicated
    /// current, and with beam noise also the aircraft's deviation from the beam it flies.
    pub fn beam_deviation(
        &self,
        beam: Beam,
        noisy: bool,
        limit_ua: f64,
        marks: &[(f64, String)],
    ) -> Panel {
        let (title, y_label, label, column) = match beam {
            Beam::Glideslope => (
                "glideslope deviation",
                "i_gs [uA] (+ = fly down)",
                "i_gs",
                "gs_current_ua",
            ),
            Beam::Localizer => (
                "localizer deviation",
                "i_loc [uA] (+ = fly left)",
                "i_loc",
                "loc_current_ua",
            ),
        };
        let indicated = self.col(column);
        let series = if noisy {
            let in_beam = self.map(|x| {
                let (gs, loc) = beam_deviation_ua(x);
                if beam == Beam::Glideslope { gs } else { loc }
            });
            vec![
                ("indicated (with noise)", indicated, SOLID),
                ("aircraft in the beam", in_beam, SOLID),
            ]
        } else {
            vec![(label, indicated, SOLID)]
        };
        let mut p = panel(title, y_label, &self.t, series, marks);
        p.hlines = limits(limit_ua, "limit");
        p
    }
}

/// The two ILS beams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Beam {
    /// Vertical guidance.
    Glideslope,
    /// Lateral guidance.
    Localizer,
}

/// A study's criteria: each limit is checked, flagged in the metrics and listed in the
/// criteria table; `criteria_met` is all of them.
pub struct Criteria {
    rows: Vec<(String, f64, String, bool)>,
    all_met: bool,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            rows: Vec::new(),
            all_met: true,
        }
    }
}

impl Criteria {
    /// Checks `value <= limit`, flags it as `flag` and lists it as `label`.
    pub fn at_most(
        &mut self,
        out: &mut StudyOutput,
        flag: &str,
        label: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> bool {
        self.check(
            out,
            flag,
            label,
            value,
            format!("<= {limit}"),
            value <= limit,
        )
    }

    /// Records a criterion with its own verdict (`flag` in the metrics unless empty).
    pub fn check(
        &mut self,
        out: &mut StudyOutput,
        flag: &str,
        label: impl Into<String>,
        value: f64,
        limit: String,
        met: bool,
    ) -> bool {
        if !flag.is_empty() {
            out.flag(flag, met);
        }
        self.rows.push((label.into(), value, limit, met));
        self.all_met &= met;
        met
    }

    /// A requirement that is flagged as `flag` but not listed in the table.
    pub fn require(&mut self, out: &mut StudyOutput, flag: &str, met: bool) -> bool {
        out.flag(flag, met);
        self.all_met &= met;
        met
    }

    /// Closes a one-flight kind: its headline metric, then the criteria table for
    /// `gain_set` and the record's mode transitions as its notes.
    pub fn close(self, out: &mut StudyOutput, headline: &str, gain_set: &str, r: &Record) {
        out.headline = Some(headline.into());
        let note = self.finish(out, gain_set);
        out.notes.push(note);
        out.notes.push(transitions(r));
    }

    /// Sets `criteria_met` and returns the criteria table for gain set `gain_set`.
    pub fn finish(self, out: &mut StudyOutput, gain_set: &str) -> String {
        out.flag("criteria_met", self.all_met);
        out.criteria = (self.rows.iter())
            .map(|(label, value, limit, met)| crate::base::CriterionRow {
                label: label.clone(),
                value: *value,
                limit: limit.clone(),
                met: *met,
            })
            .collect();
        criteria_note(gain_set, &self.rows)
    }
}

/// A markdown list of criteria with measured values and verdicts.
pub fn criteria_note(gain_set: &str, rows: &[(String, f64, String, bool)]) -> String {
    let mut s = format!(
        "Criteria (gain set `{gain_set}`):\n\n| criterion | measured | limit | met |\n|---|---|---|---|\n"
    );
    for (name, value, limit, ok) in rows {
        s.push_str(&format!(
            "| {name} | {value:.3} | {limit} | {} |\n",
            if *ok { "yes" } else { "**no**" }
        ));
    }
    s
}

/// Horizontal lines at +-`limit`, the upper one labelled.
pub fn limits(limit: f64, label: &str) -> Vec<(f64, String)> {
    vec![(limit, label.into()), (-limit, "".into())]
}

/// The mode transitions as figure markers.
pub fn vlines(transitions: &[Transition]) -> Vec<(f64, String)> {
    transitions
        .iter()
        .map(|t| (t.time_s, t.to.to_string()))
        .collect()
}

/// The transition table note of a record.
pub fn transitions(r: &Record) -> String {
    transition_note(&r.result.transitions)
}

/// A time-history panel with the transitions marked.
pub fn panel(
    title: &str,
    y_label: &str,
    t: &[f64],
    series: Vec<(&str, Vec<f64>, LineStyle)>,
    marks: &[(f64, String)],
) -> Panel {
    let mut p = Panel::new(title, "time [s]", y_label);
    for (k, (label, y, style)) in series.into_iter().enumerate() {
        p.series.push(
            Series::line(label, t.to_vec(), y)
                .with_style(style)
                .with_color(k),
        );
    }
    p.vlines = marks.to_vec();
    p
}

/// One column of the result.
pub fn column(r: &ClosedLoopResult, f: impl Fn(&::autopilot::Sample) -> f64) -> Vec<f64> {
    r.samples.iter().map(f).collect()
}

/// The recorded time history as a table (angles in deg, units in the keys).
pub fn history_table(r: &ClosedLoopResult) -> Table {
    let mut header: Vec<String> = [
        "time_s",
        "airspeed_mps",
        "alpha_deg",
        "beta_deg",
        "p_degps",
        "q_degps",
        "r_degps",
        "psi_deg",
        "theta_deg",
        "phi_deg",
        "xe_m",
        "ye_m",
        "altitude_m",
        "climb_rate_mps",
        "elevator_deg",
        "aileron_deg",
        "rudder_deg",
        "manifold_pressure_inhg",
        "elevator_cmd_deg",
        "aileron_cmd_deg",
        "rudder_cmd_deg",
        "pitch_ref_deg",
        "bank_ref_deg",
        "heading_ref_deg",
        "climb_rate_cmd_mps",
        "altitude_ref_m",
        "symmetric_mode",
        "asymmetric_mode",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let has_ils = r.samples.first().is_some_and(|s| s.nav.ils.is_some());
    let has_vor = r.samples.first().is_some_and(|s| s.nav.vor.is_some());
    if has_ils {
        for k in [
            "gs_current_ua",
            "loc_current_ua",
            "gs_valid",
            "loc_valid",
            "xf_m",
            "yf_m",
            "height_above_runway_m",
            "glide_path_deviation_m",
        ] {
            header.push(k.into());
        }
    }
    if has_vor {
        for k in [
            "vor_course_deviation_deg",
            "vor_distance_m",
            "vor_valid",
            "vor_cross_track_m",
        ] {
            header.push(k.into());
        }
    }
    let mut t = Table::new(&header);
    for s in &r.samples {
        let x = &s.state;
        let mut row = vec![
            s.time_s,
            x[idx::AIRSPEED],
            deg(x[idx::ALPHA]),
            deg(x[idx::BETA]),
            deg(x[idx::P]),
            deg(x[idx::Q]),
            deg(x[idx::R]),
            deg(x[idx::PSI]),
            deg(x[idx::THETA]),
            deg(x[idx::PHI]),
            x[idx::XE],
            x[idx::YE],
            x[idx::ALTITUDE],
            s.climb_rate_mps,
            deg(s.controls[cidx::ELEVATOR]),
            deg(s.controls[cidx::AILERON]),
            deg(s.controls[cidx::RUDDER]),
            s.controls[cidx::MANIFOLD_PRESSURE],
            deg(s.commands_rad[cidx::ELEVATOR]),
            deg(s.commands_rad[cidx::AILERON]),
            deg(s.commands_rad[cidx::RUDDER]),
            deg(s.pitch_ref_rad),
            deg(s.bank_ref_rad),
            deg(s.heading_ref_rad),
            s.climb_rate_cmd_mps,
            s.altitude_ref_m,
            s.modes.symmetric.code(),
            s.modes.asymmetric.code(),
        ];
        if has_ils {
            let i = s.nav.ils.unwrap_or_default();
            row.extend([
                i.glideslope.current_ua,
                i.localizer.current_ua,
                f64::from(u8::from(i.glideslope.valid)),
                f64::from(u8::from(i.localizer.valid)),
                i.geometry.runway_frame.xf_m,
                i.geometry.runway_frame.yf_m,
                i.geometry.runway_frame.hf_m,
                i.geometry.glide_path_distance_m,
            ]);
        }
        if has_vor {
            row.extend(match s.nav.vor {
                Some(v) => [
                    deg(v.course_deviation_rad),
                    v.distance_m,
                    f64::from(u8::from(v.valid)),
                    v.distance_m * v.course_deviation_rad.sin(),
                ],
                None => [f64::NAN; 4],
            });
        }
        t.push(row);
    }
    t
}
