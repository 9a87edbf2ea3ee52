//! The figure harness end to end: every experiment at smoke scale (files, cache reuse,
//! the committed-figure check and what it catches), a corrupted cache entry, and the
//! committed reduced-scale figures: their claims judged from their tables (snapshot in
//! `expected/claims-reduced.snap`) and a sample of their runs re-simulated bit for bit.

use cellsort::{
    find_experiment, make_figures, registry, verdict_lines, verify_committed, FigureOptions, Resimulate, Scale, Tabled,
};
use std::path::Path;

/// A scratch directory of its own, removed when dropped.
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("cellsort-figures-{name}-"))
        .tempdir()
        .unwrap()
}

fn options(scale: Scale, dir: &Path) -> FigureOptions {
    FigureOptions {
        scale,
        seeds: None,
        jobs: 2,
        out: dir.join("figures"),
        cache: dir.join("cache"),
        progress: false,
        checkpoint_every: None,
        local: false,
    }
}

/// The error `verify_committed` gives for one experiment's files in `dir` at smoke scale.
fn verify_error(exp: &dyn Tabled, dir: &Path) -> String {
    match verify_committed(&[exp], Scale::Smoke, None, dir, 2, false, Resimulate::SpotChecks) {
        Ok(_) => panic!("{}: verify accepted tampered files", exp.name()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_experiment_runs_at_smoke_scale_and_its_files_verify() {
    let scratch_dir = scratch("smoke");
    let dir = scratch_dir.path();
    let opts = options(Scale::Smoke, dir);
    let all = registry();
    let files = make_figures(&all, &opts).unwrap();
    assert_eq!(files.len(), all.len());
    for e in &all {
        for ext in ["svg", "csv", "claims.json"] {
            let path = opts.out.join(format!("{}.{ext}", e.name()));
            let meta = std::fs::metadata(&path).unwrap_or_else(|_| panic!("{} missing", path.display()));
            assert!(meta.len() > 0, "{} is empty", path.display());
        }
        let svg = std::fs::read_to_string(opts.out.join(format!("{}.svg", e.name()))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"));
        let csv = std::fs::read_to_string(opts.out.join(format!("{}.csv", e.name()))).unwrap();
        assert!(
            csv.starts_with("run,"),
            "{}: the table's first column is the run",
            e.name()
        );
    }
    // A second pass is served from the cache: no run directory changes.
    let runs_dir = opts.cache.join("runs");
    let count = || std::fs::read_dir(&runs_dir).unwrap().count();
    let before = count();
    let again = make_figures(&all, &opts).unwrap();
    assert_eq!(before, count());
    assert_eq!(
        files.iter().map(|f| &f.runs).collect::<Vec<_>>(),
        again.iter().map(|f| &f.runs).collect::<Vec<_>>()
    );
    // The files verify: same runs, same claims, spot checks re-simulated bit for bit.
    let (verified, rerun) =
        verify_committed(&all, Scale::Smoke, None, &opts.out, 2, false, Resimulate::SpotChecks).unwrap();
    assert_eq!(verdict_lines(&verified), verdict_lines(&files));
    assert!(rerun >= 3, "{rerun} runs re-simulated");
    // And to their prefixes, which every claims file records.
    let (_, rerun) = verify_committed(&all, Scale::Smoke, None, &opts.out, 2, false, Resimulate::Prefixes).unwrap();
    assert!(rerun >= 3, "{rerun} runs re-simulated to their prefixes");
}

#[test]
fn verify_catches_tables_claims_and_runs_that_are_not_the_codes() {
    let scratch_dir = scratch("tamper");
    let dir = scratch_dir.path();
    let opts = options(Scale::Smoke, dir);
    let fig = cellsort::find_experiment("fig1d").unwrap();
    make_figures(&[fig], &opts).unwrap();
    let csv = opts.out.join("fig1d.csv");
    let claims = opts.out.join("fig1d.claims.json");
    let (csv_text, claims_text) = (
        std::fs::read_to_string(&csv).unwrap(),
        std::fs::read_to_string(&claims).unwrap(),
    );
    let restore = || {
        std::fs::write(&csv, &csv_text).unwrap();
        std::fs::write(&claims, &claims_text).unwrap();
    };
    let edit_cell = |text: &str, run: usize, column: &str, value: &str| -> String {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let k = lines[0].split(',').position(|c| c == column).unwrap();
        let row = lines.iter().position(|l| l.starts_with(&format!("{run},"))).unwrap();
        let mut fields: Vec<String> = lines[row].split(',').map(String::from).collect();
        fields[k] = value.into();
        lines[row] = fields.join(",");
        lines.join("\n") + "\n"
    };
    // A value the claims do not read, in the spot-checked run's row (the fig1a/b run,
    // replicate 0 of (0.1, −0.4): run 9 of the smoke grid): only re-simulating it shows.
    std::fs::write(&csv, edit_cell(&csv_text, 9, "si_end_within_std", "0.5")).unwrap();
    let e = verify_error(fig, &opts.out);
    assert!(e.contains("re-simulated gives other rows"), "{e}");
    restore();
    // A row naming another seed or final state than its run's: shows without simulating.
    std::fs::write(&csv, edit_cell(&csv_text, 2, "seed", "12345")).unwrap();
    assert!(verify_error(fig, &opts.out).contains("`seed` is not that of run 2"));
    restore();
    // A row naming another replicate than the one its run is planned as (run 2 is
    // replicate 2 of the first point; the smoke grid has 3 per point).
    std::fs::write(&csv, edit_cell(&csv_text, 2, "replicate", "0")).unwrap();
    assert!(verify_error(fig, &opts.out).contains("`replicate` is not that of run 2"));
    restore();
    // A final state edited in the claims file: the run's rows disagree with it.
    let sha = {
        let j: serde_json::Value = serde_json::from_str(&claims_text).unwrap();
        j["runs"][3]["final_state_sha256"].as_str().unwrap().to_string()
    };
    std::fs::write(&claims, claims_text.replacen(&sha, &"0".repeat(64), 1)).unwrap();
    assert!(verify_error(fig, &opts.out).contains("`final_state_sha256` is not that of run 3"));
    restore();
    // A prefix edited in the claims file: its run re-simulated to it reaches another
    // state; a prefix removed: verify says how to add it.
    let prefix = {
        let j: serde_json::Value = serde_json::from_str(&claims_text).unwrap();
        j["runs"][9]["prefix"]["state_sha256"].as_str().unwrap().to_string()
    };
    std::fs::write(&claims, claims_text.replacen(&prefix, &"0".repeat(64), 1)).unwrap();
    let e = verify_committed(&[fig], Scale::Smoke, None, &opts.out, 2, false, Resimulate::Prefixes).unwrap_err();
    assert!(e.to_string().contains("run 9 re-simulated for"), "{e}");
    let without: serde_json::Value = {
        let mut j: serde_json::Value = serde_json::from_str(&claims_text).unwrap();
        j["runs"][4].as_object_mut().unwrap().remove("prefix");
        j
    };
    std::fs::write(&claims, serde_json::to_string_pretty(&without).unwrap()).unwrap();
    assert!(verify_error(fig, &opts.out).contains("run 4 records no prefix"));
    restore();
    // Rows out of run order.
    let mut lines: Vec<&str> = csv_text.lines().collect();
    lines.swap(1, 2);
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    assert!(verify_error(fig, &opts.out).contains("out of order"));
    restore();
    // A verdict edited by hand (to one it is not).
    let edited = {
        let mut j: serde_json::Value = serde_json::from_str(&claims_text).unwrap();
        let verdict = &mut j["claims"][0]["verdict"];
        *verdict = if verdict == "PASS" { "FAIL" } else { "PASS" }.into();
        serde_json::to_string_pretty(&j).unwrap()
    };
    std::fs::write(&claims, edited).unwrap();
    assert!(verify_error(fig, &opts.out).contains("not what its table gives"));
    restore();
    // A run missing from the table.
    let without_last: Vec<&str> = csv_text.lines().filter(|l| !l.starts_with("11,")).collect();
    std::fs::write(&csv, without_last.join("\n") + "\n").unwrap();
    assert!(verify_error(fig, &opts.out).contains("holds rows of 11 runs"));
    restore();
    // Files made with another replicate count than the experiment's: refused as the
    // record, verified as what `--seeds 4` makes (and refused as another count's).
    let more = FigureOptions {
        seeds: Some(4),
        ..options(Scale::Smoke, dir)
    };
    let made = make_figures(&[fig], &more).unwrap();
    assert!(verify_error(fig, &opts.out)
        .contains("read it as it was made with `cellsort verify fig1d --scale smoke --seeds 4`"));
    let (four, _) = verify_committed(&[fig], Scale::Smoke, Some(4), &opts.out, 2, false, Resimulate::Prefixes).unwrap();
    assert_eq!((four[0].runs.len(), verdict_lines(&four)), (16, verdict_lines(&made)));
    let e = verify_committed(&[fig], Scale::Smoke, Some(5), &opts.out, 2, false, Resimulate::Prefixes).unwrap_err();
    assert!(
        e.to_string()
            .contains("with --seeds 4, not at scale smoke with --seeds 5"),
        "{e}"
    );
    restore();
    verify_committed(&[fig], Scale::Smoke, None, &opts.out, 2, false, Resimulate::SpotChecks).unwrap();
    let e = verify_committed(&[fig], Scale::Smoke, Some(4), &opts.out, 2, false, Resimulate::Prefixes).unwrap_err();
    assert!(
        e.to_string()
            .contains("with its default replicates, not at scale smoke with --seeds 4"),
        "{e}"
    );
}

#[test]
fn a_corrupted_cache_entry_is_rerun_not_used() {
    let scratch_dir = scratch("corrupt");
    let dir = scratch_dir.path();
    let opts = options(Scale::Smoke, dir);
    let fig = cellsort::find_experiment("fig1c").unwrap();
    let first = make_figures(&[fig], &opts).unwrap();
    let key = &first[0].runs[0].key;
    let ts = opts.cache.join("runs").join(key).join("timeseries.csv");
    let mut text = std::fs::read_to_string(&ts).unwrap();
    text = text.replacen("0.", "9.", 1);
    std::fs::write(&ts, text).unwrap();
    let second = make_figures(&[fig], &opts).unwrap();
    assert_eq!(first[0].claims, second[0].claims, "re-run reproduces the original");
    assert!(
        opts.cache.join("invalid").read_dir().unwrap().count() == 1,
        "the bad entry is kept aside"
    );
}

/// A spot check above this many cell-steps is re-simulated to its prefix only in CI:
/// fig3a's 1024-cell runs to t = 5×10⁴ (5×10⁹, about 5 CPU-minutes each, a quarter of
/// the test's simulating); every other reduced spot check (at most 1.3×10⁹) whole.
const WHOLE_SPOT_CHECKS_UP_TO: f64 = 2e9;

/// The committed reduced-scale figures are the claims' record: judged here from their
/// tables, and proved to come from this code by re-simulating each experiment's
/// spot-check runs, whole but for the costliest (see ARCHITECTURE.md, "Claims in CI").
#[test]
fn committed_reduced_figures_verify_and_their_verdicts_are_the_snapshot() {
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    let cost = |e: &&dyn Tabled| -> f64 {
        let plan = e.plan(Scale::Reduced, None);
        e.spot_checks(Scale::Reduced, &plan)
            .into_iter()
            .map(|i| plan[i].config.cell_steps())
            .fold(0.0, f64::max)
    };
    let (whole, costly): (Vec<&dyn Tabled>, Vec<&dyn Tabled>) =
        registry().into_iter().partition(|e| cost(e) <= WHOLE_SPOT_CHECKS_UP_TO);
    assert!(
        !costly.is_empty() && whole.len() > 20,
        "{} whole, {} costly",
        whole.len(),
        costly.len()
    );
    let verify = |experiments: &[&dyn Tabled], how| {
        verify_committed(experiments, Scale::Reduced, None, &figures, 2, false, how).unwrap_or_else(|e| panic!("{e}"))
    };
    let (mut files, rerun) = verify(&whole, Resimulate::SpotChecks);
    assert!(rerun >= 4, "{rerun} runs re-simulated");
    files.extend(verify(&costly, Resimulate::Prefixes).0);
    // In the registry's order, as the snapshot lists them.
    let order: Vec<&str> = registry().iter().map(|e| e.name()).collect();
    files.sort_by_key(|f| order.iter().position(|n| *n == f.experiment));
    let report = verdict_lines(&files).join("\n");
    insta::with_settings!({ snapshot_path => "../expected", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("claims-reduced", report);
    });
}

/// The committed checks (`figures/checks/`, the check scale `larger`: 1024-cell runs;
/// `figures/checks/longer/`, the check scale `longer`) are judged here from their
/// tables, their plans and rows proved to be the current code's, and their spot checks
/// re-simulated to their recorded prefixes (a whole spot check at 1024 cells takes
/// minutes: `cellsort verify --scale larger` runs them); their verdicts are the
/// snapshots.
#[test]
fn committed_checks_verify_to_their_prefixes_and_their_verdicts_are_the_snapshot() {
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    for (scale, at_least) in [(Scale::Larger, 5), (Scale::Longer, 3)] {
        let dir = scale.check_dir().expect("a check scale");
        let made: Vec<&dyn Tabled> = registry()
            .into_iter()
            .filter(|e| !e.plan(scale, None).is_empty())
            .collect();
        assert!(made.len() >= at_least, "{} checks made at {scale:?}", made.len());
        let (files, rerun) = verify_committed(&made, scale, None, &figures.join(dir), 2, false, Resimulate::Prefixes)
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            rerun >= at_least,
            "{rerun} runs re-simulated to their prefixes at {scale:?}"
        );
        let report = verdict_lines(&files).join("\n");
        insta::with_settings!({ snapshot_path => "../expected", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!(format!("claims-{}", scale.name()), report);
        });
    }
}

/// Figures made with `--seeds K` and committed beside the record (`figures/SCALE-seeds-K/`:
/// s7's larger check, s9's longer check and s9 itself, each with 8 replicates) are proved
/// as the record is: plan, rows and claims the current code's at K replicates, their spot
/// checks re-simulated to their prefixes.
#[test]
fn committed_figures_of_other_replicate_counts_verify_to_their_prefixes() {
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    let mut verified = Vec::new();
    for entry in std::fs::read_dir(&figures).unwrap() {
        let dir = entry.unwrap().path();
        let name = dir.file_name().unwrap().to_string_lossy().to_string();
        let Some((scale, k)) = name.split_once("-seeds-") else {
            continue;
        };
        let scale = *Scale::ALL.iter().find(|s| s.name() == scale).expect("a scale's name");
        let k: usize = k.parse().expect("a number of seeds");
        for file in std::fs::read_dir(&dir).unwrap() {
            let file = file.unwrap().file_name().to_string_lossy().to_string();
            let Some(experiment) = file.strip_suffix(".claims.json") else {
                continue;
            };
            let exp = find_experiment(experiment).unwrap();
            verify_committed(&[exp], scale, Some(k), &dir, 2, false, Resimulate::Prefixes)
                .unwrap_or_else(|e| panic!("{e}"));
            verified.push(format!("{name}/{experiment}"));
        }
    }
    for made in ["larger-seeds-8/s7", "longer-seeds-8/s9", "reduced-seeds-8/s9"] {
        assert!(
            verified.contains(&made.to_string()),
            "{made} not verified: {verified:?}"
        );
    }
}

/// The paper's own runs at the paper's scale (`figures/full/`, made by `figure paper-runs
/// --scale full --local`): their plan and rows are the current code's, and the Fig. 1(b)
/// run is re-simulated to its recorded prefix (a fiftieth of the run, about 1.2×10⁹
/// cell-steps; the whole run, `cellsort verify paper-runs --scale full`, takes most of an
/// hour on one core).
#[test]
fn the_committed_paper_runs_verify_to_their_prefix() {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures/full");
    let paper_runs = find_experiment("paper-runs").unwrap();
    let (files, rerun) = verify_committed(&[paper_runs], Scale::Full, None, &full, 2, false, Resimulate::Prefixes)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((files.len(), rerun), (1, 1));
}

/// Movie S1 is fig1a/b's run with snapshots: its committed run must end in fig1b's
/// committed final state, and its last frame must be that state.
#[test]
fn the_committed_movie_is_the_fig1b_run() {
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    let final_sha = |name: &str| -> String {
        let text = std::fs::read_to_string(figures.join(format!("{name}.claims.json"))).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["runs"][0]["final_state_sha256"].as_str().unwrap().to_string()
    };
    let fig1b = final_sha("fig1b");
    assert_eq!(final_sha("movie-s1"), fig1b);
    let csv = std::fs::read_to_string(figures.join("movie-s1.csv")).unwrap();
    let last = csv.lines().last().unwrap();
    assert!(
        last.ends_with(&format!(",{fig1b}")),
        "the last frame {last} is not fig1b's state"
    );
    assert!(csv.lines().count() > 100, "about 120 frames");
}

/// Every committed plot drawn from its table alone (reduced and checks) is what the
/// current code draws from the committed table, byte for byte: a change to a plot's
/// layout fails here until `cellsort rejudge all` (and `--scale larger`) draws
/// the record again. (Plots that read runs are redrawn with their runs, not here.)
#[test]
fn committed_plots_of_the_table_alone_are_what_the_code_draws() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    let scratch_dir = scratch("redrawn");
    let mut drawn = 0;
    for (scale, dir) in [(Scale::Reduced, root.clone()), (Scale::Larger, root.join("checks"))] {
        for e in registry() {
            let plan = e.plan(scale, None);
            if plan.is_empty() || !e.drawn(&plan).is_empty() {
                continue;
            }
            let name = e.name();
            let table = cellsort::Table::read(&dir.join(format!("{name}.csv"))).unwrap();
            let out = scratch_dir.path().join(scale.name());
            std::fs::create_dir_all(&out).unwrap();
            e.plot_table(&[], &table, &out).unwrap();
            let svg = format!("{name}.svg");
            assert!(
                std::fs::read(out.join(&svg)).unwrap() == std::fs::read(dir.join(&svg)).unwrap(),
                "{}: the committed plot is not what the code draws from its table (draw it again with `cellsort rejudge {name} --scale {}`)",
                dir.join(&svg).display(),
                scale.name()
            );
            drawn += 1;
        }
    }
    assert!(drawn >= 12, "{drawn} plots of the table alone");
}
