//! Open-loop simulation: input signals, integration between breakpoints, validity checks.
//!
//! Inputs are increments added to the trimmed controls. Every discontinuity of an input
//! (start and end of a step, pulse or doublet) is a breakpoint: the integrators step exactly
//! onto it and no step straddles a jump, so RK4 keeps its order and Dormand-Prince its error
//! control. Between breakpoints the input is evaluated at each stage time; a stage at the end
//! of a segment takes the input's left limit (the step belongs to the interval before the jump),
//! a stage at its start the right limit.

use crate::aero::ForceMomentModel;
use crate::eom::Aircraft;
use crate::integrate::{StepStats, Tolerance, dopri5, rk4_step};
use crate::outputs::Outputs;
use crate::{Controls, ModelError, STATE_KEYS, State, WindInput, idx};
use serde::{Deserialize, Serialize};

/// A control channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Elevator deflection (amplitude in deg).
    Elevator,
    /// Aileron deflection (deg).
    Aileron,
    /// Rudder deflection (deg).
    Rudder,
    /// Flap deflection (deg).
    Flaps,
    /// Engine speed (rpm).
    EngineSpeed,
    /// Manifold pressure (inHg).
    ManifoldPressure,
}

impl Channel {
    /// Every channel, in control-vector order.
    pub const ALL: [Channel; 6] = [
        Channel::Elevator,
        Channel::Aileron,
        Channel::Rudder,
        Channel::Flaps,
        Channel::EngineSpeed,
        Channel::ManifoldPressure,
    ];

    /// Index in the control vector.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The channel's name in files and messages (`engine_speed`).
    pub fn key(self) -> &'static str {
        [
            "elevator",
            "aileron",
            "rudder",
            "flaps",
            "engine_speed",
            "manifold_pressure",
        ][self.index()]
    }

    /// The user's unit of the channel's amplitude.
    pub fn unit(self) -> &'static str {
        match self {
            Channel::EngineSpeed => "rpm",
            Channel::ManifoldPressure => "inHg",
            _ => "deg",
        }
    }

    /// Factor from the user's unit (deg, rpm, inHg) to the model's (rad, rpm, inHg).
    pub fn to_model_units(self) -> f64 {
        match self {
            Channel::EngineSpeed | Channel::ManifoldPressure => 1.0,
            _ => std::f64::consts::PI / 180.0,
        }
    }
}

/// The time shape of an input signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// 0 before `start_s`, `amplitude` after.
    Step,
    /// `amplitude` for `duration_s` from `start_s`.
    Pulse,
    /// +`amplitude` for `duration_s`, then -`amplitude` for `duration_s`.
    Doublet,
    /// Rises linearly from 0 to `amplitude` over `duration_s`, then holds.
    Ramp,
    /// `amplitude sin(2 pi (t - start_s) / duration_s)` after `start_s` (`duration_s` = period).
    Sine,
}

/// One input signal on one channel, as written in a simulation file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputSignal {
    /// The control channel.
    pub channel: Channel,
    /// The shape.
    pub shape: Shape,
    /// Start time [s].
    pub start_s: f64,
    /// Amplitude in deg for surfaces, rpm or inHg for the engine.
    pub amplitude: f64,
    /// Pulse width, doublet half-period, ramp time or sine period [s] (unused for steps).
    #[serde(default)]
    pub duration_s: f64,
}

impl InputSignal {
    /// Checks the signal's timing.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(self.start_s.is_finite() && self.start_s >= 0.0) {
            return Err(ModelError::InvalidSetting {
                field: "start_s",
                message: format!("must be >= 0, got {}", self.start_s),
            });
        }
        if !self.amplitude.is_finite() {
            return Err(ModelError::InvalidSetting {
                field: "amplitude",
                message: "must be finite".into(),
            });
        }
        if self.shape != Shape::Step && !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(ModelError::InvalidSetting {
                field: "duration_s",
                message: format!(
                    "a {:?} input needs duration_s > 0, got {}",
                    self.shape, self.duration_s
                ),
            });
        }
        Ok(())
    }

    /// The signal's value at `t` in the user's unit; right-continuous at breakpoints.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.evaluate(t, false)
    }

    /// The left limit of the signal at `t` (the value just before a jump at `t`).
    #[inline]
    pub fn value_before(&self, t: f64) -> f64 {
        self.evaluate(t, true)
    }

    #[inline]
    fn evaluate(&self, t: f64, left: bool) -> f64 {
        let s = t - self.start_s;
        // Before `edge` (strictly, or up to and including it for the left limit).
        let before = |edge: f64| if left { s <= edge } else { s < edge };
        if before(0.0) {
            return 0.0;
        }
        let d = self.duration_s;
        let a = self.amplitude;
        match self.shape {
            Shape::Step => a,
            Shape::Pulse => {
                if before(d) {
                    a
                } else {
                    0.0
                }
            }
            Shape::Doublet => {
                if before(d) {
                    a
                } else if before(2.0 * d) {
                    -a
                } else {
                    0.0
                }
            }
            Shape::Ramp => a * (s / d).min(1.0),
            Shape::Sine => a * (std::f64::consts::TAU * s / d).sin(),
        }
    }

    /// The times where the signal or its slope jumps.
    pub fn breakpoints(&self) -> impl Iterator<Item = f64> {
        let (t, d) = (self.start_s, self.duration_s);
        let n = match self.shape {
            Shape::Step | Shape::Sine => 1,
            Shape::Pulse | Shape::Ramp => 2,
            Shape::Doublet => 3,
        };
        (0..n).map(move |i| t + i as f64 * d)
    }
}

