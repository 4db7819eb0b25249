//! The binary against hostile or careless input: every reproducer of a crash, a hang or an
//! unbounded resource, and every input error that must be found before anything runs, with the
//! exit code and the position of the message.

mod common;

use common::{stderr, subsim};

fn code(o: &std::process::Output) -> Option<i32> {
    o.status.code()
}

#[test]
fn a_filter_of_many_stars_answers_at_once() {
    let stars = format!("{}x", "*".repeat(30));
    let o = subsim(&[
        "run",
        "campaigns/nightly.yaml",
        "--list",
        "--filter",
        &stars,
    ]);
    assert_eq!(code(&o), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no case selected"), "{}", stderr(&o));
    let o = subsim(&[
        "run",
        "campaigns/nightly.yaml",
        "--list",
        "--filter",
        "*****t*u*r*n*****",
    ]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("turning"));
}
