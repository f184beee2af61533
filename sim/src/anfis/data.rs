//! Training data: tables read from CSV (with the crate's one reader), input/output
//! samples, seeded splits.

use std::path::Path;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::error::{AnfisError, Result};

/// A numeric table read from CSV: column names from the header row, then the rows,
/// stored row after row in one array.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names, in file order.
    pub columns: Vec<String>,
    values: Vec<f64>,
}

impl From<crate::io::CsvTable> for Table {
    fn from(t: crate::io::CsvTable) -> Table {
        let (columns, values) = t.into_parts();
        Table { columns, values }
    }
}

impl Table {
    /// The rows, in order; every row has one value per column.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        self.values.chunks_exact(self.columns.len().max(1))
    }

    /// Row `k` (0-based).
    pub fn row(&self, k: usize) -> &[f64] {
        let w = self.columns.len();
        &self.values[k * w..(k + 1) * w]
    }

    /// Reads a CSV file with the crate's one reader ([`crate::io::read_csv`]: a header
    /// row, then at least one row of finite numbers).
    pub fn read_csv(path: &Path) -> Result<Table> {
        crate::io::read_csv(path)
            .map(Table::from)
            .map_err(|e| match e {
                crate::io::CsvError::Io { path, source } => AnfisError::Io { path, source },
                other => AnfisError::Data(format!("{}: {other}", path.display())),
            })
    }

    /// The position of the column called `name`.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.columns.iter().position(|c| c == name).ok_or_else(|| {
            AnfisError::Data(format!(
                "no column '{name}' (columns: {})",
                self.columns.join(", ")
            ))
        })
    }

    /// The named columns as a row-major matrix (one row per table row).
    pub fn select(&self, names: &[String]) -> Result<Vec<f64>> {
        let idx = names
            .iter()
            .map(|n| self.column(n))
            .collect::<Result<Vec<_>>>()?;
        Ok(self
            .rows()
            .flat_map(|r| idx.iter().map(move |&i| r[i]))
            .collect())
    }

    /// Input/output samples: `inputs` columns (all but `output` when `None`) and the
    /// `output` column. Returns the input names actually used with the samples.
    pub fn samples(
        &self,
        inputs: Option<&[String]>,
        output: &str,
    ) -> Result<(Vec<String>, Samples)> {
        let out = self.column(output)?;
        let names: Vec<String> = match inputs {
            Some(names) => names.to_vec(),
            None => self
                .columns
                .iter()
                .filter(|c| c.as_str() != output)
                .cloned()
                .collect(),
        };
        if names.is_empty() {
            return Err(AnfisError::Data("no input columns".into()));
        }
        if names.iter().any(|n| n == output) {
            return Err(AnfisError::Data(format!(
                "column '{output}' cannot be both an input and the output"
            )));
        }
        let x = self.select(&names)?;
        let y = self.rows().map(|r| r[out]).collect();
        let samples = Samples::new(names.len(), x, y)?;
        Ok((names, samples))
    }
}

/// Input/output pairs: `x` row-major with `n_inputs` values per sample, `y` the targets.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    /// Number of inputs per sample.
    pub n_inputs: usize,
    /// Inputs, row-major: sample `i` is `x[i * n_inputs..(i + 1) * n_inputs]`.
    pub x: Vec<f64>,
    /// Targets, one per sample.
    pub y: Vec<f64>,
}

