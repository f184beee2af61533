//! Learning the reference table (the paper's §6): an ANFIS with two inputs `(f_y, f_z)`,
//! three generalised-bell membership functions each, nine grid rules and first-order
//! (linear, the paper's equations 8a–8c) consequents, trained on a seeded 80 % of the
//! cells and checked on the other 20 %; and the alternatives that say whether it is
//! needed: the same system learning `ln C`, a 5 × 5 grid, and plain table lookup.

use serde::{Deserialize, Serialize};

use crate::anfis::{Anfis, MfKind, Order, RuleKind, Samples, Structure, TrainOptions, train};
use crate::study::StudyError;

use super::table::Table;

/// How the systems are trained.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitSettings {
    /// Fraction of the cells used for training.
    pub train_fraction: f64,
    /// Seed of the shuffle that splits the cells.
    pub seed: u64,
    /// Training epochs (Jang's hybrid rule; the system of least checking error is kept).
    pub epochs: usize,
}

impl Default for FitSettings {
    /// 80/20 split with seed 2012, 100 epochs.
    fn default() -> Self {
        FitSettings {
            train_fraction: 0.8,
            seed: 2012,
            epochs: 100,
        }
    }
}

/// What a predictor learns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// The damping C itself (N s/m), as the paper does.
    Damping,
    /// Its logarithm `ln C` (the candidates are log-spaced); predictions are `exp`'d back.
    LogDamping,
}

/// One fitted predictor's figures, errors in N s/m on the damping itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// Identifier (`anfis_3x3`, `anfis_3x3_log_c`, `anfis_5x5`, `table_neighbours`).
    pub name: String,
    /// Membership functions per input (0 for table lookup).
    pub mfs_per_input: usize,
    /// Number of rules (0 for table lookup).
    pub rules: usize,
    /// `first` or `zero` order consequents (`none` for table lookup).
    pub order: String,
    /// What was learned.
    pub target: Target,
    /// RMSE on the training cells (N s/m).
    pub train_rmse: f64,
    /// RMSE on the checking cells (N s/m).
    pub check_rmse: f64,
    /// Number of training cells.
    pub n_train: usize,
    /// Number of checking cells.
    pub n_check: usize,
}

/// A fitted system and what it learned, so that it can run in the loop.
#[derive(Clone, Debug)]
pub struct Variant {
    /// Identifier, as in [`FitReport::name`].
    pub name: String,
    /// The system.
    pub fis: Anfis,
    /// What it learned: its predictions are C, or `ln C` to be exponentiated.
    pub target: Target,
}

impl Variant {
    /// The damping (N s/m) the system gives for the frequencies `(f_y, f_z)` (Hz);
    /// NaN when it cannot evaluate them.
    pub fn damping(&self, f_y: f64, f_z: f64) -> f64 {
        let v = self.fis.predict(&[f_y, f_z]).unwrap_or(f64::NAN);
        match self.target {
            Target::Damping => v,
            Target::LogDamping => v.exp(),
        }
    }
}

/// The controller the closed loop uses and the comparison of predictors.
#[derive(Clone, Debug)]
pub struct Learned {
    /// The paper's system: 3 MFs per input, 9 rules, first order, learning C.
    pub anfis: Anfis,
    /// Every fitted system, the paper's first (`anfis_3x3`, `anfis_3x3_log_c`,
    /// `anfis_5x5`).
    pub variants: Vec<Variant>,
    /// Every predictor's figures, the paper's first.
    pub reports: Vec<FitReport>,
}

/// The table's cells as samples `(f_y, f_z) -> C` (or `ln C`), row-major.
pub fn samples(table: &Table, target: Target) -> Result<Samples, StudyError> {
    let best = table.complete_best_c()?;
    let mut x = Vec::new();
    let mut y = Vec::new();
    for (i, fy) in table.f_y_hz.iter().enumerate() {
        for (j, fz) in table.f_z_hz.iter().enumerate() {
            x.extend([*fy, *fz]);
            y.push(match target {
                Target::Damping => best[i][j],
                Target::LogDamping => best[i][j].ln(),
            });
        }
    }
    Samples::new(2, x, y).map_err(|e| StudyError::Failed(e.message()))
}

/// Fits the paper's ANFIS and the alternatives on `table`.
pub fn fit(table: &Table, settings: &FitSettings) -> Result<Learned, StudyError> {
    let data = samples(table, Target::Damping)?;
    let (train_idx, check_idx) = data
        .split_indices(settings.train_fraction, settings.seed)
        .map_err(|e| e.message())?;
    let mut reports = Vec::new();
    let mut variants = Vec::new();
    for (name, mfs, target) in [
        ("anfis_3x3", 3, Target::Damping),
        ("anfis_3x3_log_c", 3, Target::LogDamping),
        ("anfis_5x5", 5, Target::Damping),
    ] {
        let (fis, report) = fit_anfis(table, name, mfs, target, &train_idx, &check_idx, settings)?;
        variants.push(Variant {
            name: name.into(),
            fis,
            target,
        });
        reports.push(report);
    }
    reports.push(neighbour_lookup(table, &data, &train_idx, &check_idx)?);
    Ok(Learned {
        anfis: variants[0].fis.clone(),
        variants,
        reports,
    })
}

