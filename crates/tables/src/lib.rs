//! The pipeline's Parquet tables, and the only crate that links polars.
//!
//! **For**: a plain column container ([`Table`]) that stages fill with ordinary `Vec`s, and
//! Parquet write (atomic: temporary file, then rename) and read (with column projection).
//!
//! **Not for**: computing anything, or choosing column names (stages do: units are suffixes,
//! `period_s`, `peak_disp_m`). polars is used eagerly only; its `lazy` feature would pull a
//! whole cloud stack into the build (see `../shared/BUILD.md`), and readers on the Python side
//! get lazy scanning anyway.

use polars::prelude::{Column as PlColumn, DataFrame, DataType, ParquetReader, ParquetWriter, SerReader};
use std::path::{Path, PathBuf};

/// One column's values.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// 64-bit floats.
    F64(Vec<f64>),
    /// 64-bit floats, some missing (null in Parquet: "does not exist", never NaN).
    OptF64(Vec<Option<f64>>),
    /// 64-bit integers.
    I64(Vec<i64>),
    /// Booleans.
    Bool(Vec<bool>),
    /// UTF-8 strings.
    Str(Vec<String>),
}

impl Column {
    fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::OptF64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::Bool(v) => v.len(),
            Column::Str(v) => v.len(),
        }
    }
}

/// Why a table could not be written or read.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// Columns of different lengths, or a duplicate name.
    #[error("table: column `{name}`: {problem}")]
    Shape {
        /// Column.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// A column that is not there, or not of the type asked for.
    #[error("{path}: column `{name}`: {problem}")]
    Column {
        /// File.
        path: String,
        /// Column.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// Filesystem or Parquet failure.
    #[error("{path}: {problem}")]
    Io {
        /// File.
        path: PathBuf,
        /// What failed.
        problem: String,
    },
}

/// Named columns of equal length, in order. Equality compares names and values only (not the
/// file a table was read from).
#[derive(Clone, Debug, Default)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Column>,
    origin: String,
}

impl PartialEq for Table {
    fn eq(&self, other: &Self) -> bool {
        self.names == other.names && self.columns == other.columns
    }
}

impl Table {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Append a column (all columns must have the same length).
    pub fn with(mut self, name: &str, column: Column) -> Result<Self, TableError> {
        if self.names.iter().any(|n| n == name) {
            return Err(TableError::Shape { name: name.into(), problem: "duplicate column name".into() });
        }
        if let Some(first) = self.columns.first()
            && first.len() != column.len()
        {
            return Err(TableError::Shape {
                name: name.into(),
                problem: format!("{} rows, but the table has {}", column.len(), first.len()),
            });
        }
        self.names.push(name.into());
        self.columns.push(column);
        Ok(self)
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// Column names in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    fn get(&self, name: &str) -> Result<&Column, TableError> {
        self.names.iter().position(|n| n == name).map(|i| &self.columns[i]).ok_or_else(|| {
            TableError::Column {
                path: self.origin.clone(),
                name: name.into(),
                problem: format!("no such column (columns: {})", self.names.join(", ")),
            }
        })
    }

    fn wrong(&self, name: &str, want: &str) -> TableError {
        TableError::Column { path: self.origin.clone(), name: name.into(), problem: format!("is not {want}") }
    }

    /// A float column.
    pub fn f64s(&self, name: &str) -> Result<&[f64], TableError> {
        match self.get(name)? {
            Column::F64(v) => Ok(v),
            _ => Err(self.wrong(name, "a float column")),
        }
    }
    /// A float column that may have missing values (a column without any reads as all `Some`).
    pub fn opt_f64s(&self, name: &str) -> Result<Vec<Option<f64>>, TableError> {
        match self.get(name)? {
            Column::OptF64(v) => Ok(v.clone()),
            Column::F64(v) => Ok(v.iter().copied().map(Some).collect()),
            _ => Err(self.wrong(name, "a float column")),
        }
    }
    /// An integer column.
    pub fn i64s(&self, name: &str) -> Result<&[i64], TableError> {
        match self.get(name)? {
            Column::I64(v) => Ok(v),
            _ => Err(self.wrong(name, "an integer column")),
        }
    }
    /// A boolean column.
    pub fn bools(&self, name: &str) -> Result<&[bool], TableError> {
        match self.get(name)? {
            Column::Bool(v) => Ok(v),
            _ => Err(self.wrong(name, "a boolean column")),
        }
    }
    /// A string column.
    pub fn strs(&self, name: &str) -> Result<&[String], TableError> {
        match self.get(name)? {
            Column::Str(v) => Ok(v),
            _ => Err(self.wrong(name, "a string column")),
        }
    }

