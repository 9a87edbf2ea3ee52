//! The review page, `figures/README.md`, and the claims document, `docs/CLAIMS.md`: every
//! claim with the paper's words and every part's verdict and numbers, the paper's
//! numbers beside the project's, and every experiment's figure, command, scale and how
//! that scale differs from the paper's — from the committed claims files and tables and
//! the claim texts beside the code.

use super::paper::{all as claim_texts, ClaimText};
use super::paper_numbers::paper_numbers;
use super::stats::ranking;
use super::{find, plan_cost, registry, Check, ClaimsFile, Scale, Table, Tabled, Verdict};
use crate::error::Result;
use crate::run::RunConfig;
use std::path::Path;

/// A table cell: `|` escaped, on one line.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// Reads `NAME.claims.json` from `dir`: None if there is none, an error if it is not a
/// claims file.
fn read(dir: &Path, name: &str) -> Result<Option<ClaimsFile>> {
    let path = dir.join(format!("{name}.claims.json"));
    if !path.exists() {
        return Ok(None);
    }
    ClaimsFile::read(&path).map(Some)
}

fn badge(v: Verdict) -> &'static str {
    match v {
        Verdict::Pass => "**PASS**",
        Verdict::Fail => "**FAIL**",
        Verdict::Undecided => "**UNDECIDED**",
    }
}

