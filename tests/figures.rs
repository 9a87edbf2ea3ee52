//! The figure harness end to end: every experiment at smoke scale, and the verdicts of
//! the paper's headline claims (1–3) at reduced scale, the smallest at which they are
//! judged (about ten minutes on two cores: the whole Fig. 1 grid).

use cellsort::{make_figures, registry, Experiment, FigureOptions, Scale};
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cellsort-figures-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn options(scale: Scale, dir: &std::path::Path) -> FigureOptions {
    FigureOptions {
        scale,
        seeds: None,
        jobs: 2,
        out: dir.join("figures"),
        cache: dir.join("cache"),
        progress: false,
    }
}

#[test]
fn every_experiment_runs_at_smoke_scale_and_writes_its_three_files() {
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
    }
    // A second pass is served from the cache: no run directory changes.
    let runs_dir = opts.cache.join("runs");
    let before: Vec<_> = std::fs::read_dir(&runs_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let again = make_figures(&all, &opts).unwrap();
    let after: Vec<_> = std::fs::read_dir(&runs_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(before.len(), after.len());
    assert_eq!(
        files.iter().map(|f| &f.runs).collect::<Vec<_>>(),
        again.iter().map(|f| &f.runs).collect::<Vec<_>>()
    );
}

#[test]
fn a_corrupted_cache_entry_is_rerun_not_used() {
    let dir = scratch("corrupt");
    let opts = options(Scale::Smoke, &dir);
    let fig = cellsort::find_experiment("fig1c").unwrap();
    let first = make_figures(&[fig], &opts).unwrap();
    let key = &first[0].runs[0];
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

#[test]
fn headline_claims_at_reduced_scale() {
    let dir = scratch("reduced");
    let opts = options(Scale::Reduced, &dir);
    let chosen: Vec<&dyn Experiment> = ["fig1c", "fig1d", "fig1e"]
        .iter()
        .map(|n| cellsort::find_experiment(n).unwrap())
        .collect();
    let files = make_figures(&chosen, &opts).unwrap();
    let report = cellsort::verdict_lines(&files).join("\n");
    insta::with_settings!({ snapshot_path => "../expected", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("claims_fig1_reduced", report);
    });
    let _ = std::fs::remove_dir_all(&dir);
}
