//! The right-hand side and the stepping loop do not allocate: a counting global allocator
//! observes a 400 s turning circle (counted per thread).

use std::path::Path;

use subsim::commands::bench::turning_circle_400s;
use subsim::physics::dynamics::Model;
use subsim::physics::simulate::simulate;

mod counting_alloc;
use counting_alloc::allocations;

#[test]
fn right_hand_side_and_steps_do_not_allocate() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    let vessel = subsim::dataset::load_vessel(&path).unwrap().vessel;
    let (setup, mut schedule) = turning_circle_400s(&vessel);

    let model = Model::new(
        &vessel,
        setup.options,
        schedule_commands(&schedule),
        &setup.initial,
    );
    let before = allocations();
    let mut acc = 0.0;
    for k in 0..1000 {
        acc += model.derivative(k as f64 * 0.1, &setup.initial)[5];
    }
    assert!(acc.is_finite());
    assert_eq!(allocations() - before, 0, "rhs allocated");

    let mut samples = 0usize;
    let before = allocations();
    let summary = simulate(&vessel, &setup, &mut schedule, &mut |_| samples += 1);
    let during = allocations() - before;
    assert_eq!(samples, 801);
    assert!(summary.counters.steps > 200);
    // The model's history buffers (reserved once) and the switch list: a handful of
    // allocations for the whole run, none per step.
    assert!(
        during <= 8,
        "{during} allocations in a run of {} steps",
        summary.counters.steps
    );
}

fn schedule_commands(
    s: &subsim::manoeuvre::schedule::Schedule,
) -> subsim::physics::dynamics::Commands {
    use subsim::physics::simulate::Control;
    s.commands()
}
