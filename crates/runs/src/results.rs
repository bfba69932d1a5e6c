//! The results files, written a point at a time so that a sweep of 10⁶ points holds one
//! row group in memory, not its results: `results.csv`, `results.parquet` and (up to
//! [`JSON_POINTS`] points, or where `output.json` asks) `results.json`.
//!
//! `results.parquet` is the same table, typed by [`output::kind`]: names as UTF-8 strings,
//! counts as INT64, everything else as DOUBLE, each column optional (null where `results.csv`
//! is empty; `concentration` is null where a relation's name set it). It is written by the
//! `parquet` crate without Arrow or compression codecs (a 48 s build on the 2-core machine;
//! pandas, polars and pyarrow read it directly), in row groups of [`ROW_GROUP`] rows.

use std::io::Write as _;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::atomic::Staged;
use crate::error::CliError;
use crate::output::{self, INPUT_COLUMNS, Kind, OUTPUT_COLUMNS, Record, Scalar};

/// Runs up to this many points write `results.json` unless `output.json = false`; larger
/// ones only where `output.json = true` (its text is about 2.9 kB a point).
pub const JSON_POINTS: usize = 100_000;

/// Rows of `results.parquet` per row group.
const ROW_GROUP: usize = 32_768;

/// Every column of the contract, in order.
fn columns() -> impl Iterator<Item = &'static str> {
    INPUT_COLUMNS.iter().chain(OUTPUT_COLUMNS).copied()
}

/// The results files of a run being written; [`Results::finish`] moves them into place,
/// and dropping them unfinished removes every temporary.
pub struct Results {
    csv: csv::Writer<Staged>,
    json: Option<(Staged, String)>,
    parquet: Table,
    rows: usize,
}

impl Results {
    /// Start the results of `dir` (`run`: the resolved run file as JSON, for `results.json`
    /// when `json`).
    ///
    /// # Errors
    /// An OS error, naming the file.
    pub fn create(dir: &Path, run: &serde_json::Value, json: bool) -> Result<Results, CliError> {
        let path = dir.join("results.csv");
        let mut csv = csv::Writer::from_writer(Staged::create(&path)?);
        csv.write_record(columns())
            .map_err(|e| CliError::output(&path, e))?;
        let json = match json {
            true => Some(json_start(&dir.join("results.json"), run)?),
            false => None,
        };
        Ok(Results {
            csv,
            json,
            parquet: Table::create(&dir.join("results.parquet"))?,
            rows: 0,
        })
    }

    /// Append one point (every column in contract order, absent ones empty).
    ///
    /// # Errors
    /// An OS error, naming the file.
    pub fn push(&mut self, rec: &Record) -> Result<(), CliError> {
        let row = output::full_row(rec);
        self.csv
            .write_record(row.iter().map(Scalar::csv))
            .map_err(|e| CliError::output(self.csv.get_ref().path(), e))?;
        if let Some((json, _)) = self.json.as_mut() {
            json_point(json, rec, self.rows == 0)?;
        }
        self.parquet.push(&row)?;
        self.rows += 1;
        Ok(())
    }

    /// Close every file and rename it into place.
    ///
    /// # Errors
    /// An OS error, naming the file.
    pub fn finish(self) -> Result<(), CliError> {
        let Results {
            csv, json, parquet, ..
        } = self;
        if let Some((mut json, end)) = json {
            json.writer()
                .write_all(end.as_bytes())
                .map_err(|e| json.error(&e))?;
            json.commit()?;
        }
        parquet.finish()?;
        let path = csv.get_ref().path().to_path_buf();
        csv.into_inner()
            .map_err(|e| CliError::output(&path, e.error()))?
            .commit()
    }
}

/// `results.json` begun: `serde_json::to_string_pretty` of `{"points": [...], "run": {...}}`
/// with each point's columns in contract order, streamed; returns the file and the text of
/// its end.
fn json_start(path: &Path, run: &serde_json::Value) -> Result<(Staged, String), CliError> {
    let mut f = Staged::create(path)?;
    let run = serde_json::to_string_pretty(run).map_err(|e| CliError::output(path, e))?;
    f.writer()
        .write_all(b"{\n  \"points\": [\n")
        .map_err(|e| f.error(&e))?;
    Ok((
        f,
        format!("\n  ],\n  \"run\": {}\n}}", indent(&run, "  ", false)),
    ))
}

/// `text` with every line after the first (and the first too, with `first`) indented by
/// `by`.
fn indent(text: &str, by: &str, first: bool) -> String {
    let mut out = String::with_capacity(text.len() * 5 / 4);
    for (i, line) in text.lines().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        if i > 0 || first {
            out.push_str(by);
        }
        out.push_str(line);
    }
    out
}

/// One point of `results.json`.
fn json_point(f: &mut Staged, rec: &Record, first: bool) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(&output::full_record(rec))
        .map_err(|e| CliError::output(f.path(), e))?;
    let sep: &[u8] = if first { b"" } else { b",\n" };
    let w = f.writer();
    let r = w
        .write_all(sep)
        .and_then(|()| w.write_all(indent(&text, "    ", true).as_bytes()));
    r.map_err(|e| f.error(&e))
}

/// `results.parquet` being written: one row group of cells buffered per column.
struct Table {
    file: Option<SerializedFileWriter<Staged>>,
    path: std::path::PathBuf,
    kinds: Vec<Kind>,
    buffered: Vec<Column>,
    rows: usize,
}

/// The buffered cells of one column: its present values and a definition level per row.
enum Column {
    Real(Vec<f64>, Vec<i16>),
    Count(Vec<i64>, Vec<i16>),
    Name(Vec<ByteArray>, Vec<i16>),
}