/// The controls as a function of time: trimmed controls plus input signals.
#[derive(Debug, Clone, PartialEq)]
pub struct InputSchedule {
    /// The trimmed controls the signals are added to.
    pub trim: Controls,
    /// The signals.
    pub signals: Vec<InputSignal>,
}

impl InputSchedule {
    /// The controls `trim` held, no signals.
    pub fn held(trim: Controls) -> Self {
        InputSchedule {
            trim,
            signals: Vec::new(),
        }
    }

    /// Controls at time `t` (right-continuous: after a jump at `t`).
    #[inline]
    pub fn controls(&self, t: f64) -> Controls {
        let mut u = self.trim;
        for s in &self.signals {
            u[s.channel.index()] += s.value(t) * s.channel.to_model_units();
        }
        u
    }

    /// Controls just before `t` (the left limit), for the last stage of a step that ends on a
    /// breakpoint: that step belongs to the interval before the jump.
    #[inline]
    pub fn controls_before(&self, t: f64) -> Controls {
        let mut u = self.trim;
        for s in &self.signals {
            u[s.channel.index()] += s.value_before(t) * s.channel.to_model_units();
        }
        u
    }

    /// Refuses inputs that take a control beyond the aircraft's limits within `end_s`, naming
    /// the channel and the input. Steps, pulses, doublets and ramps are piecewise linear, so
    /// their extremes lie on breakpoints, where both one-sided values are checked; a sine
    /// counts with its full amplitude, either sign, from its start on (conservative).
    pub fn check_limits(&self, limits: &crate::Limits, end_s: f64) -> Result<(), ModelError> {
        let bounds = limits.control_bounds();
        let mut times: Vec<f64> = vec![0.0, end_s];
        times.extend(
            self.signals
                .iter()
                .flat_map(|s| s.breakpoints())
                .filter(|&t| t <= end_s),
        );
        // In time order, so the error names the first time the inputs leave the limits.
        times.sort_by(f64::total_cmp);
        times.dedup();
        for &t in &times {
            for (left, u) in [(false, self.controls(t)), (true, self.controls_before(t))] {
                for channel in Channel::ALL {
                    let i = channel.index();
                    let active = |s: &&InputSignal| {
                        s.channel == channel && if left { s.start_s < t } else { s.start_s <= t }
                    };
                    let sine: f64 = self
                        .signals
                        .iter()
                        .filter(active)
                        .filter(|s| s.shape == Shape::Sine)
                        .map(|s| s.amplitude.abs() * channel.to_model_units())
                        .sum();
                    let rest = u[i]
                        - self
                            .signals
                            .iter()
                            .filter(|s| s.channel == channel && s.shape == Shape::Sine)
                            .map(|s| {
                                let v = if left { s.value_before(t) } else { s.value(t) };
                                v * channel.to_model_units()
                            })
                            .sum::<f64>();
                    let (lo, hi) = bounds[i];
                    for value in [rest - sine, rest + sine] {
                        if !(lo..=hi).contains(&value) {
                            let index = self
                                .signals
                                .iter()
                                .position(|s| active(&s))
                                .unwrap_or_default();
                            let k = channel.to_model_units();
                            return Err(ModelError::InputOutsideLimits {
                                index,
                                channel: channel.key(),
                                unit: channel.unit(),
                                time_s: t,
                                value: value / k,
                                min: lo / k,
                                max: hi / k,
                            });
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Sorted, de-duplicated breakpoints in (0, end).
    pub fn breakpoints(&self, end_s: f64) -> Vec<f64> {
        let mut b: Vec<f64> = self
            .signals
            .iter()
            .flat_map(|s| s.breakpoints())
            .filter(|&t| t > 0.0 && t < end_s)
            .collect();
        b.sort_by(f64::total_cmp);
        b.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        b
    }
}

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Fixed-step classical Runge-Kutta 4.
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4).
    Dopri5,
}

/// Simulation settings (the `[simulation]` table of a simulation file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSettings {
    /// Simulated time [s].
    pub duration_s: f64,
    /// Integrator.
    #[serde(default)]
    pub integrator: Integrator,
    /// RK4 step, or Dormand-Prince's initial step [s]. Default 0.01 s.
    #[serde(default = "default_step")]
    pub step_s: f64,
    /// Dormand-Prince relative and absolute tolerance. Default 1e-8 (FDC's ode45 setting).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Interval of the recorded time history [s]. Default 0.05 s.
    #[serde(default = "default_output_step")]
    pub output_step_s: f64,
}

fn default_step() -> f64 {
    0.01
}
fn default_tolerance() -> f64 {
    1e-8
}
fn default_output_step() -> f64 {
    0.05
}

impl SimulationSettings {
    /// Fixed-step RK4 at `step_s` for `duration_s`, recorded every `output_step_s` (the
    /// tolerance, unused by RK4, at its default).
    pub fn rk4(duration_s: f64, step_s: f64, output_step_s: f64) -> Self {
        SimulationSettings {
            duration_s,
            integrator: Integrator::Rk4,
            step_s,
            tolerance: default_tolerance(),
            output_step_s,
        }
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), ModelError> {
        let positive = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ModelError::InvalidSetting {
                    field,
                    message: format!("must be > 0, got {v}"),
                })
            }
        };
        positive("duration_s", self.duration_s)?;
        positive("step_s", self.step_s)?;
        positive("tolerance", self.tolerance)?;
        positive("output_step_s", self.output_step_s)?;
        if self.output_step_s < self.step_s && self.integrator == Integrator::Rk4 {
            return Err(ModelError::InvalidSetting {
                field: "output_step_s",
                message: format!("must be at least the step {} s", self.step_s),
            });
        }
        let samples = self.output_samples_f64();
        if samples > MAX_OUTPUT_SAMPLES as f64 {
            return Err(ModelError::InvalidSetting {
                field: "output_step_s",
                message: format!(
                    "duration_s / output_step_s = {samples:.4e} samples exceeds the limit of \
                     {MAX_OUTPUT_SAMPLES}; raise output_step_s or shorten duration_s"
                ),
            });
        }
        let steps = self.duration_s / self.step_s;
        if self.integrator == Integrator::Rk4 && steps > MAX_STEPS {
            return Err(ModelError::InvalidSetting {
                field: "step_s",
                message: format!(
                    "duration_s / step_s = {steps:.4e} steps exceeds the limit of {MAX_STEPS:e} \
                     (the step must be at least duration_s / {MAX_STEPS:e} = {:e} s); raise \
                     step_s or shorten duration_s",
                    self.duration_s / MAX_STEPS
                ),
            });
        }
        Ok(())
    }