impl Samples {
    /// Samples from row-major inputs and targets; checks the shapes agree.
    pub fn new(n_inputs: usize, x: Vec<f64>, y: Vec<f64>) -> Result<Samples> {
        if n_inputs == 0 || x.len() != n_inputs * y.len() {
            return Err(AnfisError::Data(format!(
                "{} input values do not make {} samples of {} inputs",
                x.len(),
                y.len(),
                n_inputs
            )));
        }
        Ok(Samples { n_inputs, x, y })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// The inputs of sample `i`.
    pub fn input(&self, i: usize) -> &[f64] {
        &self.x[i * self.n_inputs..(i + 1) * self.n_inputs]
    }

    /// `(min, max)` of every input over the samples.
    pub fn ranges(&self) -> Vec<(f64, f64)> {
        (0..self.n_inputs)
            .map(|j| {
                self.x
                    .iter()
                    .skip(j)
                    .step_by(self.n_inputs)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                        (lo.min(v), hi.max(v))
                    })
            })
            .collect()
    }

    /// The samples at `indices`, in that order.
    pub fn subset(&self, indices: &[usize]) -> Samples {
        Samples {
            n_inputs: self.n_inputs,
            x: indices
                .iter()
                .flat_map(|&i| self.input(i).iter().copied())
                .collect(),
            y: indices.iter().map(|&i| self.y[i]).collect(),
        }
    }

    /// Shuffles the samples with a ChaCha8 generator seeded by `seed` and returns the
    /// first `round(train_fraction * len)` as training data and the rest as checking data.
    pub fn split(&self, train_fraction: f64, seed: u64) -> Result<(Samples, Samples)> {
        let (train, check) = self.split_indices(train_fraction, seed)?;
        Ok((self.subset(&train), self.subset(&check)))
    }

    /// The sample indices of [`Samples::split`]: training indices, then checking ones.
    pub fn split_indices(
        &self,
        train_fraction: f64,
        seed: u64,
    ) -> Result<(Vec<usize>, Vec<usize>)> {
        if !(train_fraction > 0.0 && train_fraction <= 1.0) {
            return Err(AnfisError::Data(format!(
                "the training fraction must be in (0, 1], got {train_fraction}"
            )));
        }
        let n_train = (train_fraction * self.len() as f64).round() as usize;
        if n_train == 0 {
            return Err(AnfisError::Data(format!(
                "a training fraction of {train_fraction} of {} samples leaves no training data",
                self.len()
            )));
        }
        let mut idx: Vec<usize> = (0..self.len()).collect();
        idx.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        let check = idx.split_off(n_train);
        Ok((idx, check))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Table> {
        crate::io::parse_csv(text)
            .map(Table::from)
            .map_err(|e| AnfisError::Data(e.to_string()))
    }

    #[test]
    fn reads_header_and_rows() {
        let t = parse("fy, fz ,\"C\"\n1,2,3\n\n4.5,-6e-1,7\n").unwrap();
        assert_eq!(t.columns, vec!["fy", "fz", "C"]);
        assert_eq!(
            t.rows().collect::<Vec<_>>(),
            vec![&[1.0, 2.0, 3.0], &[4.5, -0.6, 7.0]]
        );
        let (names, s) = t.samples(None, "C").unwrap();
        assert_eq!(names, vec!["fy", "fz"]);
        assert_eq!(s.x, vec![1.0, 2.0, 4.5, -0.6]);
        assert_eq!(s.y, vec![3.0, 7.0]);
        let (names, s) = t.samples(Some(&["fz".to_string()]), "fy").unwrap();
        assert_eq!(names, vec!["fz"]);
        assert_eq!(s.x, vec![2.0, -0.6]);
        assert_eq!(s.ranges(), vec![(-0.6, 2.0)]);
    }

    #[test]
    fn rejects_bad_files() {
        assert!(parse("").is_err());
        assert!(parse("a,a\n1,2\n").is_err());
        assert!(parse("a,b\n1\n").is_err());
        let e = parse("a,b\n1,x\n").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("`b`"), "{e}");
        assert!(parse("a,b\n1,nan\n").is_err());
        let t = parse("a,b\n1,2\n").unwrap();
        assert!(t.samples(None, "c").is_err());
        assert!(t.samples(Some(&["b".to_string()]), "b").is_err());
    }

    #[test]
    fn split_is_a_seeded_partition() {
        let n = 50;
        let s = Samples::new(1, (0..n).map(f64::from).collect(), vec![0.0; n as usize]).unwrap();
        let (a, b) = s.split(0.8, 7).unwrap();
        assert_eq!((a.len(), b.len()), (40, 10));
        let mut all: Vec<f64> = a.x.iter().chain(&b.x).copied().collect();
        assert_ne!(all, s.x, "the split shuffles");
        all.sort_by(f64::total_cmp);
        assert_eq!(all, s.x, "every sample lands in exactly one part");
        assert_eq!(s.split(0.8, 7).unwrap(), (a.clone(), b));
        assert_ne!(s.split(0.8, 8).unwrap().0, a);
        assert!(s.split(0.0, 1).is_err());
        assert!(s.split(1.5, 1).is_err());
        assert_eq!(s.split(1.0, 1).unwrap().1.len(), 0);
    }
}
