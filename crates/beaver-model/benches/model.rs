//! Cost of the model's hot path: one derivative evaluation and one RK4 step from FDC's cr4520
//! trim. Targets (issue 2): derivative <= 300 ns; the 60 s RK4 run at 100 Hz (target <= 5 ms)
//! is `rk4_60s_100hz_run/calm_zero_wind` of the turbulence bench, beside its turbulent runs.

use beaver_model::fixtures::cr4520;
use beaver_model::integrate::rk4_step;
use beaver_model::{Aircraft, State, WindInput};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let beaver = Aircraft::beaver_fdc();
    let (x, u) = cr4520();
    let wind = WindInput::zeros();
    c.bench_function("derivative", |b| {
        b.iter(|| {
            beaver
                .derivatives(black_box(&x), black_box(&u), &wind)
                .unwrap()
        })
    });
    let mut f = |_t: f64, s: &State| beaver.derivatives(s, &u, &wind);
    c.bench_function("rk4_step", |b| {
        b.iter(|| rk4_step(&mut f, 0.0, black_box(&x), 0.01).unwrap())
    });
}

criterion_group!(model, benches);
criterion_main!(model);