fn fit_anfis(
    table: &Table,
    name: &str,
    mfs: usize,
    target: Target,
    train_idx: &[usize],
    check_idx: &[usize],
    settings: &FitSettings,
) -> Result<(Anfis, FitReport), StudyError> {
    let data = samples(table, target)?;
    let (trn, chk) = (data.subset(train_idx), data.subset(check_idx));
    let structure = Structure {
        mfs: vec![mfs, mfs],
        mf_kind: MfKind::Gbell,
        rules: RuleKind::Grid,
        order: Order::First,
    };
    let inputs = ["f_y".to_string(), "f_z".to_string()];
    let mut fis = Anfis::initial(&structure, &inputs, "C", &trn).map_err(|e| e.message())?;
    let opts = TrainOptions {
        epochs: settings.epochs,
        ..TrainOptions::default()
    };
    let check = (!chk.is_empty()).then_some(&chk);
    train(&mut fis, &trn, check, &opts, |_| {}).map_err(|e| format!("{name}: {}", e.message()))?;
    let damping = samples(table, Target::Damping)?;
    let predict = |x: &[f64]| {
        let v = fis.predict(x).unwrap_or(f64::NAN);
        match target {
            Target::Damping => v,
            Target::LogDamping => v.exp(),
        }
    };
    let report = FitReport {
        name: name.into(),
        mfs_per_input: mfs,
        rules: fis.rules.len(),
        order: "first".into(),
        target,
        train_rmse: rmse(&damping, train_idx, &predict),
        check_rmse: rmse(&damping, check_idx, &predict),
        n_train: train_idx.len(),
        n_check: check_idx.len(),
    };
    Ok((fis, report))
}

/// Root mean square of `predict(x) - y` over the samples at `idx` (0 when empty).
fn rmse(data: &Samples, idx: &[usize], predict: &dyn Fn(&[f64]) -> f64) -> f64 {
    if idx.is_empty() {
        return 0.0;
    }
    let sse: f64 = idx
        .iter()
        .map(|&i| (predict(data.input(i)) - data.y[i]).powi(2))
        .sum();
    (sse / idx.len() as f64).sqrt()
}

/// Table lookup judged fairly: each checking cell is predicted from the training cells
/// alone, as the mean of its grid neighbours (up, down, left, right) that are training
/// cells (widening to the next ring when none is); training cells predict themselves.
fn neighbour_lookup(
    table: &Table,
    data: &Samples,
    train_idx: &[usize],
    check_idx: &[usize],
) -> Result<FitReport, StudyError> {
    let (ny, nz) = (table.f_y_hz.len(), table.f_z_hz.len());
    let mut known = vec![false; ny * nz];
    for &c in train_idx {
        known[c] = true;
    }
    let predict_cell = |c: usize| -> f64 {
        if known[c] {
            return data.y[c];
        }
        let (i, j) = (c / nz, c % nz);
        for ring in 1..ny.max(nz) {
            let mut sum = 0.0;
            let mut n = 0;
            for (di, dj) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                let (a, b) = (i as i64 + di * ring as i64, j as i64 + dj * ring as i64);
                if a >= 0 && b >= 0 && (a as usize) < ny && (b as usize) < nz {
                    let k = a as usize * nz + b as usize;
                    if known[k] {
                        sum += data.y[k];
                        n += 1;
                    }
                }
            }
            if n > 0 {
                return sum / n as f64;
            }
        }
        f64::NAN
    };
    let err = |idx: &[usize]| {
        if idx.is_empty() {
            return 0.0;
        }
        let sse: f64 = idx
            .iter()
            .map(|&c| (predict_cell(c) - data.y[c]).powi(2))
            .sum();
        (sse / idx.len() as f64).sqrt()
    };
    Ok(FitReport {
        name: "table_neighbours".into(),
        mfs_per_input: 0,
        rules: 0,
        order: "none".into(),
        target: Target::Damping,
        train_rmse: err(train_idx),
        check_rmse: err(check_idx),
        n_train: train_idx.len(),
        n_check: check_idx.len(),
    })
}

/// Bilinear interpolation in the whole table at `(f_y, f_z)`, clamped to the grid.
pub fn table_lookup(table: &Table, best_c: &[Vec<f64>], f_y: f64, f_z: f64) -> f64 {
    let locate = |grid: &[f64], f: f64| -> (usize, f64) {
        if grid.len() < 2 {
            return (0, 0.0);
        }
        let f = f.clamp(grid[0], grid[grid.len() - 1]);
        let k = grid.partition_point(|&g| g <= f).clamp(1, grid.len() - 1) - 1;
        (k, (f - grid[k]) / (grid[k + 1] - grid[k]))
    };
    let (i, u) = locate(&table.f_y_hz, f_y);
    let (j, v) = locate(&table.f_z_hz, f_z);
    let at = |a: usize, b: usize| best_c[a.min(best_c.len() - 1)][b.min(best_c[0].len() - 1)];
    (1.0 - u) * (1.0 - v) * at(i, j)
        + u * (1.0 - v) * at(i + 1, j)
        + (1.0 - u) * v * at(i, j + 1)
        + u * v * at(i + 1, j + 1)
}