impl Table {
    fn create(path: &Path) -> Result<Table, CliError> {
        let err = |e: parquet::errors::ParquetError| CliError::output(path, e);
        let kinds: Vec<Kind> = columns().map(output::kind).collect();
        let fields = columns()
            .zip(&kinds)
            .map(|(name, kind)| {
                let (physical, logical) = match kind {
                    Kind::Real => (Physical::DOUBLE, None),
                    Kind::Count => (Physical::INT64, None),
                    Kind::Name => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
                };
                Type::primitive_type_builder(name, physical)
                    .with_repetition(Repetition::OPTIONAL)
                    .with_logical_type(logical)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(err)?;
        let schema = Type::group_type_builder("results")
            .with_fields(fields)
            .build()
            .map_err(err)?;
        let props = WriterProperties::builder()
            .set_created_by(format!("deltac {}", env!("CARGO_PKG_VERSION")))
            .build();
        let file = SerializedFileWriter::new(Staged::create(path)?, Arc::new(schema), props.into())
            .map_err(err)?;
        let buffered = kinds.iter().map(|&k| Column::empty(k)).collect();
        Ok(Table {
            file: Some(file),
            path: path.to_path_buf(),
            kinds,
            buffered,
            rows: 0,
        })
    }

    fn push(&mut self, row: &[Scalar]) -> Result<(), CliError> {
        for (column, cell) in self.buffered.iter_mut().zip(row) {
            column.push(cell);
        }
        self.rows += 1;
        if self.rows == ROW_GROUP {
            self.flush()?;
        }
        Ok(())
    }

    /// Write the buffered rows as a row group.
    fn flush(&mut self) -> Result<(), CliError> {
        if self.rows == 0 {
            return Ok(());
        }
        let err = |e: parquet::errors::ParquetError| CliError::output(&self.path, e);
        let file = self.file.as_mut().expect("open until finished");
        let mut group = file.next_row_group().map_err(err)?;
        for column in &mut self.buffered {
            let mut w = group
                .next_column()
                .map_err(err)?
                .expect("a writer per column of the schema");
            match column {
                Column::Real(v, d) => w.typed::<DoubleType>().write_batch(v, Some(d), None),
                Column::Count(v, d) => w.typed::<Int64Type>().write_batch(v, Some(d), None),
                Column::Name(v, d) => w.typed::<ByteArrayType>().write_batch(v, Some(d), None),
            }
            .map_err(err)?;
            w.close().map_err(err)?;
        }
        group.close().map_err(err)?;
        self.buffered = self.kinds.iter().map(|&k| Column::empty(k)).collect();
        self.rows = 0;
        Ok(())
    }

    fn finish(mut self) -> Result<(), CliError> {
        self.flush()?;
        let file = self.file.take().expect("open until finished");
        let staged = file
            .into_inner()
            .map_err(|e| CliError::output(&self.path, e))?;
        staged.commit()
    }
}

impl Column {
    fn empty(kind: Kind) -> Column {
        match kind {
            Kind::Real => Column::Real(Vec::new(), Vec::new()),
            Kind::Count => Column::Count(Vec::new(), Vec::new()),
            Kind::Name => Column::Name(Vec::new(), Vec::new()),
        }
    }

    /// Buffer one cell (a cell of another kind than the column's is null).
    fn push(&mut self, cell: &Scalar) {
        let defined = match (&mut *self, cell) {
            (Column::Real(v, _), Scalar::Num(x)) => {
                v.push(*x);
                1
            }
            (Column::Real(v, _), Scalar::Int(n)) => {
                v.push(*n as f64);
                1
            }
            (Column::Count(v, _), Scalar::Int(n)) => {
                v.push(*n as i64);
                1
            }
            (Column::Name(v, _), Scalar::Text(t)) => {
                v.push(ByteArray::from(t.as_str()));
                1
            }
            _ => 0,
        };
        self.levels().push(defined);
    }

    fn levels(&mut self) -> &mut Vec<i16> {
        match self {
            Column::Real(_, d) | Column::Count(_, d) | Column::Name(_, d) => d,
        }
    }
}

impl std::io::Write for Staged {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streamed_json_is_serde_json_s_pretty_text() {
        let dir = std::env::temp_dir().join(format!("deltac-unit-results-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let run = serde_json::json!({"collapse": {"z_c": [0, 1]}, "output": {"plots": false}});
        let records = vec![
            Record::from(vec![("z_c", Scalar::Num(0.0)), ("steps", Scalar::Int(3))]),
            Record::from(vec![
                ("z_c", Scalar::Num(1.0)),
                ("method", Scalar::text("shells")),
            ]),
        ];
        let mut r = Results::create(&dir, &run, true).unwrap();
        for rec in &records {
            r.push(rec).unwrap();
        }
        r.finish().unwrap();
        #[derive(serde::Serialize)]
        struct Whole<'a> {
            points: &'a [Record],
            run: &'a serde_json::Value,
        }
        let rows: Vec<Record> = records.iter().map(output::full_record).collect();
        let whole = Whole {
            points: &rows,
            run: &run,
        };
        let want = serde_json::to_string_pretty(&whole).unwrap();
        assert_eq!(
            std::fs::read_to_string(dir.join("results.json")).unwrap(),
            want
        );
        let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
        assert_eq!(csv.lines().count(), 3);
        let parquet = std::fs::read(dir.join("results.parquet")).unwrap();
        assert_eq!(&parquet[..4], b"PAR1");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