    /// Recorded samples after the initial one: the last lands on `duration_s` even when it is
    /// not a multiple of `output_step_s` (a 20 s run recorded every 15 s has samples at 15 s
    /// and 20 s).
    fn output_samples_f64(&self) -> f64 {
        (self.duration_s / self.output_step_s - 1e-9)
            .ceil()
            .max(1.0)
    }
}

/// Most samples one simulation records after the initial state (checked before allocating;
/// each sample holds about 0.5 kB).
pub const MAX_OUTPUT_SAMPLES: usize = 1_000_000;
/// Most fixed integration steps of one simulation: RK4 needs step_s >= duration_s / MAX_STEPS
/// (10^7 steps take about 6 s on this machine).
pub const MAX_STEPS: f64 = 1e7;
/// Most input signals of one simulation (each stage evaluates every signal, and each signal
/// adds up to three breakpoints).
pub const MAX_INPUT_SIGNALS: usize = 1000;

/// A time when the flight left the aerodynamic model's validity range (not fatal).
#[derive(Debug, Clone, PartialEq)]
pub struct ValidityWarning {
    /// When the excursion started [s].
    pub time_s: f64,
    /// The state key.
    pub variable: &'static str,
    /// Its value then.
    pub value: f64,
    /// The range it left.
    pub range: (f64, f64),
}

