//! The trim options shared by `studies trim`, `studies linearize` and the `[trim]` table of
//! simulation and study files (where the keys carry their units).

use crate::StudyError;
use beaver_model::{Aircraft, AtmosphereModel, CONTROL_KEYS, STATE_KEYS};
use serde::{Deserialize, Serialize};
use trim_lin::{Trim, TrimSpec, VerticalPath};

/// A steady flight condition, as given on the command line or in a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, clap::Args)]
#[serde(deny_unknown_fields)]
pub struct TrimOptions {
    /// True airspeed [m/s].
    #[arg(long = "airspeed", allow_hyphen_values = true, value_name = "M_S")]
    pub airspeed_mps: f64,
    /// Altitude [m].
    #[arg(long = "altitude", allow_hyphen_values = true, value_name = "M")]
    pub altitude_m: f64,
    /// Rate of climb [m/s] (default: level flight).
    #[arg(
        long = "climb-rate",
        allow_hyphen_values = true,
        value_name = "M_S",
        conflicts_with = "flight_path_angle_deg"
    )]
    pub climb_rate_mps: Option<f64>,
    /// Flight-path angle [deg].
    #[arg(
        long = "flight-path-angle",
        value_name = "DEG",
        allow_hyphen_values = true
    )]
    pub flight_path_angle_deg: Option<f64>,
    /// Turn rate [deg/s], positive to the right.
    #[arg(
        long = "turn-rate",
        allow_hyphen_values = true,
        value_name = "DEG_S",
        default_value_t = 0.0
    )]
    #[serde(default)]
    pub turn_rate_degps: f64,
    /// Pull-up rate [deg/s] (wings level).
    #[arg(
        long = "pull-up-rate",
        allow_hyphen_values = true,
        value_name = "DEG_S",
        default_value_t = 0.0
    )]
    #[serde(default)]
    pub pull_up_rate_degps: f64,
    /// Heading [deg].
    #[arg(
        long = "heading",
        allow_hyphen_values = true,
        value_name = "DEG",
        default_value_t = 0.0
    )]
    #[serde(default)]
    pub heading_deg: f64,
    /// Flap deflection [deg].
    #[arg(
        long = "flaps",
        allow_hyphen_values = true,
        value_name = "DEG",
        default_value_t = 0.0
    )]
    #[serde(default)]
    pub flaps_deg: f64,
    /// Engine speed [rpm].
    #[arg(
        long = "engine-speed",
        allow_hyphen_values = true,
        value_name = "RPM",
        default_value_t = 1800.0
    )]
    #[serde(default = "default_engine_speed")]
    pub engine_speed_rpm: f64,
    /// Fixed manifold pressure [inHg]; the flight-path angle is then trimmed instead, so a
    /// climb rate or flight-path angle cannot be given with it.
    #[arg(
        long = "manifold-pressure",
        allow_hyphen_values = true,
        value_name = "INHG",
        conflicts_with_all = ["climb_rate_mps", "flight_path_angle_deg"]
    )]
    pub manifold_pressure_inhg: Option<f64>,
    /// Atmosphere model.
    #[arg(long = "atmosphere", value_enum, default_value_t = AtmosphereChoice::Fdc)]
    #[serde(default)]
    pub atmosphere: AtmosphereChoice,
}

fn default_engine_speed() -> f64 {
    1800.0
}

/// Atmosphere model names on the command line and in files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereChoice {
    /// U.S. Standard Atmosphere 1976.
    Isa1976,
    /// FDC 1.3's atmosphere (reproduces FDC's numbers).
    #[default]
    Fdc,
}

impl From<AtmosphereChoice> for AtmosphereModel {
    fn from(c: AtmosphereChoice) -> Self {
        match c {
            AtmosphereChoice::Isa1976 => AtmosphereModel::Isa1976,
            AtmosphereChoice::Fdc => AtmosphereModel::Fdc,
        }
    }
}

impl TrimOptions {
    /// Level flight at the given airspeed and altitude, FDC atmosphere.
    pub fn level(airspeed_mps: f64, altitude_m: f64) -> Self {
        TrimOptions {
            airspeed_mps,
            altitude_m,
            climb_rate_mps: None,
            flight_path_angle_deg: None,
            turn_rate_degps: 0.0,
            pull_up_rate_degps: 0.0,
            heading_deg: 0.0,
            flaps_deg: 0.0,
            engine_speed_rpm: 1800.0,
            manifold_pressure_inhg: None,
            atmosphere: AtmosphereChoice::Fdc,
        }
    }

