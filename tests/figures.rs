//! The figure harness end to end: every experiment at smoke scale (files, cache reuse,
//! the committed-figure check and what it catches), a corrupted cache entry, and the
//! committed reduced-scale figures: their claims judged from their tables (snapshot in
//! `expected/claims-reduced.snap`) and a sample of their runs re-simulated bit for bit.

use cellsort::{make_figures, registry, verdict_lines, verify_committed, Experiment, FigureOptions, Scale};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cellsort-figures-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn options(scale: Scale, dir: &Path) -> FigureOptions {
    FigureOptions {
        scale,
        seeds: None,
        jobs: 2,
        out: dir.join("figures"),
        cache: dir.join("cache"),
        progress: false,
    }
}

/// The error `verify_committed` gives for one experiment's files in `dir` at smoke scale.
fn verify_error(exp: &dyn Experiment, dir: &Path) -> String {
    match verify_committed(&[exp], Scale::Smoke, dir, 2, false) {
        Ok(_) => panic!("{}: verify accepted tampered files", exp.name()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_experiment_runs_at_smoke_scale_and_its_files_verify() {
    let dir = scratch("smoke");
    let opts = options(Scale::Smoke, &dir);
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
    let (verified, rerun) = verify_committed(&all, Scale::Smoke, &opts.out, 2, false).unwrap();
    assert_eq!(verdict_lines(&verified), verdict_lines(&files));
    assert!(rerun >= 3, "{rerun} runs re-simulated");
}

#[test]
fn verify_catches_tables_claims_and_runs_that_are_not_the_codes() {
    let dir = scratch("tamper");
    let opts = options(Scale::Smoke, &dir);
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
    // A changed value in a spot-checked run's row (run 0, the table's first data row).
    let mut lines: Vec<String> = csv_text.lines().map(String::from).collect();
    let mut fields: Vec<String> = lines[1].split(',').map(String::from).collect();
    let si_end = lines[0].split(',').position(|c| c == "si_end").unwrap();
    fields[si_end] = "0.123".into();
    lines[1] = fields.join(",");
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let e = verify_error(fig, &opts.out);
    assert!(e.contains("fig1d.c"), "{e}");
    restore();
    // A verdict edited by hand.
    std::fs::write(&claims, claims_text.replacen("\"FAIL\"", "\"PASS\"", 1)).unwrap();
    assert!(verify_error(fig, &opts.out).contains("not what its table gives"));
    restore();
    // A run missing from the table.
    let without_last: Vec<&str> = csv_text.lines().filter(|l| !l.starts_with("11,")).collect();
    std::fs::write(&csv, without_last.join("\n") + "\n").unwrap();
    assert!(verify_error(fig, &opts.out).contains("distinct runs"));
    restore();
    // Files made with another replicate count than the experiment's.
    let more = FigureOptions {
        seeds: Some(4),
        ..options(Scale::Smoke, &dir)
    };
    make_figures(&[fig], &more).unwrap();
    assert!(verify_error(fig, &opts.out).contains("--seeds 4"));
    restore();
    verify_committed(&[fig], Scale::Smoke, &opts.out, 2, false).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_corrupted_cache_entry_is_rerun_not_used() {
    let dir = scratch("corrupt");
    let opts = options(Scale::Smoke, &dir);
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

/// The committed reduced-scale figures are the claims' record: judged here from their
/// tables, and proved to come from this code by re-simulating each experiment's
/// spot-check runs (see ARCHITECTURE.md, "Claims in CI").
#[test]
fn committed_reduced_figures_verify_and_their_verdicts_are_the_snapshot() {
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    let (files, rerun) =
        verify_committed(&registry(), Scale::Reduced, &figures, 2, false).unwrap_or_else(|e| panic!("{e}"));
    assert!(rerun >= 4, "{rerun} runs re-simulated");
    let report = verdict_lines(&files).join("\n");
    insta::with_settings!({ snapshot_path => "../expected", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("claims-reduced", report);
    });
}
