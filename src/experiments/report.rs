//! The review page, `figures/README.md`: every experiment's caption, its figure, the
//! command that makes it, its scale and its claims with every part's verdict and
//! numbers — the whole reproduction at a glance, from the committed claims files alone.

use super::{registry, ClaimsFile, Verdict};
use crate::error::{Error, Result};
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
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    serde_json::from_str(&text).map(Some).map_err(|e| Error::BadData {
        path,
        message: format!("not a claims file: {e}"),
    })
}

fn badge(v: Verdict) -> &'static str {
    match v {
        Verdict::Pass => "**PASS**",
        Verdict::Fail => "**FAIL**",
        Verdict::Undecided => "**UNDECIDED**",
    }
}

/// The page for the figures in `dir`, in the registry's order.
pub fn review_page(dir: &Path) -> Result<String> {
    let files: Vec<(&'static str, &'static str, Option<ClaimsFile>)> = registry()
        .into_iter()
        .map(|e| Ok((e.name(), e.caption(), read(dir, e.name())?)))
        .collect::<Result<_>>()?;
    let mut s = String::from(
        "# The reproduction at a glance\n\n\
         Written by `cargo run --release -- report` from the claims files in this directory (do not edit by \
         hand). Each figure below is made by the command under it; `cargo run --release -- verify` proves the \
         committed files come from the current code (it re-judges every claim from its table and re-simulates a \
         sample of the runs, bit for bit). The model and the claims: `../shared/SPEC.md`; how each reduced scale \
         was shown to judge what the paper's would: the repository's README.\n\n\
         ## Claims\n\nAt the smoke scale a verdict judges nothing (plumbing only).\n\n| experiment | scale | claim | verdict | \
         statement |\n|---|---|---|---|---|\n",
    );
    for (name, _, file) in &files {
        for (f, c) in file.iter().flat_map(|f| f.claims.iter().map(move |c| (f, c))) {
            s += &format!(
                "| [{name}](#{name}) | {} | {} | {} | {} |\n",
                f.scale.name(),
                c.id,
                badge(c.verdict),
                cell(&c.statement)
            );
        }
    }
    for (name, caption, file) in &files {
        s += &format!("\n## {name}\n\n{}\n\n", cell(caption));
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
             [{name}.claims.json]({name}.claims.json).\n",
            f.scale.name(),
            f.scale_note,
            f.runs.len()
        );
        if dir.join(format!("{name}.gif")).exists() {
            s += &format!("\n![{name}, animated]({name}.gif)\n");
        }
        for c in &f.claims {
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
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_cells_escape_pipes() {
        assert_eq!(cell("SI rises with |ζc|\nagain"), "SI rises with \\|ζc\\| again");
    }

    #[test]
    fn a_missing_figure_is_named_with_its_command_and_a_bad_file_is_an_error() {
        let dir = std::env::temp_dir().join(format!("cellsort-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let page = review_page(&dir).unwrap();
        assert!(page.contains("## fig1d\n"));
        assert!(page.contains("Not made yet: `cargo run --release -- figure fig1d`"));
        std::fs::write(dir.join("fig1d.claims.json"), "{").unwrap();
        let e = review_page(&dir).unwrap_err().to_string();
        assert!(
            e.contains("fig1d.claims.json") && e.contains("not a claims file"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
