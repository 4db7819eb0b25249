//! Criterion benchmark of the campaign issue's figure: `campaigns/thesis.yaml` end to end
//! (validation, all runs, all outputs except the report) on the machine's cores.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use subsim::campaign::files::write_all;
use subsim::campaign::plan::load_campaign;
use subsim::campaign::results::{Results, Timings};
use subsim::campaign::runner::run_cases;

fn thesis_campaign(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/thesis.yaml");
    let out = std::env::temp_dir().join(format!("subsim-bench-{}", std::process::id()));
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    c.bench_function("thesis_campaign_end_to_end", |b| {
        b.iter(|| {
            let campaign = load_campaign(&file).expect("thesis campaign is valid");
            let cases: Vec<usize> = (0..campaign.case_count()).collect();
            let results = run_cases(&campaign, &cases, &out, jobs, &|_, _, _| {});
            let record = Results::new(&campaign, &results, None);
            write_all(&out, &record, &Timings::default()).expect("outputs written");
        })
    });
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = thesis_campaign
}
criterion_main!(benches);