impl std::fmt::Display for ValidityWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (lo, hi) = self.range;
        write!(
            f,
            "at t = {:.3} s {} = {:.4} left the aerodynamic model's validity range {lo:.4} .. {hi:.4}",
            self.time_s, self.variable, self.value
        )?;
        if self.variable.ends_with("_rad") {
            let d = f64::to_degrees;
            write!(
                f,
                " ({:.2} deg, valid {:.1} .. {:.1} deg)",
                d(self.value),
                d(lo),
                d(hi)
            )?;
        }
        Ok(())
    }
}

/// What a simulation does when the flight leaves the model's validity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Validity {
    /// Stop with [`ModelError::OutsideValidity`] when airspeed, alpha or beta leave the
    /// ranges of the aircraft data ([`crate::AeroCoefficients::validity_ranges`]); otherwise
    /// fly on and record a [`ValidityWarning`].
    pub stop: bool,
    /// Altitude of the terrain or runway [m]: a flight below it always stops with
    /// [`ModelError::BelowGround`].
    pub ground_altitude_m: f64,
}

impl Validity {
    /// Warn only, no ground: what [`simulate`] does (studies that fly departures on purpose).
    pub const WARN: Validity = Validity {
        stop: false,
        ground_altitude_m: f64::NEG_INFINITY,
    };
}

/// A recorded time history.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationResult {
    /// Output times [s].
    pub times_s: Vec<f64>,
    /// States at the output times.
    pub states: Vec<State>,
    /// Controls at the output times.
    pub controls: Vec<Controls>,
    /// Additional outputs at the output times.
    pub outputs: Vec<Outputs>,
    /// Excursions out of the aerodynamic model's validity range.
    pub warnings: Vec<ValidityWarning>,
    /// Integrator work.
    pub stats: StepStats,
}

/// Limit on |beta| and |theta|: the equations divide by cos(beta) and cos(theta).
pub const ATTITUDE_LIMIT_RAD: f64 = 85.0 * std::f64::consts::PI / 180.0;

/// Checks that a state is one the equations of motion hold for.
#[inline]
pub fn check_state(t: f64, x: &State) -> Result<(), ModelError> {
    if let Some(i) = (0..x.len()).find(|&i| !x[i].is_finite()) {
        return Err(ModelError::StateOutOfRange {
            time_s: t,
            variable: STATE_KEYS[i],
            value: x[i],
        });
    }
    if x[idx::AIRSPEED] <= 0.0 {
        return Err(ModelError::StateOutOfRange {
            time_s: t,
            variable: STATE_KEYS[idx::AIRSPEED],
            value: x[idx::AIRSPEED],
        });
    }
    for i in [idx::BETA, idx::THETA] {
        if x[i].abs() >= ATTITUDE_LIMIT_RAD {
            return Err(ModelError::StateOutOfRange {
                time_s: t,
                variable: STATE_KEYS[i],
                value: x[i],
            });
        }
    }
    Ok(())
}

/// Flies the aircraft open loop from `x0` with the given inputs and wind (a function of time
/// and state, e.g. zero or a turbulence generator) and records it every `output_step_s`;
/// leaving the model's validity is only a warning ([`Validity::WARN`]).
pub fn simulate<M: ForceMomentModel>(
    aircraft: &Aircraft<M>,
    x0: &State,
    inputs: &InputSchedule,
    wind: &mut dyn FnMut(f64, &State) -> WindInput,
    settings: &SimulationSettings,
) -> Result<SimulationResult, ModelError> {
    simulate_with(aircraft, x0, inputs, wind, settings, Validity::WARN)
}

