//! The paper's words: each claim as Rozman & Yeomans state it (quoted, with where it
//! stands), how this project's rule reads those words, and what shows that the reduced
//! scale judges it as the paper's would. Each claim's text is a `static` beside the code
//! that applies its rule (`fig1::CLAIM_TEXT_2` beside `fig1::monotonic_in_contractility`),
//! so statement, rule and code are read and changed together; [`all`] collects them for
//! the review page and `docs/CLAIMS.md` (`report`). Quotes are the paper's sentences with
//! its LaTeX symbols written out (ζe, ζc, p0, ℓT1); "…" marks a cut.

/// A claim as the paper states it, and how this project reads it.
#[derive(Debug)]
pub struct ClaimText {
    /// The claim's number (the order of the paper's results).
    pub id: &'static str,
    /// What it is about, in a few words.
    pub title: &'static str,
    /// The paper's sentences.
    pub words: &'static [Quote],
    /// The experiments whose claims files carry this claim's verdict (studies beyond the
    /// paper, such as `fig1-scale` and `fig1-map`, are named in `scale_checks`).
    pub judged_by: &'static [&'static str],
    /// How the rule reads the words: what each phrase is taken to mean, and where the
    /// rule is knowingly stricter or weaker than the words, and why.
    pub reading: &'static str,
    /// What shows that the reduced scale judges the claim as the paper's scale would, and
    /// what is not checked yet.
    pub scale_checks: &'static str,
    /// Where the figures behind the claim depart from the paper's captions, beyond the
    /// size, time and run counts (which the review page gives from each scale).
    pub deviations: &'static str,
}

/// One passage of the paper.
#[derive(Debug)]
pub struct Quote {
    /// Where it stands, e.g. "Results" or "Fig. S3 caption".
    pub place: &'static str,
    pub words: &'static str,
}

/// The studies beyond the paper: they judge the paper's claims again on other setups (the
/// scale study) or a finer grid (the map), as scale checks, not as the claims' verdicts.
pub const STUDIES: [&str; 2] = ["fig1-scale", "fig1-map"];

/// Every claim's text, in order.
pub fn all() -> [&'static ClaimText; 14] {
    [
        &super::fig1::CLAIM_TEXT_1,
        &super::fig1::CLAIM_TEXT_2,
        &super::fig1::CLAIM_TEXT_3,
        &super::fig2::CLAIM_TEXT_4,
        &super::fig3::CLAIM_TEXT_5,
        &super::target_shape::CLAIM_TEXT_6,
        &super::target_shape::CLAIM_TEXT_7,
        &super::s4::CLAIM_TEXT_8,
        &super::s5::CLAIM_TEXT_9,
        &super::s6::CLAIM_TEXT_10,
        &super::s7::CLAIM_TEXT_11,
        &super::s8::CLAIM_TEXT_12,
        &super::s9::CLAIM_TEXT_13,
        &super::s10::CLAIM_TEXT_14,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_claim_quotes_the_paper_and_names_experiments_that_judge_it() {
        let texts = all();
        let committed = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
        let ids_of = |name: &str| -> Vec<String> {
            let file = super::super::ClaimsFile::read(&committed.join(format!("{name}.claims.json"))).unwrap();
            file.claims.into_iter().map(|c| c.id).collect()
        };
        for (k, t) in texts.iter().enumerate() {
            assert_eq!(t.id, (k + 1).to_string(), "claims in order");
            assert!(!t.words.is_empty(), "claim {}: no quote", t.id);
            assert!(
                t.words.iter().all(|q| q.words.len() > 20 && !q.place.is_empty()),
                "claim {}",
                t.id
            );
            assert!(!t.reading.is_empty() && !t.scale_checks.is_empty(), "claim {}", t.id);
            assert!(!t.judged_by.is_empty(), "claim {}", t.id);
            for name in t.judged_by {
                assert!(super::super::find(name).is_ok(), "claim {}: no experiment {name}", t.id);
                assert!(
                    ids_of(name).contains(&t.id.to_string()),
                    "{name} does not judge claim {}",
                    t.id
                );
            }
        }
        // Every claim a figure of the paper judges has its text (the studies beyond the
        // paper judge the same claims again, on other setups).
        for e in super::super::registry() {
            if STUDIES.contains(&e.name()) || !committed.join(format!("{}.claims.json", e.name())).exists() {
                continue;
            }
            for id in ids_of(e.name()) {
                assert!(
                    texts.iter().any(|t| t.id == id && t.judged_by.contains(&e.name())),
                    "{} judges claim {id}, which no claim text names it for",
                    e.name()
                );
            }
        }
    }
}
