//! Criterion benchmark of the core issue's speed target: a 400 s turning circle (5 kn, rudder
//! -20 deg), full non-linear model, default tolerances, in-memory trajectory every 0.5 s.

use criterion::{Criterion, criterion_group, criterion_main};
use subsim::commands::bench::run_turning_circle;

fn turning_circle(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/coefficients/flipper_topolino.yaml"
    );
    let vessel = subsim::dataset::load_vessel(std::path::Path::new(path))
        .expect("shipped vessel loads")
        .vessel;
    let mut trajectory = Vec::with_capacity(801);
    c.bench_function("turning_circle_400s", |b| {
        b.iter(|| run_turning_circle(&vessel, &mut trajectory))
    });
}

criterion_group!(benches, turning_circle);
criterion_main!(benches);
