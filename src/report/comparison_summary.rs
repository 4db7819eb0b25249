//! The reference comparison in one line of the cover: how many cases were compared with a
//! legacy reference, how many are within tolerance, and the worst error as a share of its
//! tolerance with its case, so that the reader of the cover knows whether the model still
//! agrees with the reference before turning to the comparison section.

use serde::Serialize;

use super::comparison::{ComparisonView, ToleranceShare};

/// The cover's line on the reference comparisons.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceSummary {
    /// Cases compared with a reference.
    pub compared: usize,
    /// Those whose every channel and metric is within its tolerance.
    pub within: usize,
    /// The case of the worst share, its channel or metric and the share (`0.31`); empty when
    /// no error had a tolerance to be a share of.
    pub worst_case: String,
    pub worst_what: String,
    pub worst_share: String,
    /// The line as the cover shows it (after `Reference comparison:`).
    pub text: String,
}

/// The summary of `comparisons`, `None` when no case was compared.
pub fn summary(comparisons: &[ComparisonView]) -> Option<ReferenceSummary> {
    if comparisons.is_empty() {
        return None;
    }
    let compared = comparisons.len();
    let within = comparisons.iter().filter(|c| c.class == "pass").count();
    let worst = comparisons
        .iter()
        .filter_map(|c| c.worst.as_ref().map(|w| (c, w)))
        .fold(
            None,
            |best: Option<(&ComparisonView, &ToleranceShare)>, (c, w)| match best {
                Some((_, b)) if b.share >= w.share => best,
                _ => Some((c, w)),
            },
        );
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    let mut text = format!(
        "{compared} case{} compared, {within} within tolerance",
        plural(compared)
    );
    let (worst_case, worst_what, worst_share) = match worst {
        Some((c, w)) => {
            text.push_str(&format!(
                "; worst: {} {}, {} of its tolerance",
                c.case, w.what, w.share_text
            ));
            (c.case.clone(), w.what.clone(), w.share_text.clone())
        }
        None => Default::default(),
    };
    text.push('.');
    Some(ReferenceSummary {
        compared,
        within,
        worst_case,
        worst_what,
        worst_share,
        text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::record::num;

    fn compared(case: &str, class: &str, worst: Option<(&str, f64)>) -> ComparisonView {
        ComparisonView {
            case: case.into(),
            manoeuvre: "m".into(),
            reference_file: "r.txt".into(),
            verdict: class.to_uppercase(),
            class: class.into(),
            channels: Vec::new(),
            metrics: Vec::new(),
            figures: Vec::new(),
            notes: Vec::new(),
            localisation: None,
            worst: worst.map(|(what, share)| ToleranceShare {
                what: what.into(),
                share,
                share_text: num(share),
            }),
        }
    }

    #[test]
    fn the_summary_counts_the_cases_and_names_the_worst_share_first_on_ties() {
        let all = [
            compared("turn-5kn", "pass", Some(("psi_deg", 0.31))),
            compared("turn-25kn", "fail", Some(("u_mps", 1.75))),
            compared("zz", "fail", Some(("x0_m", 1.75))),
            compared("step", "advisory", None),
        ];
        let s = summary(&all).unwrap();
        assert_eq!((s.compared, s.within), (4, 1));
        assert_eq!(
            (
                s.worst_case.as_str(),
                s.worst_what.as_str(),
                s.worst_share.as_str()
            ),
            ("turn-25kn", "u_mps", "1.75")
        );
        assert_eq!(
            s.text,
            "4 cases compared, 1 within tolerance; worst: turn-25kn u_mps, 1.75 of its tolerance."
        );
        let one = summary(&all[3..]).unwrap();
        assert_eq!(one.text, "1 case compared, 0 within tolerance.");
        assert_eq!(summary(&[]), None);
    }
}