/// The verdict of a claim over the experiments that judge it ([`Verdict::of_all`]: one
/// not made yet leaves it UNDECIDED only if none is made).
fn overall(files: &[(&'static str, Option<ClaimsFile>)], text: &ClaimText) -> Verdict {
    Verdict::of_all(
        text.judged_by
            .iter()
            .filter_map(|name| files.iter().find(|(n, _)| n == name))
            .filter_map(|(_, f)| f.as_ref())
            .flat_map(|f| f.claims.iter().filter(|c| c.id == text.id).map(|c| c.verdict)),
    )
}

/// How a figure's reduced scale differs from its full one (the paper's sizes and times,
/// and its run counts where it states them), from the two plans: cells, t_end, points
/// and runs per point; generated, so it cannot drift from the code.
pub fn differs_from_paper(exp: &dyn Tabled) -> String {
    struct Shape {
        cells: Vec<usize>,
        t_end: Vec<f64>,
        points: usize,
        per_point: usize,
    }
    let shape = |scale: Scale| {
        let plan = super::configs(&exp.plan(scale, None));
        let mut cells: Vec<usize> = plan.iter().map(RunConfig::n_cells).collect();
        cells.sort_unstable();
        cells.dedup();
        let mut t_end: Vec<f64> = plan.iter().map(|c| c.t_end).collect();
        t_end.sort_by(f64::total_cmp);
        t_end.dedup();
        let mut groups: std::collections::BTreeMap<String, usize> = Default::default();
        for c in &plan {
            *groups
                .entry(RunConfig { seed: 0, ..c.clone() }.canonical_json())
                .or_default() += 1;
        }
        Shape {
            cells,
            t_end,
            points: groups.len(),
            per_point: groups.values().copied().max().unwrap_or(0),
        }
    };
    let list = |v: &[String]| v.join(", ");
    let (r, f) = (shape(Scale::Reduced), shape(Scale::Full));
    let mut d = Vec::new();
    if r.cells != f.cells {
        let show = |v: &[usize]| list(&v.iter().map(|c| c.to_string()).collect::<Vec<_>>());
        d.push(format!("{} cells (paper: {})", show(&r.cells), show(&f.cells)));
    }
    if r.t_end != f.t_end {
        let show = |v: &[f64]| list(&v.iter().map(|t| t.to_string()).collect::<Vec<_>>());
        d.push(format!("t_end = {} (paper: {})", show(&r.t_end), show(&f.t_end)));
    }
    if r.points != f.points {
        d.push(format!("{} parameter points (full scale: {})", r.points, f.points));
    }
    if r.per_point != f.per_point {
        d.push(format!(
            "up to {} runs per point (full scale: {})",
            r.per_point, f.per_point
        ));
    }
    if d.is_empty() {
        "nothing: its reduced scale is its full one".into()
    } else {
        d.join("; ")
    }
}

/// Where the links of a page point: the review page sits beside the figures, the claims
/// document in `docs/`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Page {
    Review,
    Document,
}

impl Page {
    /// The link to a file of the figures' directory.
    fn figure(self, file: String) -> String {
        match self {
            Page::Review => file,
            Page::Document => format!("../figures/{file}"),
        }
    }
}

/// One claim's section: the paper's words, the verdict and rule of each experiment that
/// judges it with every part's numbers, the scale checks, and (in the claims document)
/// how the rule reads the words and where the figures depart from the captions.
fn claim_section(
    page: Page,
    files: &[(&'static str, Option<ClaimsFile>)],
    checks: &[(&'static str, Scale, Option<ClaimsFile>)],
    t: &ClaimText,
) -> String {
    let mut s = format!(
        "\n<a id=\"claim-{}\"></a>\n### Claim {} — {}: {}\n\n",
        t.id,
        t.id,
        t.title,
        badge(overall(files, t))
    );
    for q in t.words {
        s += &format!("> {}\n>\n> — {}\n\n", q.words, q.place);
    }
    if page == Page::Document {
        s += &format!("**How the rule reads the words.** {}\n\n", t.reading);
    }
    for name in t.judged_by {
        let file = files.iter().find(|(n, _)| n == name).and_then(|(_, f)| f.as_ref());
        let Some(f) = file else {
            s += &format!("**{name}**: not made yet (`cargo run --release -- figure {name}`).\n\n");
            continue;
        };
        let link = match page {
            Page::Review => format!("[{name}](#{name})"),
            Page::Document => format!("[{name}](../figures/README.md#{name})"),
        };
        for c in f.claims.iter().filter(|c| c.id == t.id) {
            s += &format!(
                "**{link}** at scale {}: {} — figure [{name}.svg]({}), data [{name}.csv]({}), claims \
                 [{name}.claims.json]({}).\n\nRule: {}\n\n| part | verdict | numbers |\n|---|---|---|\n",
                f.scale.name(),
                badge(c.verdict),
                page.figure(format!("{name}.svg")),
                page.figure(format!("{name}.csv")),
                page.figure(format!("{name}.claims.json")),
                c.rule
            );
            for p in &c.parts {
                s += &format!("| {} | {} | {} |\n", cell(&p.scope), badge(p.verdict), cell(&p.numbers));
            }
            s += "\n";
        }
    }
    s += &format!("**Scale checks.** {}", t.scale_checks);
    // The committed checks, part by part (from figures/checks/ and figures/checks/longer/).
    for name in t.judged_by {
        for (scale, check) in checks
            .iter()
            .filter(|(n, _, _)| n == name)
            .filter_map(|(_, scale, f)| f.as_ref().map(|f| (scale, f)))
        {
            let on = match scale {
                Scale::Longer => "runs twice as long",
                _ => "1024 cells",
            };
            for c in check.claims.iter().filter(|c| c.id == t.id) {
                let parts: Vec<String> = c
                    .parts
                    .iter()
                    .map(|p| format!("{} {}", cell(&p.scope), badge(p.verdict)))
                    .collect();
                s += &format!(
                    " Checked on {on} ([{name} at scale {}]({})): {}.",
                    scale.name(),
                    page.figure("checks/README.md".to_string()),
                    parts.join("; ")
                );
            }
        }
    }
    s += "\n\n";
    if page == Page::Document {
        let differs: Vec<String> = t
            .judged_by
            .iter()
            .filter_map(|name| find(name).ok())
            .map(|e| format!("{}: {}", e.name(), differs_from_paper(e)))
            .collect();
        s += &format!(
            "**Deviations from the paper.** Scale — {}. Captions — {}\n",
            differs.join("; "),
            t.deviations
        );
    }
    s
}

/// The table of the paper's numbers beside this project's, at the reduced scale and in
/// the paper's own runs at its scale.
fn numbers_table(page: Page, dir: &Path) -> Result<String> {
    let mut s = String::from(
        "| what | where in the paper | the paper | reduced scale | from | the paper's scale (paper-runs) |\n\
         |---|---|---|---|---|---|\n",
    );
    for n in paper_numbers(dir)? {
        s += &format!(
            "| {} | {} | {} | {} | [{}]({}) | {} |\n",
            cell(n.what),
            cell(n.place),
            cell(n.paper),
            cell(&n.ours),
            n.experiment,
            page.figure(format!("{}.csv", n.experiment)),
            cell(&n.full)
        );
    }
    let made = if dir.join("full").join("paper-runs.csv").exists() {
        format!("[its table]({})", page.figure("full/paper-runs.csv".into()))
    } else {
        format!(
            "not made yet: `cargo run --release -- figure paper-runs --scale full --local`, {}, checkpointed (it \
             resumes where it stopped)",
            plan_cost(&[find("paper-runs")?], Scale::Full)
        )
    };
    s += &format!(
        "\nThe paper's values are single runs of 1024 cells at t = 6×10⁵. The reduced scale's are 256 cells at \
         t = 3×10⁴, mean ± standard error over replicates unless said. The last column is the paper's own runs at \
         its scale, the same points and parameters (`paper-runs --scale full`; {made}), each run's value.\n"
    );
    Ok(s)
}

/// Everything a page needs: the registry's experiments with their committed claims files.
fn committed(dir: &Path) -> Result<Vec<(&'static str, &'static str, Option<ClaimsFile>)>> {
    registry()
        .into_iter()
        .map(|e| Ok((e.name(), e.caption(), read(dir, e.name())?)))
        .collect()
}

/// The committed checks of the registry's experiments, per check scale ([`CHECK_SCALES`]:
/// `dir/checks/` at `larger`, `dir/checks/longer/` at `longer`).
fn checked(dir: &Path) -> Result<Vec<(&'static str, Scale, Option<ClaimsFile>)>> {
    registry()
        .into_iter()
        .flat_map(|e| CHECK_SCALES.map(|(scale, sub)| (e, scale, sub)))
        .map(|(e, scale, sub)| Ok((e.name(), scale, read(&dir.join(sub), e.name())?)))
        .collect()
}

const VERDICTS: &str = "**PASS**: the claim's rule holds on the data, with every part. **FAIL**: the rule does \
     not hold on the data, with the numbers (a claim that fails at a scale is reported so, never tuned). Most parts \
     ask a 95 % interval to clear a threshold; for them FAIL covers both an interval on the other side of it (the \
     data show the opposite) and one that reaches across it (the data do not show the claim), and the numbers say \
     which. The rules that tell the two apart (claim 1's contiguity, claims 2 and 3, claim 6's \"similar to Fig. \
     1\", claim 7's onset, claim 14's arrests) give the second UNDECIDED. **UNDECIDED**: the data can neither show \
     nor refute it — too much spread, a grid too coarse, or a part only a longer or larger run can judge — with the \
     reason; never counted as a pass.";

const HORIZONS: &str = "The studies `fig1-scale` and `fig1-map` judge claims 1–3 again, beyond the paper: \
     fig1-scale on other setups (the reduced runs read at horizons from 10⁴ to 5×10⁴, and the paper's 1024 cells \
     at 3×10⁴), fig1-map on a finer grid. A verdict at a horizon shorter than the reduced t_end (10⁴, 2×10⁴) that \
     is not the reduced scale's says the tissue had not sorted far enough by then — the reason the reduced scale \
     runs to 3×10⁴ — and is not a verdict on the paper's claim; so fig1-scale's overall verdicts (its claim 3 \
     UNDECIDED and `settled` FAIL, both at 10⁴) are read part by part, in its section below.";

/// The review page for the figures in `dir`: the claims with the paper's words, the
/// paper's numbers, then every figure in the registry's order.
pub fn review_page(dir: &Path) -> Result<String> {
    let all = committed(dir)?;
    let checks = checked(dir)?;
    let files: Vec<(&'static str, Option<ClaimsFile>)> = all.iter().map(|(n, _, f)| (*n, f.clone())).collect();
    let texts = claim_texts();
    let tally = |v: Verdict| texts.iter().filter(|t| overall(&files, t) == v).count();
    let mut s = format!(
        "# The reproduction at a glance\n\n\
         Written by `cargo run --release -- report` from the claims files and tables in this directory (do not edit \
         by hand). It reproduces J. Rozman and J. M. Yeomans, *Cell Sorting in an Active Nematic Vertex Model* \
         (arXiv 2407.19591). Of the paper's 14 claims, at the reduced scale: **{} PASS, {} FAIL, {} UNDECIDED**. \
         Each claim below quotes the paper, gives the rule each figure applies and every part's verdict with its \
         numbers; [docs/CLAIMS.md](../docs/CLAIMS.md) adds how each rule reads the paper's words and where the \
         figures depart from its captions. `cargo run --release -- verify` proves the committed files come from the \
         current code (it re-judges every claim from its table and re-simulates a sample of the runs, bit for \
         bit). [checks/README.md](checks/README.md) sets every part's verdict beside its verdict on the paper's \
         1024-cell tissue (the check scale `larger`) and on runs twice as long (`longer`), where those checks are \
         made.\n\n{VERDICTS}\n\n{HORIZONS}\n\n## The claims\n\n| claim | verdict | judged in |\n|---|---|---|\n",
        tally(Verdict::Pass),
        tally(Verdict::Fail),
        tally(Verdict::Undecided)
    );
    for t in &texts {
        let judged: Vec<String> = t.judged_by.iter().map(|n| format!("[{n}](#{n})")).collect();
        s += &format!(
            "| [{} — {}](#claim-{}) | {} | {} |\n",
            t.id,
            cell(t.title),
            t.id,
            badge(overall(&files, t)),
            judged.join(", ")
        );
    }
    for t in &texts {
        s += &claim_section(Page::Review, &files, &checks, t);
    }
    s += &format!("\n## The paper's numbers\n\n{}", numbers_table(Page::Review, dir)?);
    s += "\n## The figures\n\nAt the smoke scale a verdict judges nothing (plumbing only).\n";
    for (name, caption, file) in &all {
        s += &format!("\n<a id=\"{name}\"></a>\n### {name}\n\n{}\n\n", cell(caption));
        let Some(f) = file else {
            s += &format!("Not made yet: `cargo run --release -- figure {name}`.\n");
            continue;
        };
        let command = match (f.scale.name(), f.seeds) {
            ("reduced", None) => format!("cargo run --release -- figure {name}"),
            (scale, None) => format!("cargo run --release -- figure {name} --scale {scale}"),
            (scale, Some(k)) => format!("cargo run --release -- figure {name} --scale {scale} --seeds {k}"),
        };
        s += &format!(
            "![{name}]({name}.svg)\n\n`{command}` — scale {}: {}. {} runs; data [{name}.csv]({name}.csv), claims \
             [{name}.claims.json]({name}.claims.json).\n\nDiffers from the paper in: {}.\n",
            f.scale.name(),
            f.scale_note,
            f.runs.len(),
            differs_from_paper(find(name)?)
        );
        if dir.join(format!("{name}.gif")).exists() {
            s += &format!("\n![{name}, animated]({name}.gif)\n");
        }
        let studies = super::paper::STUDIES.contains(name);
        for c in &f.claims {
            if studies {
                // A study's claims have no section of their own: their parts are here.
                s += &format!(
                    "\n**Claim {}** {}: {}\n\nRule: {}\n\n| part | verdict | numbers |\n|---|---|---|\n",
                    c.id,
                    badge(c.verdict),
                    c.statement,
                    c.rule
                );
                for p in &c.parts {
                    s += &format!("| {} | {} | {} |\n", cell(&p.scope), badge(p.verdict), cell(&p.numbers));
                }
            } else {
                s += &format!(
                    "\nJudges [claim {}](#claim-{}): {} — {}\n",
                    c.id,
                    c.id,
                    badge(c.verdict),
                    c.statement
                );
            }
        }
    }
    Ok(s)
}

/// `docs/CLAIMS.md`: every claim with the paper's words, how the rule reads them, the
/// verdicts with their numbers, the scale checks and the deviations from the captions,
/// then the paper's numbers — from the committed files in `dir` and the claim texts.
pub fn claims_document(dir: &Path) -> Result<String> {
    let files: Vec<(&'static str, Option<ClaimsFile>)> = committed(dir)?.into_iter().map(|(n, _, f)| (n, f)).collect();
    let checks = checked(dir)?;
    let texts = claim_texts();
    let mut s = String::from(
        "# The paper's claims, and how cellsort judges them\n\n\
         Written by `cargo run --release -- report` (do not edit by hand) from the committed claims files in \
         `figures/` and from each claim's text, which lives beside the code that applies its rule \
         (`src/experiments/`, the `CLAIM_TEXT_*` statics). The paper: J. Rozman and J. M. Yeomans, *Cell Sorting in \
         an Active Nematic Vertex Model*, arXiv 2407.19591; quotes are its sentences with its LaTeX symbols written \
         out. The review page, with every figure: [figures/README.md](../figures/README.md).\n\n",
    );
    s += &format!("{VERDICTS}\n\n{HORIZONS}\n\n## Contents\n\n");
    for t in &texts {
        s += &format!(
            "- [Claim {} — {}](#claim-{}): {}\n",
            t.id,
            t.title,
            t.id,
            badge(overall(&files, t))
        );
    }
    s += "- [The paper's numbers](#the-papers-numbers)\n\n## The claims\n";
    for t in &texts {
        s += &claim_section(Page::Document, &files, &checks, t);
    }
    s += &format!("\n## The paper's numbers\n\n{}", numbers_table(Page::Document, dir)?);
    Ok(s)
}

/// The markers between which `report` writes the README's table of experiments.
pub const README_TABLE: [&str; 2] = ["<!-- experiments:begin -->", "<!-- experiments:end -->"];

/// The README's table of experiments: each one's claims and its runs and estimated
/// CPU-hours at the reduced scale, its larger and longer checks and the full scale, then all of them
/// (their shared runs once). From the registry and the claim texts, and for a check made, the
/// CPU-hours its runs took as its committed claims file in `figures` records them.
pub fn experiments_table(figures: &Path) -> Result<String> {
    let mut s = String::from(
        "| experiment | what | claims | reduced | larger check | longer check | full (the paper's) |\n|---|---|---|---|---|---|---|\n",
    );
    for e in registry() {
        let claims: Vec<&str> = claim_texts()
            .iter()
            .filter(|t| t.judged_by.contains(&e.name()))
            .map(|t| t.id)
            .collect();
        let recorded = |scale: Scale| -> Result<String> {
            let dir = figures.join(scale.check_dir().expect("a check scale"));
            Ok(match read(&dir, e.name())? {
                // A scan's file lists all its stages' runs, the estimate its first stage's.
                Some(ClaimsFile {
                    cpu_hours: Some(h),
                    runs,
                    ..
                }) if e.scans() => format!("; {h:.2} recorded ({} runs)", runs.len()),
                Some(ClaimsFile { cpu_hours: Some(h), .. }) => format!("; {h:.2} recorded"),
                _ => String::new(),
            })
        };
        let check = |scale: Scale| -> Result<String> {
            Ok(match e.check_at(scale) {
                Some(Check::Made) => plan_cost(&[e], scale) + &recorded(scale)?,
                Some(Check::Declared) => format!(
                    "not made yet ({})",
                    super::run_cost(&super::configs(&e.runs(scale, None)))
                ),
                Some(Check::None(_)) | None => "—".into(),
            })
        };
        let (larger, longer) = (check(Scale::Larger)?, check(Scale::Longer)?);
        // The caption up to its first clause.
        let caption = e.caption();
        let mut what = &caption[..[": ", "; "]
            .iter()
            .filter_map(|c| caption.find(c))
            .min()
            .unwrap_or(caption.len())];
        if what.matches('(').count() > what.matches(')').count() {
            what = &what[..what.rfind('(').unwrap_or(what.len())];
        }
        let what = what.trim();
        s += &format!(
            "| [{0}](figures/README.md#{0}) | {1} | {2} | {3} | {larger} | {longer} | {4} |\n",
            e.name(),
            cell(what),
            if claims.is_empty() {
                "—".into()
            } else {
                claims.join(", ")
            },
            plan_cost(&[e], Scale::Reduced),
            plan_cost(&[e], Scale::Full),
        );
    }
    s += &format!(
        "| all | every experiment, shared runs once | 1–14 | {} | {} | {} | {} |\n",
        plan_cost(&registry(), Scale::Reduced),
        plan_cost(&registry(), Scale::Larger),
        plan_cost(&registry(), Scale::Longer),
        plan_cost(&registry(), Scale::Full)
    );
    Ok(s)
}

/// `readme` with its table of experiments (between [`README_TABLE`]'s markers) the
/// current one, the checks' recorded CPU-hours read from `figures`; None if it has no
/// markers.
pub fn with_experiments_table(readme: &str, figures: &Path) -> Result<Option<String>> {
    let [begin, end] = README_TABLE;
    let Some(start) = readme.find(begin).map(|i| i + begin.len()) else {
        return Ok(None);
    };
    let Some(stop) = readme[start..].find(end).map(|i| start + i) else {
        return Ok(None);
    };
    Ok(Some(format!(
        "{}\n{}{}",
        &readme[..start],
        experiments_table(figures)?,
        &readme[stop..]
    )))
}

/// The check scales, each with the directory (under `figures/`) its files are in
/// ([`Scale::check_dir`]).
const CHECK_SCALES: [(Scale, &str); 2] = [check_scale(Scale::Larger), check_scale(Scale::Longer)];

const fn check_scale(scale: Scale) -> (Scale, &'static str) {
    match scale.check_dir() {
        Some(dir) => (scale, dir),
        None => panic!("not a check scale"),
    }
}

/// The checks page, `figures/checks/README.md`: every claim part judged at the reduced
/// scale (`dir`) and at its checks `larger` (`dir/checks`) and `longer`
/// (`dir/checks/longer`), side by side and marked where the verdicts differ; the checks
/// made, with their runs and CPU-hours; and the checks not made, with why.
pub fn checks_page(dir: &Path) -> Result<String> {
    // Per experiment with a check made: its reduced file and, per check scale, its file.
    let mut made: Vec<(ClaimsFile, Vec<Option<ClaimsFile>>)> = Vec::new();
    let mut not_made: Vec<(&str, Scale, String)> = Vec::new();
    for e in registry() {
        let mut checks = Vec::new();
        for (scale, sub) in CHECK_SCALES {
            if e.plan(scale, None).is_empty() {
                not_made.push((e.name(), scale, e.note(scale)));
                checks.push(None);
                continue;
            }
            let file = read(&dir.join(sub), e.name())?;
            if file.is_none() {
                not_made.push((
                    e.name(),
                    scale,
                    format!(
                        "declared, not made yet: `cargo run --release -- figure {} --scale {}`",
                        e.name(),
                        scale.name()
                    ),
                ));
            }
            checks.push(file);
        }
        match read(dir, e.name())? {
            Some(reduced) if checks.iter().any(Option::is_some) => made.push((reduced, checks)),
            _ => {}
        }
    }
    let mut s = String::from(
        "# Checks of the reduced scale\n\n\
         Written by `cargo run --release -- report` from the claims files here and in `..` (do not edit by hand).\n\n\
         Every claim is judged at the reduced scale (most figures: 256 cells to t = 3×10⁴; the paper: 1024 cells to \
         6×10⁵). A check judges the same claim parts by the same rules on runs the reduced scale does not have. \
         **larger**: the paper's 32 × 32 tissue (1024 cells) at the reduced t_end, with replicates of seeds of their \
         own (replicates 100, 101, … of each point, so no run shares a tissue with the reduced scale's), 3 per point \
         unless the experiment needs as many as its reduced scale has. **longer**, where time matters: the reduced \
         tissue to twice the reduced t_end (sampled half as often), as many replicates as the reduced scale, of \
         seeds of their own (replicates 200, 201, …; files in [longer/](longer/)). A part whose verdict differs \
         between the scales is a finding, reported with its numbers.\n\n\
         Make a check with `cargo run --release -- figure NAME --scale larger` (or `--scale longer`; it writes \
         here); `cargo run --release -- verify NAME --scale larger` proves it comes from the current code (its \
         plan, its rows' runs and its claims from its table; then it re-simulates its spot-check runs, minutes each \
         at 1024 cells; with `--prefixes`, as CI does, only to the state each records after a fiftieth of its \
         steps, seconds each). The scale study [fig1-scale](../README.md#fig1-scale) is claims 1–3's check on \
         larger and longer runs.\n\n\
         ## Verdicts side by side\n\n\
         | claim | figure | part | reduced | larger | longer | |\n|---|---|---|---|---|---|---|\n",
    );
    for (reduced, checks) in &made {
        for c in &reduced.claims {
            for p in &c.parts {
                let mut cells = Vec::new();
                let (mut judged, mut differs) = (false, false);
                for check in checks {
                    let q = check
                        .as_ref()
                        .and_then(|f| f.claims.iter().find(|l| l.id == c.id))
                        .and_then(|l| l.parts.iter().find(|q| q.scope == p.scope));
                    cells.push(match (check, q) {
                        (None, _) => "—".to_string(),
                        (Some(_), None) => "— (not judged)".to_string(),
                        (Some(_), Some(q)) => {
                            judged = true;
                            differs |= q.verdict != p.verdict;
                            format!("{}: {}", badge(q.verdict), cell(&q.numbers))
                        }
                    });
                }
                let same = match (judged, differs) {
                    (false, _) => "",
                    (true, false) => "same",
                    (true, true) => "**differs**",
                };
                s += &format!(
                    "| {} | {} | {} | {}: {} | {} | {same} |\n",
                    c.id,
                    reduced.experiment,
                    cell(&p.scope),
                    badge(p.verdict),
                    cell(&p.numbers),
                    cells.join(" | ")
                );
            }
        }
    }
    s += "\n## Does the check keep the reduced scale's order?\n\n\
          Over the points both scales have (each with at least two replicates), every pair the reduced scale orders \
          significantly (the 95 % Welch interval of the difference excluding 0) is *reversed* at the check if \
          significantly ordered the other way there, *not resolved* if not significantly ordered; with Kendall's τ \
          of the two scales' point means.\n\n\
          | figure | check | compared | points in both | pairs ordered at reduced | reversed at the check | not resolved at the check | Kendall τ |\n\
          |---|---|---|---|---|---|---|---|\n";
    for (reduced, checks) in &made {
        let name = reduced.experiment.as_str();
        let e = find(name)?;
        let compared = |d: &Path| -> Result<Option<super::Compared>> {
            let path = d.join(format!("{name}.csv"));
            e.compared_table(&Table::read(&path)?, &path)
        };
        let at_reduced = compared(dir)?;
        for ((scale, sub), _) in CHECK_SCALES.iter().zip(checks).filter(|(_, c)| c.is_some()) {
            let check = scale.name();
            match (&at_reduced, compared(&dir.join(sub))?) {
                (Some(a), Some(b)) => {
                    let r = ranking(&a.points, &b.points);
                    let reversed = if r.reversed_pairs.is_empty() {
                        "0".to_string()
                    } else {
                        let pairs: Vec<String> = r.reversed_pairs.iter().map(|(h, l)| format!("{h} > {l}")).collect();
                        format!("{} (reduced: {})", r.reversed, pairs.join("; "))
                    };
                    s += &format!(
                        "| {name} | {check} | {} | {} | {} | {reversed} | {} | {:.2} |\n",
                        cell(a.what),
                        r.common,
                        r.ordered,
                        r.unresolved,
                        r.tau
                    );
                }
                _ => s += &format!("| {name} | {check} | — (one point, or nothing to order) | | | | | |\n"),
            }
        }
    }
    s += "\n## The checks made\n\n| figure | check | setup | runs | CPU-hours |\n|---|---|---|---|---|\n";
    for (_, checks) in &made {
        for ((scale, sub), file) in CHECK_SCALES.iter().zip(checks) {
            let Some(f) = file else { continue };
            // The page is in figures/checks/: a link relative to it.
            let svg = Path::new(sub)
                .strip_prefix("checks")
                .expect("every check's files are under figures/checks/")
                .join(format!("{}.svg", f.experiment));
            s += &format!(
                "| [{}]({}) | {} | {} | {} | {} |\n",
                f.experiment,
                svg.display(),
                scale.name(),
                cell(&f.scale_note),
                f.runs.len(),
                f.cpu_hours.map_or("?".into(), |h| format!("{h:.2}")),
            );
        }
    }
    s += "\nCPU-hours: the runs' recorded wall times, each run on one core of the machine that made it (runs \
          shared between figures are counted in each).\n\n## Not checked here\n\n| figure | check | why |\n|---|---|---|\n";
    for (name, scale, why) in &not_made {
        s += &format!("| {name} | {} | {} |\n", scale.name(), cell(why));
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The README's table of experiments is the current code's (`cellsort report` writes it).
    #[test]
    fn the_readmes_table_of_experiments_is_up_to_date() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
        let readme = std::fs::read_to_string(path).unwrap();
        let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
        let now = with_experiments_table(&readme, &figures)
            .unwrap()
            .expect("README.md has the table's markers");
        assert!(
            now == readme,
            "README.md's table of experiments is out of date: run `cargo run --release -- report`"
        );
        for e in registry() {
            assert!(
                readme.contains(&format!("| [{0}](figures/README.md#{0}) |", e.name())),
                "{}",
                e.name()
            );
        }
        assert_eq!(with_experiments_table("no markers", &figures).unwrap(), None);
    }

    /// The committed review page, claims document and checks page are what `cellsort report`
    /// writes from the committed claims files and the current code: no number on them is
    /// copied by hand, and none is left behind when a figure or a claim's text changes.
    #[test]
    fn the_committed_pages_are_what_report_writes() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let figures = root.join("figures");
        let pages = [
            ("figures/README.md", review_page(&figures).unwrap()),
            ("docs/CLAIMS.md", claims_document(&figures).unwrap()),
            ("figures/checks/README.md", checks_page(&figures).unwrap()),
        ];
        for (path, now) in pages {
            let committed = std::fs::read_to_string(root.join(path)).unwrap();
            assert!(
                now == committed,
                "{path} is out of date: run `cargo run --release -- report`"
            );
        }
    }

    #[test]
    fn table_cells_escape_pipes() {
        assert_eq!(cell("SI rises with |ζc|\nagain"), "SI rises with \\|ζc\\| again");
    }

    #[test]
    fn a_missing_figure_is_named_with_its_command_and_a_bad_file_is_an_error() {
        let dir = std::env::temp_dir().join(format!("cellsort-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let page = review_page(&dir).unwrap();
        assert!(page.contains("### fig1d\n"));
        assert!(page.contains("Not made yet: `cargo run --release -- figure fig1d`"));
        // With no figure made, no claim has a verdict, and none is counted as passing.
        assert!(page.contains("**0 PASS, 0 FAIL, 14 UNDECIDED**"), "{page}");
        let doc = claims_document(&dir).unwrap();
        for k in 1..=14 {
            assert!(doc.contains(&format!("<a id=\"claim-{k}\"></a>")), "claim {k}");
        }
        assert!(
            doc.contains("not made yet"),
            "the paper's numbers say which tables are missing"
        );
        std::fs::write(dir.join("fig1d.claims.json"), "{").unwrap();
        let e = review_page(&dir).unwrap_err().to_string();
        assert!(
            e.contains("fig1d.claims.json") && e.contains("not a claims file"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
