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

/// A figure's rows as they go to its table and come back from it
/// ([`super::Figure::Rows`]): `Vec` of a [`Record`] for rows of one kind; for rows of
/// several kinds, a struct of them laid out in a [`Union`]'s columns.
pub trait Rows: Sized {
    /// The rows as a table (without the `run` column).
    fn to_table(&self) -> Table;
    /// The rows of a table (extra columns such as `run` ignored; `source` names it in
    /// errors).
    fn from_table(table: &Table, source: &Path) -> Result<Self>;
}

/// A row type of one kind: its fields are its table's columns.
pub trait Record: Serialize + DeserializeOwned {}

impl<T: Record> Rows for Vec<T> {
    fn to_table(&self) -> Table {
        Table::of(self)
    }
    fn from_table(table: &Table, source: &Path) -> Result<Self> {
        table.records(source)
    }
}

/// The columns of a table whose rows are of several kinds, each kind a record type of its
/// own (e.g. s4's mixture runs, one row each with SI, and its pure runs, a row per MSD
/// sample): every column in the CSV's order, and what a row of a kind without a column
/// holds there.
pub struct Union {
    pub columns: &'static [&'static str],
    /// For each column that some kind lacks, what its rows hold there.
    pub fills: &'static [(&'static str, &'static str)],
}

/// What a row of a kind without a numeric column of its [`Union`] holds there.
pub const NO_NUMBER: &str = "NaN";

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

    /// Typed records of one kind laid out in `union`'s columns (a column the kind lacks
    /// holding the union's fill). Panics if the kind has a column the union lacks, or
    /// lacks one the union has no fill for: a declaration error, which every
    /// experiment's smoke run meets.
    pub fn of_kind<T: Serialize>(union: &Union, records: &[T]) -> Table {
        let own = Table::of(records);
        for c in &own.header {
            assert!(union.columns.contains(&c.as_str()), "column `{c}` is not in the union");
        }
        let cell = |row: &[String], column: &str| -> String {
            match own.header.iter().position(|c| c == column) {
                Some(k) => row[k].clone(),
                None => match union.fills.iter().find(|(c, _)| *c == column) {
                    Some((_, fill)) => fill.to_string(),
                    None => panic!("a kind lacks column `{column}`, which the union has no fill for"),
                },
            }
        };
        Table {
            header: union.columns.iter().map(|c| c.to_string()).collect(),
            rows: own
                .rows
                .iter()
                .map(|row| union.columns.iter().map(|c| cell(row, c)).collect())
                .collect(),
        }
    }

    /// Records of two kinds laid out in `union`'s columns, the first kind's rows first.
    pub fn of_kinds<A: Serialize, B: Serialize>(union: &Union, first: &[A], second: &[B]) -> Table {
        Table::concat(vec![Table::of_kind(union, first), Table::of_kind(union, second)])
    }

    /// The rows of a table of two kinds as records of each: of the first kind those whose
    /// `column` holds a value `is_first` accepts, of the second the others.
    pub fn kinds<A: DeserializeOwned, B: DeserializeOwned>(
        &self,
        column: &str,
        is_first: impl Fn(&str) -> bool,
        source: &Path,
    ) -> Result<(Vec<A>, Vec<B>)> {
        Ok((
            self.records_where(column, &is_first, source)?,
            self.records_where(column, |v| !is_first(v), source)?,
        ))
    }

    /// The rows of `parts` (each of the same columns) one after another.
    pub fn concat(parts: Vec<Table>) -> Table {
        let mut all = Table::default();
        for part in parts {
            assert!(
                all.header.is_empty() || all.header == part.header,
                "tables of other columns"
            );
            all.header = part.header;
            all.rows.extend(part.rows);
        }
        all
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
        self.typed(self.rows.iter().enumerate(), source)
    }

    /// The rows of one kind, those whose `column` holds a value `pick` accepts, as typed
    /// records of that kind; an error if the table has no such column.
    fn records_where<T: DeserializeOwned>(
        &self,
        column: &str,
        pick: impl Fn(&str) -> bool,
        source: &Path,
    ) -> Result<Vec<T>> {
        let k = self
            .header
            .iter()
            .position(|h| h == column)
            .ok_or_else(|| bad(source, format!("no column `{column}`")))?;
        self.typed(self.rows.iter().enumerate().filter(|(_, row)| pick(&row[k])), source)
    }

    /// `rows` (with their index) as typed records.
    fn typed<'a, T: DeserializeOwned>(
        &self,
        rows: impl Iterator<Item = (usize, &'a Vec<String>)>,
        source: &Path,
    ) -> Result<Vec<T>> {
        let header = csv::StringRecord::from(self.header.clone());
        rows.map(|(i, row)| {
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

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Other {
        name: String,
        y: f64,
    }

    const XY: Union = Union {
        columns: &["name", "x", "y"],
        fills: &[("x", NO_NUMBER), ("y", "none")],
    };

    /// Rows of two kinds in one table: each laid out in the union's columns, the other
    /// kind's filled, and read back by kind.
    #[test]
    fn rows_of_two_kinds_share_a_table_and_are_read_back_by_kind() {
        let a = [Row {
            x: 0.5,
            name: "a".into(),
        }];
        let b = [Other {
            name: "b".into(),
            y: 2.0,
        }];
        let t = Table::concat(vec![Table::of_kind(&XY, &a), Table::of_kind(&XY, &b)]);
        assert_eq!(
            String::from_utf8(t.to_csv()).unwrap(),
            "name,x,y\na,0.5,none\nb,NaN,2.0\n"
        );
        let source = Path::new("t.csv");
        let rows: Vec<Row> = t.records_where("name", |n| n == "a", source).unwrap();
        assert_eq!(rows, a);
        let others: Vec<Other> = t.records_where("name", |n| n == "b", source).unwrap();
        assert_eq!(others, b);
        assert!(t
            .records_where::<Row>("kind", |_| true, source)
            .unwrap_err()
            .to_string()
            .contains("no column `kind`"));
        // A kind that lacks a column without a fill is a declaration error.
        let strict = Union {
            columns: &["name", "x", "y"],
            fills: &[("y", NO_NUMBER)],
        };
        assert!(std::panic::catch_unwind(|| Table::of_kind(&strict, &b)).is_err());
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
