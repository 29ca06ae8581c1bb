//! `studies simulate FILE.toml`: an open-loop run from a trim, in any air, as a file.

use crate::output::Table;
use crate::trim_options::TrimOptions;
use crate::{StudyError, key_line, parse_toml};
use atmosphere_turbulence::{AtmosphereError, Turbulence, TurbulenceConfig, WindProfile};
use beaver_model::{
    AirMass, CONTROL_KEYS, InputSchedule, InputSignal, ModelError, OUTPUT_KEYS, STATE_KEYS,
    SimulationResult, SimulationSettings, Validity, simulate_with,
};
use serde::Deserialize;
use std::path::Path;

/// A simulation file: a trim, the simulation settings, the air and input signals.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationFile {
    /// Seed of the turbulence (default 1); the same seed flies the same gusts.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Altitude of the terrain or runway [m] (default 0, FDC's runway): a flight below it
    /// stops with an error.
    #[serde(default)]
    pub ground_altitude_m: f64,
    /// The flight condition to start from.
    pub trim: TrimOptions,
    /// Integrator and timing.
    pub simulation: SimulationSettings,
    /// Mean wind, as in the studies' `wind` tables (default calm).
    #[serde(default)]
    pub wind: WindProfile,
    /// Turbulence, as in the studies' `[turbulence]` tables, sampled every `step_s`
    /// (default none).
    pub turbulence: Option<TurbulenceConfig>,
    /// Increments added to the trimmed inputs.
    #[serde(default)]
    pub inputs: Vec<InputSignal>,
    /// The file name and text, for error messages.
    #[serde(skip)]
    source: Source,
}

#[derive(Debug, Clone, PartialEq, Default)]
struct Source {
    file: String,
    text: String,
}

fn default_seed() -> u64 {
    1
}

impl SimulationFile {
    /// Loads a simulation file and checks its settings, inputs and air; a range error names
    /// the file, the line and the key.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|e| StudyError::io(path, e))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parses and checks simulation-file text; `file` names it in error messages.
    pub fn parse(text: &str, file: &str) -> Result<Self, StudyError> {
        let mut sim: SimulationFile = parse_toml(text, file)?;
        sim.source = Source {
            file: file.into(),
            text: text.into(),
        };
        sim.validate()?;
        Ok(sim)
    }

    /// A range error at dotted key `path`, located in the file: at the key's line, or for a
    /// key that is missing, at the line of the nearest table above it that is there.
    fn invalid(&self, path: &str, message: String) -> StudyError {
        let Source { file, text } = &self.source;
        let line = std::iter::successors(Some(path), |p| p.rsplit_once('.').map(|(head, _)| head))
            .find_map(|p| key_line(text, p));
        StudyError::Invalid {
            context: match line {
                Some(line) => format!("{file}:{line}"),
                None => file.clone(),
            },
            field: path.into(),
            message,
        }
    }

    /// A model error about a setting or input, located in the file.
    fn locate(&self, table: &str, e: ModelError) -> StudyError {
        match e {
            ModelError::InvalidSetting { field, message } => {
                self.invalid(&format!("{table}.{field}"), message)
            }
            ModelError::InputOutsideLimits { index, .. } => {
                let path = format!("inputs[{index}].amplitude");
                self.invalid(&path, format!("is refused: {e}"))
            }
            other => other.into(),
        }
    }

    fn validate(&self) -> Result<(), StudyError> {
        self.simulation
            .validate()
            .map_err(|e| self.locate("simulation", e))?;
        if !self.ground_altitude_m.is_finite() {
            return Err(self.invalid(
                "ground_altitude_m",
                format!("must be finite, got {}", self.ground_altitude_m),
            ));
        }
        if self.inputs.len() > beaver_model::MAX_INPUT_SIGNALS {
            return Err(self.invalid(
                "inputs",
                format!(
                    "has {} signals, more than the limit of {}",
                    self.inputs.len(),
                    beaver_model::MAX_INPUT_SIGNALS
                ),
            ));
        }
        for (i, s) in self.inputs.iter().enumerate() {
            s.validate()
                .map_err(|e| self.locate(&format!("inputs[{i}]"), e))?;
        }
        if let Some(t) = &self.turbulence {
            t.validate().map_err(|e| self.air_error(e))?;
        }
        Ok(())
    }

    /// A `[turbulence]` error of the atmosphere crate, located in the file.
    fn air_error(&self, e: AtmosphereError) -> StudyError {
        match e {
            AtmosphereError::InvalidParameter {
                field,
                value,
                requirement,
            } => self.invalid(
                &format!("turbulence.{field}"),
                format!("= {value} is invalid: it must be {requirement}"),
            ),
            AtmosphereError::MissingParameter { field, reason } => self.invalid(
                &format!("turbulence.{field}"),
                format!("is missing: {reason}"),
            ),
            other => self.invalid("turbulence", other.to_string()),
        }
    }

    /// Trims and flies it. Open-loop inputs beyond the aircraft's limits are refused; unless
    /// `allow_outside_validity`, leaving the model's validity stops the flight with an error.
    pub fn run(&self, allow_outside_validity: bool) -> Result<SimulationResult, StudyError> {
        let (aircraft, t) = self.trim.trim().map_err(|e| match e {
            StudyError::Trim(trim_lin::TrimError::InvalidSpec { field, message }) => {
                self.invalid(&format!("trim.{field}"), message)
            }
            other => other,
        })?;
        let schedule = InputSchedule {
            trim: t.controls,
            signals: self.inputs.clone(),
        };
        schedule
            .check_limits(&aircraft.data().limits, self.simulation.duration_s)
            .map_err(|e| self.locate("inputs", e))?;
        let mut air = AirMass::new(self.wind.clone());
        if let Some(config) = &self.turbulence {
            let generator = Turbulence::new(
                &config.with_default_span(aircraft.data().geometry.span_m),
                self.seed,
            )
            .map_err(|e| self.air_error(e))?;
            air = air.with_turbulence(generator, self.simulation.step_s)?;
        }
        let validity = Validity {
            stop: !allow_outside_validity,
            ground_altitude_m: self.ground_altitude_m,
        };
        simulate_with(
            &aircraft,
            &t.state,
            &schedule,
            &mut |time, x| air.wind_input(time, x),
            &self.simulation,
            validity,
        )
        .map_err(|e| match e {
            ModelError::OutsideValidity(w) => StudyError::OutsideValidity(w),
            other => other.into(),
        })
    }
}

/// The column names of a time-history table: time, states, controls, outputs.
pub fn timeseries_header() -> Vec<String> {
    std::iter::once("time_s")
        .chain(STATE_KEYS)
        .chain(CONTROL_KEYS)
        .chain(OUTPUT_KEYS)
        .map(String::from)
        .collect()
}

/// The time history as a table with [`timeseries_header`] columns.
pub fn timeseries_table(r: &SimulationResult) -> Table {
    let mut table = Table::new(&timeseries_header());
    for (k, t) in r.times_s.iter().enumerate() {
        let mut row = Vec::with_capacity(table.header.len());
        row.push(*t);
        row.extend(r.states[k].iter());
        row.extend(r.controls[k].iter());
        row.extend(r.outputs[k].to_array());
        table.push(row);
    }
    table
}
