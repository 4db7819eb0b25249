//! The cluster flows of examples/cluster/, run locally: N processes started as a Slurm job
//! array, a Kubernetes Indexed Job or a GitLab `parallel:` job would start them (their
//! environment variables set), `--shard auto`, then `subsim merge`; the merged folder holds
//! exactly what a single run writes.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{root, run_into, stderr, subsim, tempdir};
use subsim::commands::shard::VARIABLES;

/// Five short cases: with three shards, shards of two, two and one case.
const FIVE: &str = r#"manoeuvres:
  - name: turn
    kind: turning_circle
    with: {duration_s: 60, rudder_deg: -20}
    sweep: {speed_kn: [4, 5, 6, 7, 8]}
"#;

const N: usize = 3;

fn campaign(dir: &Path) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let path = dir.join("c.yaml");
    std::fs::write(&path, format!("vessel: {}\n{FIVE}", vessel.display())).unwrap();
    path
}

/// `subsim run` with only the scheduler variables `env` set of those `--shard auto` reads.
fn command(c: &Path, out: &Path, shard: &str, env: &[(String, String)]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_subsim"));
    cmd.args(["run", c.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(["--shard", shard, "--jobs", "1"])
        .current_dir(root());
    for v in VARIABLES {
        cmd.env_remove(v);
    }
    cmd.envs(env.iter().map(|(k, v)| (k, v)));
    cmd
}

/// Runs the N shard processes at once, then merges them; returns the merged folder.
fn cluster(
    dir: &Path,
    c: &Path,
    shard: &str,
    env_of: &dyn Fn(usize) -> Vec<(String, String)>,
) -> PathBuf {
    let children: Vec<_> = (0..N)
        .map(|k| {
            let out = dir.join(format!("shard-{k}"));
            command(c, &out, shard, &env_of(k))
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut shards = Vec::new();
    for (k, child) in children.into_iter().enumerate() {
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "shard {k}: {}", stderr(&o));
        let r = json(&dir.join(format!("shard-{k}/results.json")));
        assert_eq!(r["shard"], format!("{k}/{N}"));
        shards.push(dir.join(format!("shard-{k}")).to_str().unwrap().to_string());
    }
    let merged = dir.join("merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(shards.iter().map(String::as_str));
    let o = subsim(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    merged
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(path)).unwrap()
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn vars(pairs: &[(&str, String)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect()
}

/// The merged folder holds the single run's results.json, junit.xml, manifest and traces.
fn assert_like_single(single: &Path, merged: &Path) {
    for f in ["results.json", "junit.xml", "manifest.json"] {
        assert_eq!(read(&single.join(f)), read(&merged.join(f)), "{f}");
    }
    let r = json(&single.join("results.json"));
    for case in r["cases"].as_array().unwrap() {
        let id = case["id"].as_str().unwrap();
        for f in ["trace.csv", "trace.mcap"] {
            let rel = Path::new("cases").join(id).join(f);
            assert_eq!(
                read(&single.join(&rel)),
                read(&merged.join(&rel)),
                "{id} {f}"
            );
        }
    }
}

fn single_run(dir: &Path, c: &Path) -> PathBuf {
    let single = dir.join("single");
    let o = run_into(c, &single, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    single
}

#[test]
fn a_slurm_job_array_then_merge_gives_the_single_run() {
    let dir = tempdir("cluster-slurm");
    let c = campaign(&dir);
    let single = single_run(&dir, &c);
    // An array 10-12: the task ids do not start at 0.
    let merged = cluster(&dir, &c, "auto", &|k| {
        vars(&[
            ("SLURM_ARRAY_TASK_ID", (10 + k).to_string()),
            ("SLURM_ARRAY_TASK_MIN", "10".into()),
            ("SLURM_ARRAY_TASK_COUNT", N.to_string()),
        ])
    });
    assert_like_single(&single, &merged);
}

#[test]
fn a_kubernetes_indexed_job_then_merge_gives_the_single_run() {
    let dir = tempdir("cluster-k8s");
    let c = campaign(&dir);
    let single = single_run(&dir, &c);
    let merged = cluster(&dir, &c, &format!("auto/{N}"), &|k| {
        vars(&[("JOB_COMPLETION_INDEX", k.to_string())])
    });
    assert_like_single(&single, &merged);
    // Without N the pod cannot know the number of shards.
    let o = command(
        &c,
        &dir.join("x"),
        "auto",
        &vars(&[("JOB_COMPLETION_INDEX", "0".into())]),
    )
    .output()
    .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("pass --shard auto/N"), "{e}");
}

#[test]
fn a_gitlab_parallel_job_then_merge_gives_the_single_run() {
    let dir = tempdir("cluster-gitlab");
    let c = campaign(&dir);
    let single = single_run(&dir, &c);
    let merged = cluster(&dir, &c, "auto", &|k| {
        vars(&[
            ("CI_NODE_INDEX", (k + 1).to_string()),
            ("CI_NODE_TOTAL", N.to_string()),
        ])
    });
    assert_like_single(&single, &merged);
}

#[test]
fn shard_auto_without_a_scheduler_fails_with_a_clear_error() {
    let dir = tempdir("cluster-none");
    let c = campaign(&dir);
    let out = dir.join("out");
    let o: Output = command(&c, &out, "auto", &[]).output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("--shard auto: no array-job environment found")
            && e.contains("SLURM_ARRAY_TASK_ID")
            && e.contains("CI_NODE_INDEX")
            && e.contains("JOB_COMPLETION_INDEX"),
        "{e}"
    );
    assert!(!out.exists(), "nothing runs");
}

#[test]
fn the_cluster_examples_run_shards_then_merge() {
    let ex = root().join("examples/cluster");
    let text = |f: &str| String::from_utf8(read(&ex.join(f))).unwrap();
    let slurm = text("slurm.sh");
    assert!(slurm.contains("#SBATCH --array=") && slurm.contains("--shard auto"));
    assert!(slurm.contains("subsim merge"));
    let k8s = text("kubernetes-indexed-job.yaml");
    assert!(k8s.contains("completionMode: Indexed") && k8s.contains("--shard auto/8"));
    assert!(text("kubernetes-merge-job.yaml").contains("subsim merge"));
    let gh = text("github-actions.yml");
    assert!(gh.contains("--shard ${{ matrix.shard }}/4") && gh.contains("subsim merge"));
    let gl = text("gitlab-ci.yml");
    assert!(gl.contains("parallel:") && gl.contains("--shard auto") && gl.contains("merge"));
}
