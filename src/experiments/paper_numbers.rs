//! The paper's explicit numbers beside this project's, each read from a committed table:
//! the cell areas of the Fig. 1(b) tissue and at kA = 5, how contiguous its two types
//! are, the SI its supplementary captions print, and the fluidisation threshold at p0 = 1
//! against where sorting starts. Each has two values of the project's: at the reduced
//! scale, from the figure's table, with its uncertainty over replicates (or, for one
//! tissue, over its cells, as the paper gives it); and at the paper's scale, from the
//! paper's own runs (`paper-runs` at the full scale, `figures/full/`), run by run.

use super::paper_runs::PaperRunRow;
use super::stats::{mean, sample_std, Point};
use super::Table;
use crate::error::Result;
use std::path::Path;

/// One number of the paper and this project's value of it.
pub struct PaperNumber {
    /// What is measured.
    pub what: &'static str,
    /// Where the paper gives it.
    pub place: &'static str,
    /// The paper's value, as printed.
    pub paper: &'static str,
    /// The experiment whose table gives the project's value.
    pub experiment: &'static str,
    /// The project's value with its uncertainty and the scale it was measured at, or why
    /// there is none.
    pub ours: String,
    /// The value in the paper's own run at the paper's scale (`paper-runs`, full), or why
    /// there is none.
    pub full: String,
}

/// What of a paper run's row a number is.
#[derive(Clone, Copy)]
enum Of {
    /// A population's cell area, mean ± s.d. over its cells (true: the first population).
    Area(bool),
    /// The final tissue's SI.
    Si,
    /// The fraction of a population in its largest cluster.
    Largest(bool),
    /// No single run gives it.
    Nothing,
}

/// The rows of `table` whose cells `keep` accepts (`keep` gets a row's cell by column).
fn rows(table: &Table, keep: impl Fn(&dyn Fn(&str) -> String) -> bool) -> Vec<usize> {
    (0..table.len())
        .filter(|&i| keep(&|column: &str| table.value(i, column).unwrap_or("").to_string()))
        .collect()
}