    /// The trim specification in SI units.
    pub fn spec(&self) -> Result<TrimSpec, StudyError> {
        let vertical = match (self.climb_rate_mps, self.flight_path_angle_deg) {
            (Some(_), Some(_)) => {
                return Err(StudyError::Invalid {
                    context: "trim".into(),
                    field: "climb_rate_mps".into(),
                    message: "and flight_path_angle_deg cannot both be given".into(),
                });
            }
            (Some(_), None) | (None, Some(_)) if self.manifold_pressure_inhg.is_some() => {
                return Err(StudyError::Invalid {
                    context: "trim".into(),
                    field: "manifold_pressure_inhg".into(),
                    message: format!(
                        "and {} cannot both be given: a fixed manifold pressure trims the \
                         flight-path angle",
                        if self.climb_rate_mps.is_some() {
                            "climb_rate_mps"
                        } else {
                            "flight_path_angle_deg"
                        }
                    ),
                });
            }
            (Some(rate), None) => VerticalPath::ClimbRate(rate),
            (None, Some(deg)) => VerticalPath::FlightPathAngle(deg.to_radians()),
            (None, None) => VerticalPath::FlightPathAngle(0.0),
        };
        Ok(TrimSpec {
            airspeed_mps: self.airspeed_mps,
            altitude_m: self.altitude_m,
            vertical,
            turn_rate_radps: self.turn_rate_degps.to_radians(),
            pull_up_rate_radps: self.pull_up_rate_degps.to_radians(),
            heading_rad: self.heading_deg.to_radians(),
            flaps_rad: self.flaps_deg.to_radians(),
            engine_speed_rpm: self.engine_speed_rpm,
            manifold_pressure_inhg: self.manifold_pressure_inhg,
        })
    }

    /// The Beaver in the chosen atmosphere.
    pub fn aircraft(&self) -> Aircraft {
        Aircraft::beaver_fdc().with_atmosphere(self.atmosphere.into())
    }

    /// Trims the Beaver for these options.
    pub fn trim(&self) -> Result<(Aircraft, Trim), StudyError> {
        let aircraft = self.aircraft();
        let t = trim_lin::trim(&aircraft, &self.spec()?)?;
        Ok((aircraft, t))
    }
}

/// The JSON object of `studies trim --json` (and the `trim` member of `linearize --json`).
pub fn trim_json(t: &Trim, atmosphere: AtmosphereChoice) -> serde_json::Value {
    let state: serde_json::Map<String, serde_json::Value> = STATE_KEYS
        .iter()
        .zip(t.state.iter())
        .map(|(k, v)| (k.to_string(), (*v).into()))
        .collect();
    let inputs: serde_json::Map<String, serde_json::Value> = CONTROL_KEYS
        .iter()
        .zip(t.controls.iter())
        .map(|(k, v)| (k.to_string(), (*v).into()))
        .collect();
    serde_json::json!({
        "converged": true,
        "iterations": t.iterations,
        "residual_max": t.residual_max,
        "atmosphere": match atmosphere { AtmosphereChoice::Isa1976 => "isa1976", AtmosphereChoice::Fdc => "fdc" },
        "flight_path_angle_rad": t.flight_path_angle_rad,
        "state": state,
        "inputs": inputs,
    })
}

/// The human-readable trim table of `studies trim`.
pub fn trim_table(t: &Trim, options: &TrimOptions) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Trimmed flight: V = {} m/s, H = {} m, turn rate {} deg/s, {} atmosphere",
        options.airspeed_mps,
        options.altitude_m,
        options.turn_rate_degps,
        AtmosphereModel::from(options.atmosphere).name()
    );
    let _ = writeln!(
        s,
        "converged in {} iterations, max |x_dot(1..6)| = {:.1e}",
        t.iterations, t.residual_max
    );
    let _ = writeln!(s, "{:<24} {:>16} {:>14}", "state", "value", "");
    let deg = |k: &str| k.ends_with("_rad") || k.ends_with("_radps");
    for (k, v) in STATE_KEYS.iter().zip(t.state.iter()) {
        let extra = if deg(k) {
            format!(
                "{:>10.4} deg{}",
                v.to_degrees(),
                if k.ends_with("_radps") { "/s" } else { "" }
            )
        } else {
            String::new()
        };
        let _ = writeln!(s, "{k:<24} {v:>16.8} {extra}");
    }
    let _ = writeln!(
        s,
        "{:<24} {:>16.8} {:>10.4} deg",
        "flight_path_angle_rad",
        t.flight_path_angle_rad,
        t.flight_path_angle_rad.to_degrees()
    );
    let _ = writeln!(s, "{:<24}", "inputs");
    for (k, v) in CONTROL_KEYS.iter().zip(t.controls.iter()) {
        let extra = if deg(k) {
            format!("{:>10.4} deg", v.to_degrees())
        } else {
            String::new()
        };
        let _ = writeln!(s, "{k:<24} {v:>16.8} {extra}");
    }
    s
}
