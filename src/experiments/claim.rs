//! What a figure's claims are and how they are recorded: a verdict (PASS, FAIL,
//! UNDECIDED), a claim with one part per curve, the claims file written beside each
//! figure (`NAME.claims.json`: its claims and the runs behind them), and the claims as
//! the terminal's table and as the verdict lines `validate` compares.

use super::{stats, Scale};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// PASS, FAIL, or UNDECIDED: the data can neither show the claim nor refute it (too few
/// replicates, too much spread, a grid too coarse, or a part only a longer or larger run
/// can judge), with the reason in its numbers. UNDECIDED is never counted as PASS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Verdict {
    Pass,
    Fail,
    Undecided,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Undecided => "UNDECIDED",
        })
    }
}

impl Verdict {
    pub fn from_bool(ok: bool) -> Self {
        if ok {
            Verdict::Pass
        } else {
            Verdict::Fail
        }
    }

    /// The verdict of several together (a claim's parts, or the experiments that judge
    /// a claim): FAIL if any fails, UNDECIDED if any is undecided or there are none,
    /// PASS otherwise.
    pub fn of_all(verdicts: impl IntoIterator<Item = Verdict>) -> Verdict {
        let (mut any, mut open) = (false, false);
        for v in verdicts {
            match v {
                Verdict::Fail => return Verdict::Fail,
                Verdict::Undecided => open = true,
                Verdict::Pass => {}
            }
            any = true;
        }
        if any && !open {
            Verdict::Pass
        } else {
            Verdict::Undecided
        }
    }
}

/// One claim of the paper, checked on this experiment's data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// The claim's number in SPEC §4.
    pub id: String,
    pub statement: String,
    /// The rule applied, with its tolerances, in words.
    pub rule: String,
    /// PASS only if every part passes.
    pub verdict: Verdict,
    /// Where it holds and where it fails, with the deciding numbers, in one line.
    pub numbers: String,
    /// Each curve's (or condition's) own result.
    pub parts: Vec<ClaimPart>,
}

/// The result of a claim on one curve (or one of its conditions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimPart {
    /// Which curve or condition, e.g. `ζe = 0.8`.
    pub scope: String,
    pub verdict: Verdict,
    pub numbers: String,
}

impl ClaimPart {
    /// A part from a rule's finding (an undecided finding says why in its numbers).
    pub fn of(scope: impl Into<String>, finding: stats::Finding) -> ClaimPart {
        ClaimPart {
            scope: scope.into(),
            verdict: match finding.outcome {
                stats::Outcome::Holds => Verdict::Pass,
                stats::Outcome::Fails => Verdict::Fail,
                stats::Outcome::Undecided => Verdict::Undecided,
            },
            numbers: finding.numbers,
        }
    }
}

impl Claim {
    /// A claim judged part by part: PASS if every part passes, FAIL if any fails, and
    /// otherwise UNDECIDED (nothing to judge is UNDECIDED too); the summary says where it
    /// holds and gives the numbers of every part that fails or is undecided.
    pub fn from_parts(id: &str, statement: &str, rule: String, parts: Vec<ClaimPart>) -> Claim {
        let scopes = |v: Verdict| -> Vec<&str> {
            parts
                .iter()
                .filter(|p| p.verdict == v)
                .map(|p| p.scope.as_str())
                .collect()
        };
        let (holds, fails, open) = (scopes(Verdict::Pass), scopes(Verdict::Fail), scopes(Verdict::Undecided));
        let listed = |v: Verdict| -> String {
            parts
                .iter()
                .filter(|p| p.verdict == v)
                .map(|p| format!("at {}: {}", p.scope, p.numbers))
                .collect::<Vec<_>>()
                .join("; ")
        };
        let numbers = if parts.is_empty() {
            "nothing to judge: no curve of the claim is in the data".to_string()
        } else if fails.is_empty() && open.is_empty() {
            format!("holds for {}", holds.join("; "))
        } else {
            let mut text = if holds.is_empty() {
                "holds nowhere".to_string()
            } else {
                format!("holds for {}", holds.join("; "))
            };
            if !fails.is_empty() {
                text += &format!("; fails {}", listed(Verdict::Fail));
            }
            if !open.is_empty() {
                text += &format!("; undecided {}", listed(Verdict::Undecided));
            }
            text
        };
        Claim {
            id: id.into(),
            statement: statement.into(),
            rule,
            verdict: Verdict::of_all(parts.iter().map(|p| p.verdict)),
            numbers,
            parts,
        }
    }
}

/// One run behind a figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRef {
    /// Its cache key (changes with the code version).
    pub key: String,
    /// sha256 of its resolved config (independent of the code version).
    pub config_sha256: String,
    /// sha256 of its final state's exact bits.
    pub final_state_sha256: String,
    /// The state it passes through at a fiftieth of its steps, which `verify --prefixes`
    /// re-simulates (absent in files made before it was recorded: `rejudge` adds it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prefix: Option<crate::run::Prefix>,
}

/// The claims file written beside a figure.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ClaimsFile {
    pub experiment: String,
    pub caption: String,
    pub scale: Scale,
    /// The replicate override (`--seeds`), if any.
    pub seeds: Option<usize>,
    pub scale_note: String,
    pub claims: Vec<Claim>,
    /// The runs behind the figure, in the order of the table's `run` column.
    pub runs: Vec<RunRef>,
    /// At the check scale `larger`: the CPU-hours its runs took (the sum of their
    /// recorded wall times, each run on one core), for the checks page.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_hours: Option<f64>,
}

impl ClaimsFile {
    /// A claims file from disk (an error naming the file if it is not one).
    pub fn read(path: &Path) -> Result<ClaimsFile> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| Error::BadData {
            path: path.into(),
            message: format!("not a claims file: {e}"),
        })
    }
}