fn number(table: &Table, row: usize, column: &str) -> f64 {
    table
        .value(row, column)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

/// "where: N cells, t = T".
fn scale_of(table: &Table, row: usize, t_column: &str) -> String {
    format!(
        "{} cells, t = {}",
        table.value(row, "n_cells").unwrap_or("?"),
        number(table, row, t_column)
    )
}

/// Mean ± standard error over the replicate rows, and where they were measured.
fn over_replicates(table: &Table, picked: &[usize], column: &str, decimals: usize) -> String {
    let Some(&first) = picked.first() else {
        return "not in the table".into();
    };
    let p = Point {
        x: 0.0,
        values: picked.iter().map(|&i| number(table, i, column)).collect(),
    };
    format!(
        "{:.decimals$} ± {:.decimals$} (mean ± s.e. over {} replicates; {})",
        p.mean(),
        p.se(),
        p.n(),
        scale_of(table, first, "t_end")
    )
}

/// A mixture point's SI at t_end over its replicates in a sweep's table.
fn si_at(table: &Table, ze: &str, zc: &str) -> String {
    let picked = rows(table, |v| v("zeta_extensile") == ze && v("zeta_contractile") == zc);
    over_replicates(table, &picked, "si_end", 3)
}

/// Every number, from the committed tables in `dir` (a table not made yet says so).
pub fn paper_numbers(dir: &Path) -> Result<Vec<PaperNumber>> {
    let read = |name: &str| -> Result<Option<Table>> {
        let path = dir.join(format!("{name}.csv"));
        if path.exists() {
            Table::read(&path).map(Some)
        } else {
            Ok(None)
        }
    };
    let (fig1b, fig1c, s8, s2, s3, s4) = (
        read("fig1b")?,
        read("fig1c")?,
        read("s8")?,
        read("s2")?,
        read("s3")?,
        read("s4")?,
    );
    let missing = |name: &str| format!("not made yet (`cargo run --release -- figure {name}`)");
    let runs_path = dir.join("full").join("paper-runs.csv");
    let runs: Option<Vec<PaperRunRow>> = match runs_path.exists() {
        true => Some(Table::read(&runs_path)?.records(&runs_path)?),
        false => None,
    };
    // The value in each replicate of the paper's run `name`.
    let full = |name: &str, of: Of| -> String {
        let value = |r: &PaperRunRow| match of {
            Of::Area(true) => format!("{:.3} ± {:.3}", r.area_first, r.area_first_sd),
            Of::Area(false) => format!("{:.3} ± {:.3}", r.area_second, r.area_second_sd),
            Of::Si => format!("{:.3}", r.si_final),
            Of::Largest(true) => format!("{:.3}", r.largest_cluster_first),
            Of::Largest(false) => format!("{:.3}", r.largest_cluster_second),
            Of::Nothing => unreachable!("handled below"),
        };
        let Some(runs) = &runs else {
            return "not made yet".into();
        };
        let picked: Vec<&PaperRunRow> = runs.iter().filter(|r| r.paper_run == name).collect();
        match (of, picked.first()) {
            (Of::Nothing, _) => "(no single run gives it)".into(),
            (_, None) => "not in the table".into(),
            (_, Some(r)) => {
                let over = if matches!(of, Of::Area(_)) {
                    "mean ± s.d. over its cells, "
                } else {
                    ""
                };
                let runs = match picked.len() {
                    1 => "one run".to_string(),
                    n => format!("each of {n} runs"),
                };
                format!(
                    "{} ({over}{runs}; {} cells, t = {})",
                    picked.iter().map(|r| value(r)).collect::<Vec<_>>().join(", "),
                    r.n_cells,
                    r.t_end
                )
            }
        }
    };
    // Claim 1's contiguity in fig1c's replicates at t_end, as its rule reads it.
    let fig1c_path = dir.join("fig1c.csv");
    let contiguity_of = match &fig1c {
        Some(t) => super::fig1::fig1c_contiguity(t, &fig1c_path)?,
        None => None,
    };
    let contiguity = |first: bool| match (&fig1c, &contiguity_of) {
        (None, _) => missing("fig1c"),
        (Some(_), None) => "not in the table".into(),
        (Some(_), Some((t_end, n_cells, fractions))) => {
            let p = &fractions[if first { 0 } else { 1 }];
            format!(
                "{:.3} ± {:.3} (mean ± s.e. over {} replicates; {n_cells} cells, t = {t_end})",
                p.mean(),
                p.se(),
                p.n()
            )
        }
    };
    // The Fig. 1(b) tissue itself: mean ± s.d. over its cells of a type.
    let cells = |extensile: bool| {
        let Some(fig1b) = &fig1b else {
            return missing("fig1b");
        };
        let picked = rows(fig1b, |v| (v("zeta").parse::<f64>().unwrap_or(0.0) > 0.0) == extensile);
        let areas: Vec<f64> = picked.iter().map(|&i| number(fig1b, i, "area")).collect();
        match picked.first() {
            Some(&first) => format!(
                "{:.3} ± {:.3} (mean ± s.d. over its {} cells, the fig1b run; {} cells, t = {})",
                mean(&areas),
                sample_std(&areas),
                areas.len(),
                fig1b.len(),
                number(fig1b, first, "t")
            ),
            None => "not in the table".into(),
        }
    };
    let area = |k: &str, column: &str| match &s8 {
        None => missing("s8"),
        Some(s8) => over_replicates(s8, &rows(s8, |v| v("k_area") == k), column, 4),
    };
    let si = |table: &Option<Table>, name: &str, ze: &str, zc: &str| match table {
        None => missing(name),
        Some(t) => si_at(t, ze, zc),
    };
    let s4_si = |curve: &str, zeta: &str| match &s4 {
        None => missing("s4"),
        Some(s4) => over_replicates(s4, &rows(s4, |v| v("curve") == curve && v("zeta") == zeta), "si_end", 3),
    };
    let onset = match &s3 {
        None => missing("s3"),
        Some(s3) => {
            let s3_rows: Vec<super::sweep::MixtureRow> = s3.records(&dir.join("s3.csv"))?;
            match super::target_shape::onset_bracket(&s3_rows) {
                Some((a, b)) => format!(
                    "sorting starts between ζe = {a} and {b} (neighbours on the grid; {} cells, t = {})",
                    s3_rows[0].n_cells, s3_rows[0].t_end
                ),
                None => "no onset located on the grid".into(),
            }
        }
    };
    Ok(vec![
        PaperNumber {
            what: "mean cell area, extensile, the Fig. 1(b) tissue (0.1 / −0.4)",
            place: "Supplement, Sec. V",
            paper: "0.981 ± 0.008",
            experiment: "fig1b",
            ours: cells(true),
            full: full("Fig. 1(b)", Of::Area(true)),
        },
        PaperNumber {
            what: "mean cell area, contractile, the Fig. 1(b) tissue",
            place: "Supplement, Sec. V",
            paper: "1.019 ± 0.007",
            experiment: "fig1b",
            ours: cells(false),
            full: full("Fig. 1(b)", Of::Area(false)),
        },
        PaperNumber {
            what: "mean cell area, extensile, kA = 1 (the Fig. 1(b) point)",
            place: "Supplement, Sec. V",
            paper: "0.981 ± 0.008",
            experiment: "s8",
            ours: area("1.0", "area_extensile"),
            full: full("Fig. 1(b)", Of::Area(true)),
        },
        PaperNumber {
            what: "mean cell area, contractile, kA = 1",
            place: "Supplement, Sec. V",
            paper: "1.019 ± 0.007",
            experiment: "s8",
            ours: area("1.0", "area_contractile"),
            full: full("Fig. 1(b)", Of::Area(false)),
        },
        PaperNumber {
            what: "mean cell area, extensile, kA = 5",
            place: "Supplement, Sec. V; Fig. S8(a)",
            paper: "0.996 ± 0.003",
            experiment: "s8",
            ours: area("5.0", "area_extensile"),
            full: full("kA = 5", Of::Area(true)),
        },
        PaperNumber {
            what: "mean cell area, contractile, kA = 5",
            place: "Supplement, Sec. V; Fig. S8(a)",
            paper: "1.004 ± 0.003",
            experiment: "s8",
            ours: area("5.0", "area_contractile"),
            full: full("kA = 5", Of::Area(false)),
        },
        PaperNumber {
            what: "fraction of the extensile cells in their largest cluster, the Fig. 1(b) tissue",
            place: "Results (claim 1)",
            paper: "\"almost all\" (\"a single contiguous region\")",
            experiment: "fig1c",
            ours: contiguity(true),
            full: full("Fig. 1(b)", Of::Largest(true)),
        },
        PaperNumber {
            what: "fraction of the contractile cells in their largest cluster, the Fig. 1(b) tissue",
            place: "Results (claim 1)",
            paper: "\"the same is also true\"",
            experiment: "fig1c",
            ours: contiguity(false),
            full: full("Fig. 1(b)", Of::Largest(false)),
        },
        PaperNumber {
            what: "SI, p0 = 3.85, (ζe, ζc) = (0.1, −0.4)",
            place: "Fig. S2(a) caption",
            paper: "0.90",
            experiment: "s2",
            ours: si(&s2, "s2", "0.1", "-0.4"),
            full: full("S2(a)", Of::Si),
        },
        PaperNumber {
            what: "SI, p0 = 1, (ζe, ζc) = (0.6, −1.2)",
            place: "Fig. S3(a) caption",
            paper: "0.82",
            experiment: "s3",
            ours: si(&s3, "s3", "0.6", "-1.2"),
            full: full("S3(a)", Of::Si),
        },
        PaperNumber {
            what: "SI, contractile–contractile mixture −0.4 / −0.1",
            place: "Fig. S4(a) caption",
            paper: "0.49",
            experiment: "s4",
            ours: s4_si("contractile–contractile", "-0.4"),
            full: full("S4(a)", Of::Si),
        },
        PaperNumber {
            what: "SI, extensile–passive mixture 0.1 / 0",
            place: "Fig. S4(b) caption",
            paper: "0.66",
            experiment: "s4",
            ours: s4_si("extensile–passive", "0.1"),
            full: full("S4(b)", Of::Si),
        },
        PaperNumber {
            what: "fluidisation threshold at p0 = 1 (pure extensile tissue, Lin et al. 2023) vs the onset of sorting",
            place: "Fig. S3 caption; Results",
            paper: "ζe = 0.37",
            experiment: "s3",
            ours: onset,
            full: full("S3(a)", Of::Nothing),
        },
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_number_of_the_paper_is_found_in_the_committed_tables() {
        let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
        let numbers = paper_numbers(&committed).unwrap();
        assert_eq!(numbers.len(), 13);
        for n in &numbers {
            // A renamed column or a changed point would leave a number unread.
            assert!(
                !n.ours.contains("not made yet") && !n.ours.contains("not in the table") && !n.ours.contains("NaN"),
                "{}: {}",
                n.what,
                n.ours
            );
            assert!(super::super::find(n.experiment).is_ok(), "{}", n.experiment);
        }
    }

    #[test]
    fn a_missing_table_names_the_command_that_makes_it() {
        let dir = std::env::temp_dir().join(format!("cellsort-paper-numbers-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let numbers = paper_numbers(&dir).unwrap();
        assert!(numbers.iter().all(|n| n
            .ours
            .contains(&format!("cargo run --release -- figure {}", n.experiment))));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
