//! An experiment's table, written as `NAME.csv`: the plotted data and everything its
//! claims are judged on. Its first column, `run`, is the index of the run (in the
//! experiment's run list) each row comes from; every row comes from exactly one run, so a
//! committed table can be checked run by run against re-simulated runs. Values are
//! written in their shortest exact form, so equal text means equal bits (NaN payloads
//! aside).

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

fn bad(source: &Path, message: impl std::fmt::Display) -> Error {
    Error::BadData {
        path: source.into(),
        message: message.to_string(),
    }
}

impl Table {
    /// A table of typed records (the header from their field names).
    pub fn of<T: Serialize>(records: &[T]) -> Table {
        let mut w = csv::Writer::from_writer(Vec::new());
        for r in records {
            w.serialize(r).expect("records serialise to CSV");
        }
        let text = String::from_utf8(w.into_inner().expect("in memory")).expect("CSV is UTF-8");
        Table::parse(&text, Path::new("(in memory)")).expect("own CSV parses")
    }

    /// Reads a table from CSV text; `source` names it in errors.
    pub fn parse(text: &str, source: &Path) -> Result<Table> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes());
        let mut records = r.records();
        let header: Vec<String> = match records.next() {
            Some(h) => h.map_err(|e| bad(source, e))?.iter().map(String::from).collect(),
            None => return Ok(Table::default()),
        };
        let rows = records
            .map(|rec| {
                rec.map(|r| r.iter().map(String::from).collect())
                    .map_err(|e| bad(source, e))
            })
            .collect::<Result<Vec<Vec<String>>>>()?;
        Ok(Table { header, rows })
    }

    pub fn read(path: &Path) -> Result<Table> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Table::parse(&text, path)
    }

    pub fn to_csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        if !self.header.is_empty() {
            w.write_record(&self.header).expect("in memory");
        }
        for row in &self.rows {
            w.write_record(row).expect("in memory");
        }
        w.into_inner().expect("in memory")
    }

    pub fn header(&self) -> &[String] {
        &self.header
    }

    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Appends the rows of run `run` (a table without the `run` column), adding that column.
    pub fn push_run(&mut self, run: usize, part: Table) -> Result<()> {
        let header: Vec<String> = std::iter::once("run".to_string()).chain(part.header).collect();
        if self.header.is_empty() {
            self.header = header;
        } else if self.header != header {
            return Err(bad(
                Path::new("(table)"),
                format!("run {run} has columns {:?}, the table {:?}", header, self.header),
            ));
        }
        for row in part.rows {
            self.rows.push(std::iter::once(run.to_string()).chain(row).collect());
        }
        Ok(())
    }

    /// The rows of runs 0 to n − 1 (with the `run` column): the table as it stood when
    /// only the first n runs of its plan were made.
    pub fn first_runs(&self, n: usize) -> Table {
        Table {
            header: self.header.clone(),
            rows: self
                .rows
                .iter()
                .filter(|r| r.first().and_then(|k| k.parse::<usize>().ok()).is_some_and(|k| k < n))
                .cloned()
                .collect(),
        }
    }

    /// The rows of run `run`, without the `run` column, as a table of their own.
    pub fn run_rows(&self, run: usize) -> Table {
        let key = run.to_string();
        Table {
            header: self.header.iter().skip(1).cloned().collect(),
            rows: self
                .rows
                .iter()
                .filter(|r| r.first() == Some(&key))
                .map(|r| r[1..].to_vec())
                .collect(),
        }
    }

    /// Each row's run index; an error names a row whose `run` is not an index.
    pub fn run_column(&self, source: &Path) -> Result<Vec<usize>> {
        if self.header.first().map(String::as_str) != Some("run") {
            return Err(bad(source, "the first column is not `run`"));
        }
        self.rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                r[0].parse::<usize>()
                    .map_err(|_| bad(source, format!("row {}: run `{}` is not an index", i + 2, r[0])))
            })
            .collect()
    }

    /// The value of a row (0 = the first after the header) in the column `name`, if
    /// the table has that column.
    pub fn value(&self, row: usize, name: &str) -> Option<&str> {
        let k = self.header.iter().position(|h| h == name)?;
        Some(self.rows[row][k].as_str())
    }

    /// A number as a table writes it (shortest exact form).
    pub fn cell(value: f64) -> String {
        let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
        w.serialize([value]).expect("in memory");
        let text = String::from_utf8(w.into_inner().expect("in memory")).expect("CSV is UTF-8");
        text.trim_end().to_string()
    }

    /// The rows as typed records (columns by name; extra columns such as `run` ignored).
    pub fn records<T: DeserializeOwned>(&self, source: &Path) -> Result<Vec<T>> {
        let header = csv::StringRecord::from(self.header.clone());
        self.rows
            .iter()
            .enumerate()
            .map(|(i, row)| {
                csv::StringRecord::from(row.clone())
                    .deserialize(Some(&header))
                    .map_err(|e| bad(source, format!("row {}: {e}", i + 2)))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Row {
        x: f64,
        name: String,
    }

    #[test]
    fn rows_keep_their_run_and_exact_values_through_csv() {
        let a = [Row {
            x: 0.1 + 0.2,
            name: "a".into(),
        }];
        let b = [
            Row {
                x: 1e-300,
                name: "b, with comma".into(),
            },
            Row {
                x: f64::NAN,
                name: "c".into(),
            },
        ];
        let mut t = Table::default();
        t.push_run(0, Table::of(&a)).unwrap();
        t.push_run(1, Table::of(&b)).unwrap();
        let text = String::from_utf8(t.to_csv()).unwrap();
        assert!(text.starts_with("run,x,name\n0,0.30000000000000004,a\n"), "{text}");
        let back = Table::parse(&text, Path::new("t.csv")).unwrap();
        assert_eq!(back, t);
        assert_eq!(back.run_column(Path::new("t.csv")).unwrap(), vec![0, 1, 1]);
        assert_eq!(back.value(1, "name"), Some("b, with comma"));
        assert_eq!(back.value(0, "x").unwrap(), Table::cell(0.1 + 0.2));
        assert_eq!(back.value(0, "y"), None);
        assert_eq!(Table::cell(0.0), "0.0");
        assert_eq!(Table::cell(-0.4), "-0.4");
        assert_eq!(back.run_rows(1), Table::of(&b));
        let rows: Vec<Row> = back.records(Path::new("t.csv")).unwrap();
        assert_eq!(rows[0], a[0]);
        assert_eq!(rows[1].x, 1e-300);
        assert!(rows[2].x.is_nan());
    }

    #[test]
    fn bad_tables_are_named_errors() {
        let wrong = Table::parse("run,x,name\nzero,1,a\n", Path::new("t.csv")).unwrap();
        assert!(wrong
            .run_column(Path::new("t.csv"))
            .unwrap_err()
            .to_string()
            .contains("row 2"));
        let typed = Table::parse("run,x,name\n0,high,a\n", Path::new("t.csv")).unwrap();
        let err = typed.records::<Row>(Path::new("t.csv")).unwrap_err().to_string();
        assert!(err.contains("t.csv") && err.contains("row 2"), "{err}");
        let mut t = Table::default();
        t.push_run(
            0,
            Table::of(&[Row {
                x: 1.0,
                name: "a".into(),
            }]),
        )
        .unwrap();
        let other = Table::parse("y\n1\n", Path::new("o")).unwrap();
        assert!(t.push_run(1, other).is_err());
    }
}