/// [`simulate`] with a validity policy: stop or warn when the flight leaves the model's
/// validity, and the ground to stop at.
pub fn simulate_with<M: ForceMomentModel>(
    aircraft: &Aircraft<M>,
    x0: &State,
    inputs: &InputSchedule,
    wind: &mut dyn FnMut(f64, &State) -> WindInput,
    settings: &SimulationSettings,
    validity: Validity,
) -> Result<SimulationResult, ModelError> {
    settings.validate()?;
    if inputs.signals.len() > MAX_INPUT_SIGNALS {
        return Err(ModelError::InvalidSetting {
            field: "inputs",
            message: format!(
                "{} input signals exceed the limit of {MAX_INPUT_SIGNALS}",
                inputs.signals.len()
            ),
        });
    }
    for s in &inputs.signals {
        s.validate()?;
    }
    check_state(0.0, x0)?;
    let end = settings.duration_s;
    let n_out = settings.output_samples_f64() as usize;
    let breakpoints = inputs.breakpoints(end);
    // The grid of times the integrator must land on: outputs and breakpoints.
    let mut stops: Vec<f64> = (1..=n_out)
        .map(|k| (k as f64 * settings.output_step_s).min(end))
        .collect();
    let n_outputs = stops.len();
    stops.extend(breakpoints);
    stops.sort_by(f64::total_cmp);
    stops.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut result = SimulationResult {
        times_s: Vec::with_capacity(n_outputs + 1),
        states: Vec::with_capacity(n_outputs + 1),
        controls: Vec::with_capacity(n_outputs + 1),
        outputs: Vec::with_capacity(n_outputs + 1),
        warnings: Vec::new(),
        stats: StepStats::default(),
    };
    let ranges = aircraft.data().aerodynamics.validity_ranges();
    let mut inside_validity = [true; 3];
    // Checks the state against the validity ranges and the ground after each step.
    let mut check_validity = |t: f64, x: &State, warnings: &mut Vec<ValidityWarning>| {
        if x[idx::ALTITUDE] < validity.ground_altitude_m {
            return Err(ModelError::BelowGround {
                time_s: t,
                altitude_m: x[idx::ALTITUDE],
                ground_altitude_m: validity.ground_altitude_m,
            });
        }
        for (inside, &(i, lo, hi)) in inside_validity.iter_mut().zip(&ranges) {
            let now = (lo..=hi).contains(&x[i]);
            if *inside && !now {
                let warning = ValidityWarning {
                    time_s: t,
                    variable: STATE_KEYS[i],
                    value: x[i],
                    range: (lo, hi),
                };
                if validity.stop {
                    return Err(ModelError::OutsideValidity(warning));
                }
                warnings.push(warning);
            }
            *inside = now;
        }
        Ok(())
    };
    check_validity(0.0, x0, &mut result.warnings)?;
    let record = |t: f64,
                  x: &State,
                  result: &mut SimulationResult,
                  wind_now: &WindInput|
     -> Result<(), ModelError> {
        let u = inputs.controls(t);
        result.times_s.push(t);
        result.states.push(*x);
        result.controls.push(u);
        result.outputs.push(
            aircraft
                .outputs(x, &u, wind_now)
                .map_err(|e| at_time(e, t))?,
        );
        Ok(())
    };
    let mut x = *x0;
    let mut t = 0.0;
    let w0 = wind(0.0, &x);
    record(0.0, &x, &mut result, &w0)?;
    let mut h_adaptive = settings.step_s;
    let output_tol = 1e-9;
    let mut next_output = 1usize;
    for &stop in &stops {
        let mut rhs = |tt: f64, xx: &State| -> Result<State, ModelError> {
            // Stages on the segment's end see the input before a jump there.
            let u = if tt >= stop - 1e-12 {
                inputs.controls_before(tt)
            } else {
                inputs.controls(tt)
            };
            let w = wind(tt, xx);
            aircraft.derivatives(xx, &u, &w).map_err(|e| at_time(e, tt))
        };
        match settings.integrator {
            Integrator::Rk4 => {
                // Fixed step, the last one shortened to land on the stop.
                while t < stop - 1e-12 {
                    let h = (stop - t).min(settings.step_s);
                    let h = if stop - (t + h) < 1e-9 { stop - t } else { h };
                    x = rk4_step(&mut rhs, t, &x, h)?;
                    t = if (stop - (t + h)).abs() < 1e-12 {
                        stop
                    } else {
                        t + h
                    };
                    result.stats.accepted += 1;
                    result.stats.evaluations += 4;
                    check_state(t, &x)?;
                    check_validity(t, &x, &mut result.warnings)?;
                }
            }
            Integrator::Dopri5 => {
                let tol = Tolerance {
                    relative: settings.tolerance,
                    absolute: settings.tolerance,
                };
                let (xn, h) = dopri5(&mut rhs, t, &x, stop, h_adaptive, tol, &mut result.stats)?;
                x = xn;
                t = stop;
                h_adaptive = h;
                check_state(t, &x)?;
                check_validity(t, &x, &mut result.warnings)?;
            }
        }
        if next_output <= n_out
            && (t - (next_output as f64 * settings.output_step_s).min(end)).abs() < output_tol
        {
            let w = wind(t, &x);
            record(t, &x, &mut result, &w)?;
            next_output += 1;
        }
    }
    Ok(result)
}

fn at_time(e: ModelError, t: f64) -> ModelError {
    match e {
        ModelError::Atmosphere(a) => ModelError::StateOutOfRange {
            time_s: t,
            variable: STATE_KEYS[idx::ALTITUDE],
            value: match a {
                atmosphere_turbulence::AtmosphereError::AltitudeOutOfRange {
                    altitude_m, ..
                } => altitude_m,
                _ => f64::NAN,
            },
        },
        other => other,
    }
}