    /// The table without column `name` (unchanged if there is none).
    pub fn without(mut self, name: &str) -> Self {
        if let Some(i) = self.names.iter().position(|n| n == name) {
            self.names.remove(i);
            self.columns.remove(i);
        }
        self
    }

    /// Replace column `name`'s values (same length, any type).
    pub fn replace(mut self, name: &str, column: Column) -> Result<Self, TableError> {
        let i = self.names.iter().position(|n| n == name).ok_or_else(|| TableError::Shape {
            name: name.into(),
            problem: "no such column to replace".into(),
        })?;
        if column.len() != self.rows() {
            return Err(TableError::Shape {
                name: name.into(),
                problem: format!("{} rows, but the table has {}", column.len(), self.rows()),
            });
        }
        self.columns[i] = column;
        Ok(self)
    }

    /// The rows at `indices`, in that order (an index may repeat). Panics on an index out of
    /// range (a caller's bug, not a data error).
    pub fn take(&self, indices: &[usize]) -> Self {
        fn pick<T: Clone>(v: &[T], ix: &[usize]) -> Vec<T> {
            ix.iter().map(|&i| v[i].clone()).collect()
        }
        let columns = self
            .columns
            .iter()
            .map(|c| match c {
                Column::F64(v) => Column::F64(pick(v, indices)),
                Column::OptF64(v) => Column::OptF64(pick(v, indices)),
                Column::I64(v) => Column::I64(pick(v, indices)),
                Column::Bool(v) => Column::Bool(pick(v, indices)),
                Column::Str(v) => Column::Str(pick(v, indices)),
            })
            .collect();
        Self { names: self.names.clone(), columns, origin: self.origin.clone() }
    }

    /// The rows of `parts` one after another. Every part must have the same column names in the
    /// same order and the same types (a float column with missing values joins a plain one).
    /// No parts: an empty table.
    pub fn concat(parts: &[Table]) -> Result<Table, TableError> {
        let Some(first) = parts.first() else { return Ok(Table::new()) };
        let mut out = Table { names: first.names.clone(), columns: Vec::new(), origin: String::new() };
        for (i, name) in first.names.iter().enumerate() {
            let mut col = first.columns[i].clone();
            for p in &parts[1..] {
                let shape = |problem: String| TableError::Shape { name: name.clone(), problem };
                if p.names != first.names {
                    return Err(shape(format!(
                        "{} has columns {}, {} has {}",
                        p.origin,
                        p.names.join(", "),
                        first.origin,
                        first.names.join(", ")
                    )));
                }
                col = match (col, &p.columns[i]) {
                    (Column::F64(mut a), Column::F64(b)) => {
                        a.extend_from_slice(b);
                        Column::F64(a)
                    }
                    (Column::OptF64(mut a), Column::OptF64(b)) => {
                        a.extend_from_slice(b);
                        Column::OptF64(a)
                    }
                    (Column::F64(a), Column::OptF64(b)) => {
                        Column::OptF64(a.into_iter().map(Some).chain(b.iter().copied()).collect())
                    }
                    (Column::OptF64(mut a), Column::F64(b)) => {
                        a.extend(b.iter().copied().map(Some));
                        Column::OptF64(a)
                    }
                    (Column::I64(mut a), Column::I64(b)) => {
                        a.extend_from_slice(b);
                        Column::I64(a)
                    }
                    (Column::Bool(mut a), Column::Bool(b)) => {
                        a.extend_from_slice(b);
                        Column::Bool(a)
                    }
                    (Column::Str(mut a), Column::Str(b)) => {
                        a.extend_from_slice(b);
                        Column::Str(a)
                    }
                    _ => return Err(shape(format!("{} has another type than {}", p.origin, first.origin))),
                };
            }
            out.columns.push(col);
        }
        Ok(out)
    }

