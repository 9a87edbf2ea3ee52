//! What the terminal and the verdict snapshots show: the claims table, the verdict lines
//! and their snapshot format, and `cellsort list` with its cost estimates. (The pages —
//! review page, claims document, checks page and the README's table — are `report`.)

use super::harness::distinct_runs;
use super::{registry, ClaimsFile, Scale, Tabled};
use crate::run::RunConfig;

/// The claims as a table, for the terminal: each claim's verdict, then each part's.
pub fn claims_table(files: &[ClaimsFile]) -> String {
    let mut s = String::new();
    for f in files.iter().filter(|f| !f.claims.is_empty()) {
        for c in &f.claims {
            s += &format!(
                "{:<10} claim {:<3} {:<5} {}\n",
                f.experiment, c.id, c.verdict, c.statement
            );
            for p in &c.parts {
                s += &format!("{:<22}{:<5} {}: {}\n", "", p.verdict, p.scope, p.numbers);
            }
        }
    }
    if s.is_empty() {
        s = "(no claims checked by these experiments)\n".into();
    }
    if files.iter().any(|f| f.scale == Scale::Smoke) {
        s += "(smoke scale: plumbing only; these verdicts judge nothing)\n";
    }
    s
}

/// Verdicts as `experiment claim N: VERDICT` lines, then one per part
/// (`experiment claim N [scope]: VERDICT`), sorted: what `validate` compares.
pub fn verdict_lines(files: &[ClaimsFile]) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for f in files {
        for c in &f.claims {
            v.push(format!("{} claim {}: {}", f.experiment, c.id, c.verdict));
            for p in &c.parts {
                v.push(format!("{} claim {} [{}]: {}", f.experiment, c.id, p.scope, p.verdict));
            }
        }
    }
    v.sort();
    v
}

/// The verdict lines in insta's snapshot format (so `cargo insta` can review them too).
pub fn verdict_snapshot(lines: &[String]) -> String {
    format!(
        "---\nsource: cellsort validate\nexpression: verdicts\n---\n{}\n",
        lines.join("\n")
    )
}

/// The verdict lines of a snapshot file (the part after insta's header).
pub fn parse_verdict_snapshot(text: &str) -> Vec<String> {
    let body = match text.strip_prefix("---\n").and_then(|rest| rest.split_once("\n---\n")) {
        Some((_, body)) => body,
        None => text,
    };
    body.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect()
}

/// `cellsort list`: every experiment with its caption and scales.
pub fn list() -> String {
    let mut s = format!(
        "Each scale: what it runs, then [distinct runs, CPU-hours at {LIST_NS_PER_CELL_STEP} ns per cell-step \
         (a 2-core AVX2 machine; strong activity costs more); a scan's first stage only, and \
         runs that stop early counted in full].\n\n"
    );
    for e in registry() {
        s += &format!("{:<8} {}\n", e.name(), e.caption());
        for scale in Scale::ALL {
            // A check not made asks for no runs (its note says why, or what it would cost).
            let cost = if e.plan(scale, None).is_empty() {
                "no runs".into()
            } else {
                plan_cost(&[e], scale)
            };
            s += &format!("{:<8}   {:<8} {} [{cost}]\n", "", scale.name(), e.note(scale));
        }
    }
    s += "all      every experiment, their shared runs once\n";
    for scale in Scale::ALL {
        s += &format!("{:<8}   {:<8} [{}]\n", "", scale.name(), plan_cost(&registry(), scale));
    }
    s
}

/// "N runs, H CPU-h": the experiments' distinct runs at `scale` (a scan's first stage)
/// and their CPU time at [`LIST_NS_PER_CELL_STEP`].
pub fn plan_cost(experiments: &[&dyn Tabled], scale: Scale) -> String {
    run_cost(&distinct_runs(experiments, scale, None))
}

/// "N runs, H CPU-h": the runs and their CPU time at [`LIST_NS_PER_CELL_STEP`].
pub fn run_cost(runs: &[RunConfig]) -> String {
    let cell_steps: f64 = runs.iter().map(RunConfig::cell_steps).sum();
    let hours = cell_steps * LIST_NS_PER_CELL_STEP * 1e-9 / 3600.0;
    format!("{}, {}", crate::jobs::counted(runs.len(), "run"), cpu_hours(hours))
}

/// The cost per cell-step `list` estimates with: 256-cell runs on the development
/// machine (AVX2, two at a time on its two cores) took 39–48 ns per cell-step at
/// moderate activity and 55 at (ζe, ζc) = (0.8, −0.8).
const LIST_NS_PER_CELL_STEP: f64 = 48.0;

/// "0.2 CPU-h", "12 CPU-h", "< 0.01 CPU-h".
fn cpu_hours(h: f64) -> String {
    if h < 0.01 {
        "< 0.01 CPU-h".into()
    } else if h < 10.0 {
        format!("{h:.2} CPU-h")
    } else {
        format!("{h:.0} CPU-h")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::find;

    #[test]
    fn list_costs_a_plan_as_its_cell_steps_at_the_stated_rate() {
        // Fig. 1(d) reduced: 150 runs of 256 cells, 3×10⁴ / 0.01 = 3×10⁶ steps each.
        let hours = 150.0 * 256.0 * 3e6 * LIST_NS_PER_CELL_STEP * 1e-9 / 3600.0;
        let fig1d = find("fig1d").unwrap();
        assert_eq!(
            plan_cost(&[fig1d], Scale::Reduced),
            format!("150 runs, {hours:.2} CPU-h")
        );
        assert!(list().contains(&format!("[150 runs, {hours:.2} CPU-h]")));
    }
}
