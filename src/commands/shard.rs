//! `--shard K/N`, and `--shard auto` / `auto/N`: K and N from the array-job environment of the
//! scheduler that started the process (README "Large sweeps: shards").
//!
//! - Slurm job arrays: K = `SLURM_ARRAY_TASK_ID` - `SLURM_ARRAY_TASK_MIN`,
//!   N = `SLURM_ARRAY_TASK_COUNT`.
//! - GitLab CI `parallel:`: K = `CI_NODE_INDEX` - 1, N = `CI_NODE_TOTAL`.
//! - Kubernetes Indexed Jobs: K = `JOB_COMPLETION_INDEX`; the pod is not told the number of
//!   completions, so N comes from `--shard auto/N`.
//!
//! With `auto/N` and a scheduler that gives N too, the two must agree.

use super::CommandError;

/// The environment variables `--shard auto` reads.
pub const VARIABLES: [&str; 6] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_COUNT",
    "CI_NODE_INDEX",
    "CI_NODE_TOTAL",
    "JOB_COMPLETION_INDEX",
];

/// Parses `K/N`, `auto` or `auto/N`; `env` looks an environment variable up.
pub fn parse_shard_with(
    s: &str,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<(usize, usize), CommandError> {
    let s = s.trim();
    let Some(rest) = s.strip_prefix("auto") else {
        return parse_fixed(s);
    };
    let given_n = match rest {
        "" => None,
        r => match r.strip_prefix('/').map(|n| n.trim().parse::<usize>()) {
            Some(Ok(n)) if n > 0 => Some(n),
            _ => {
                return Err(CommandError::Input(format!(
                    "--shard {s}: expected auto or auto/N with N >= 1, e.g. auto/8"
                )));
            }
        },
    };
    let (k, n, from) = from_scheduler(s, given_n, env)?;
    if let Some(g) = given_n
        && g != n
    {
        return Err(CommandError::Input(format!(
            "--shard {s}: {from} says {n} shard(s), not {g}"
        )));
    }
    if k >= n {
        return Err(CommandError::Input(format!(
            "--shard {s}: {from} gives shard {k} of {n} (expected 0 <= K < N)"
        )));
    }
    Ok((k, n))
}

/// Parses `K/N`.
fn parse_fixed(s: &str) -> Result<(usize, usize), CommandError> {
    let bad = || {
        CommandError::Input(format!(
            "--shard {s}: expected K/N with 0 <= K < N (e.g. 0/4), auto or auto/N"
        ))
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

/// (K, N, where they came from) out of the scheduler's variables.
fn from_scheduler(
    s: &str,
    given_n: Option<usize>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<(usize, usize, &'static str), CommandError> {
    let number = |name: &str| -> Result<Option<usize>, CommandError> {
        match env(name) {
            None => Ok(None),
            Some(v) => v.trim().parse().map(Some).map_err(|_| {
                CommandError::Input(format!(
                    "--shard {s}: {name}={v} is not a whole number >= 0"
                ))
            }),
        }
    };
    if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let Some(count) = number("SLURM_ARRAY_TASK_COUNT")? else {
            return Err(CommandError::Input(format!(
                "--shard {s}: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not"
            )));
        };
        let k = id.checked_sub(min).ok_or_else(|| {
            CommandError::Input(format!(
                "--shard {s}: SLURM_ARRAY_TASK_ID={id} is below SLURM_ARRAY_TASK_MIN={min}"
            ))
        })?;
        return Ok((
            k,
            count,
            "Slurm (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT)",
        ));
    }
    if let Some(index) = number("CI_NODE_INDEX")? {
        let Some(total) = number("CI_NODE_TOTAL")? else {
            return Err(CommandError::Input(format!(
                "--shard {s}: CI_NODE_INDEX is set but CI_NODE_TOTAL is not"
            )));
        };
        let k = index.checked_sub(1).ok_or_else(|| {
            CommandError::Input(format!(
                "--shard {s}: CI_NODE_INDEX=0, expected 1 to CI_NODE_TOTAL"
            ))
        })?;
        return Ok((k, total, "GitLab CI (CI_NODE_INDEX - 1 of CI_NODE_TOTAL)"));
    }
    if let Some(k) = number("JOB_COMPLETION_INDEX")? {
        let Some(n) = given_n else {
            return Err(CommandError::Input(format!(
                "--shard {s}: JOB_COMPLETION_INDEX={k} (a Kubernetes Indexed Job) gives K but not \
                 N, the pod is not told the completions count: pass --shard auto/N"
            )));
        };
        return Ok((k, n, "Kubernetes (JOB_COMPLETION_INDEX)"));
    }
    Err(CommandError::Input(format!(
        "--shard {s}: no array-job environment found: none of {} is set; \
         give --shard K/N (GitHub Actions: --shard ${{{{ matrix.shard }}}}/N)",
        VARIABLES.join(", ")
    )))
}

/// Parses `--shard` with the process's environment.
pub fn parse_shard(s: &str) -> Result<(usize, usize), CommandError> {
    parse_shard_with(s, &|name| std::env::var(name).ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(vars: &[(&str, &str)], s: &str) -> Result<(usize, usize), String> {
        let vars: Vec<(String, String)> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        let env = move |name: &str| vars.iter().find(|(k, _)| k == name).map(|(_, v)| v.clone());
        parse_shard_with(s, &env).map_err(|e| e.to_string())
    }

    #[test]
    fn fixed_shards_parse_and_bad_ones_say_what_is_expected() {
        assert_eq!(with(&[], "2/5"), Ok((2, 5)));
        for bad in ["5/5", "1", "a/2", "0/0", "-1/3"] {
            let e = with(&[], bad).unwrap_err();
            assert!(e.contains("expected K/N with 0 <= K < N"), "{bad}: {e}");
        }
    }

    #[test]
    fn slurm_gitlab_and_kubernetes_give_k_and_n() {
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "12"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(with(&slurm, "auto"), Ok((2, 4)));
        assert_eq!(with(&slurm, "auto/4"), Ok((2, 4)));
        let e = with(&slurm, "auto/5").unwrap_err();
        assert!(e.contains("says 4 shard(s), not 5"), "{e}");
        let gitlab = [("CI_NODE_INDEX", "3"), ("CI_NODE_TOTAL", "3")];
        assert_eq!(with(&gitlab, "auto"), Ok((2, 3)));
        let e = with(&[("CI_NODE_INDEX", "0"), ("CI_NODE_TOTAL", "3")], "auto").unwrap_err();
        assert!(e.contains("CI_NODE_INDEX=0"), "{e}");
        let k8s = [("JOB_COMPLETION_INDEX", "7")];
        assert_eq!(with(&k8s, "auto/8"), Ok((7, 8)));
        let e = with(&k8s, "auto").unwrap_err();
        assert!(e.contains("pass --shard auto/N"), "{e}");
        let e = with(&k8s, "auto/7").unwrap_err();
        assert!(e.contains("gives shard 7 of 7"), "{e}");
        let e = with(&[("JOB_COMPLETION_INDEX", "x")], "auto/8").unwrap_err();
        assert!(
            e.contains("JOB_COMPLETION_INDEX=x is not a whole number"),
            "{e}"
        );
    }

    #[test]
    fn auto_without_a_scheduler_is_a_clear_error() {
        let e = with(&[], "auto").unwrap_err();
        assert!(e.contains("no array-job environment found"), "{e}");
        assert!(e.contains("SLURM_ARRAY_TASK_ID") && e.contains("JOB_COMPLETION_INDEX"));
        assert!(e.contains("--shard ${{ matrix.shard }}/N"), "{e}");
        let e = with(&[], "auto/x").unwrap_err();
        assert!(e.contains("expected auto or auto/N"), "{e}");
    }
}