    fn to_frame(&self) -> Result<DataFrame, TableError> {
        let cols: Vec<PlColumn> = self
            .names
            .iter()
            .zip(&self.columns)
            .map(|(n, c)| match c {
                Column::F64(v) => PlColumn::new(n.as_str().into(), v),
                Column::OptF64(v) => PlColumn::new(n.as_str().into(), v),
                Column::I64(v) => PlColumn::new(n.as_str().into(), v),
                Column::Bool(v) => PlColumn::new(n.as_str().into(), v),
                Column::Str(v) => PlColumn::new(n.as_str().into(), v),
            })
            .collect();
        DataFrame::new(self.rows(), cols)
            .map_err(|e| TableError::Shape { name: String::new(), problem: e.to_string() })
    }
}

/// Write `table` to `path` as Parquet (zstd), atomically: a temporary file in the same
/// directory, then a rename, so a reader never sees half a table.
pub fn write_parquet(table: &Table, path: &Path) -> Result<(), TableError> {
    let io = |problem: String| TableError::Io { path: path.into(), problem };
    let mut df = table.to_frame()?;
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| io(e.to_string()))?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(|e| io(e.to_string()))?;
        ParquetWriter::new(&mut f).finish(&mut df).map_err(|e| io(format!("writing Parquet: {e}")))?;
        f.sync_all().map_err(|e| io(e.to_string()))?;
        std::fs::rename(&tmp, path).map_err(|e| io(e.to_string()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Read a Parquet table, all columns or only `columns`.
pub fn read_parquet(path: &Path, columns: Option<&[&str]>) -> Result<Table, TableError> {
    let io = |problem: String| TableError::Io { path: path.into(), problem };
    let f = std::fs::File::open(path).map_err(|e| io(format!("cannot open: {e}")))?;
    let reader =
        ParquetReader::new(f).with_columns(columns.map(|c| c.iter().map(|s| s.to_string()).collect()));
    let df = reader.finish().map_err(|e| io(format!("reading Parquet: {e}")))?;
    let origin = path.display().to_string();
    let mut t = Table { origin: origin.clone(), ..Table::default() };
    for c in df.columns() {
        let name = c.name().to_string();
        let col_err = |e: polars::error::PolarsError| TableError::Column {
            path: origin.clone(),
            name: name.clone(),
            problem: e.to_string(),
        };
        let nulls = |name: &str| TableError::Column {
            path: origin.clone(),
            name: name.into(),
            problem: "has missing values".into(),
        };
        // every value present, or the column's name in the error
        fn all<T>(
            it: impl Iterator<Item = Option<T>>,
            missing: impl Fn() -> TableError,
        ) -> Result<Vec<T>, TableError> {
            it.map(|x| x.ok_or_else(&missing)).collect()
        }
        let missing = || nulls(&name);
        let col = match c.dtype() {
            DataType::Float64 if c.null_count() > 0 => {
                Column::OptF64(c.f64().map_err(col_err)?.iter().collect())
            }
            DataType::Float64 => Column::F64(all(c.f64().map_err(col_err)?.iter(), missing)?),
            DataType::Int64 => Column::I64(all(c.i64().map_err(col_err)?.iter(), missing)?),
            DataType::Boolean => Column::Bool(all(c.bool().map_err(col_err)?.iter(), missing)?),
            DataType::String => {
                Column::Str(all(c.str().map_err(col_err)?.iter().map(|x| x.map(str::to_string)), missing)?)
            }
            other => {
                return Err(TableError::Column {
                    path: origin,
                    name,
                    problem: format!("unsupported type {other}"),
                });
            }
        };
        t = t.with(&name, col)?;
    }
    t.origin = origin;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_then_read_round_trips_and_projects() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("t.parquet");
        let t = Table::new()
            .with("record", Column::Str(vec!["a".into(), "b".into()]))
            .and_then(|t| t.with("period_s", Column::F64(vec![0.1, f64::MIN_POSITIVE])))
            .and_then(|t| t.with("npts", Column::I64(vec![4172, -1])))
            .and_then(|t| t.with("synthetic", Column::Bool(vec![true, false])))
            .expect("valid table");
        write_parquet(&t, &path).expect("write");
        let back = read_parquet(&path, None).expect("read");
        assert_eq!(back.names(), t.names());
        assert_eq!(back.f64s("period_s").expect("col"), &[0.1, f64::MIN_POSITIVE]);
        assert_eq!(back.strs("record").expect("col"), &["a", "b"]);
        let only = read_parquet(&path, Some(&["npts"])).expect("read");
        assert_eq!(only.names(), &["npts"]);
        assert!(only.f64s("period_s").is_err_and(|e| e.to_string().contains("no such column")));
        assert!(back.f64s("npts").is_err_and(|e| e.to_string().contains("not a float")));
        // missing floats are nulls, not NaN, and come back as such
        let path2 = dir.path().join("opt.parquet");
        let t = Table::new().with("beta", Column::OptF64(vec![Some(1.5), None])).expect("valid");
        write_parquet(&t, &path2).expect("write");
        let back = read_parquet(&path2, None).expect("read");
        assert_eq!(back.opt_f64s("beta").expect("col"), vec![Some(1.5), None]);
        assert!(back.f64s("beta").is_err(), "a column with nulls is not a plain float column");
        std::fs::remove_file(&path2).expect("rm");
        // no temporary file left behind
        let files: Vec<_> = std::fs::read_dir(dir.path()).expect("dir").collect();
        assert_eq!(files.len(), 1);
    }

    #[test]
    fn concat_take_without_and_replace() {
        let a = Table::new()
            .with("i", Column::I64(vec![1, 2]))
            .and_then(|t| t.with("x", Column::F64(vec![0.5, 1.5])))
            .expect("valid");
        let b = Table::new()
            .with("i", Column::I64(vec![3]))
            .and_then(|t| t.with("x", Column::OptF64(vec![None])))
            .expect("valid");
        let c = Table::concat(&[a.clone(), b]).expect("same columns");
        assert_eq!(c.i64s("i").expect("col"), &[1, 2, 3]);
        assert_eq!(c.opt_f64s("x").expect("col"), vec![Some(0.5), Some(1.5), None]);
        let t = c.take(&[2, 0, 0]).without("x");
        assert_eq!(t.names(), &["i"]);
        assert_eq!(t.i64s("i").expect("col"), &[3, 1, 1]);
        let t = t.replace("i", Column::Bool(vec![true, false, true])).expect("same length");
        assert_eq!(t.bools("i").expect("col"), &[true, false, true]);
        assert!(t.clone().replace("i", Column::Bool(vec![])).is_err());
        let other = Table::new().with("j", Column::I64(vec![1])).expect("valid");
        assert!(Table::concat(&[a.clone(), other]).is_err_and(|e| e.to_string().contains("columns")));
        let wrong = Table::new()
            .with("i", Column::Str(vec!["1".into()]))
            .and_then(|t| t.with("x", Column::F64(vec![1.0])))
            .expect("valid");
        assert!(Table::concat(&[a, wrong]).is_err_and(|e| e.to_string().contains("type")));
        assert_eq!(Table::concat(&[]).expect("empty").rows(), 0);
    }

    #[test]
    fn shape_errors_name_the_column() {
        let e = Table::new()
            .with("a", Column::F64(vec![1.0]))
            .and_then(|t| t.with("b", Column::F64(vec![1.0, 2.0])))
            .expect_err("ragged");
        assert!(e.to_string().contains("`b`") && e.to_string().contains("2 rows"));
        let e = read_parquet(Path::new("/nonexistent/x.parquet"), None).expect_err("missing");
        assert!(e.to_string().contains("/nonexistent/x.parquet"));
    }
}
