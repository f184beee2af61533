//! Training: Jang's hybrid rule (consequents by least squares in the forward pass,
//! premise parameters by normalised gradient descent in the backward pass) or plain
//! backpropagation, with the adaptive step size, an error goal, checking data and the
//! best system kept.

use nalgebra::{DMatrix, DVector};

use super::data::Samples;
use super::error::{AnfisError, Result};
use super::gradient::{Gradient, sse_gradient};
use super::lse::least_squares;
use super::model::{Anfis, Order};
use super::stepsize::{DEFAULT_DECREASE, DEFAULT_INCREASE, DEFAULT_INITIAL, StepSchedule};

/// The learning algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Least squares for the consequents, gradient descent for the premises (Jang's hybrid).
    Hybrid,
    /// Gradient descent on every parameter.
    Backprop,
}

/// Training settings; [`Default`] gives MATLAB's.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainOptions {
    /// Maximum number of epochs.
    pub epochs: usize,
    /// Stop once the training RMSE is at or below this.
    pub goal: f64,
    /// Initial step size (length of the first parameter update).
    pub initial_step: f64,
    /// Step-size increase rate.
    pub step_increase: f64,
    /// Step-size decrease rate.
    pub step_decrease: f64,
    /// The learning algorithm.
    pub method: Method,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions {
            epochs: 10,
            goal: 0.0,
            initial_step: DEFAULT_INITIAL,
            step_increase: DEFAULT_INCREASE,
            step_decrease: DEFAULT_DECREASE,
            method: Method::Hybrid,
        }
    }
}

/// What happened in one epoch.
#[derive(Clone, Debug, PartialEq)]
pub struct EpochRecord {
    /// The epoch, counting from 1.
    pub epoch: usize,
    /// Training RMSE of the system as it stood in this epoch (after its least-squares step).
    pub train_rmse: f64,
    /// Checking RMSE of the same system, if checking data were given.
    pub check_rmse: Option<f64>,
    /// The step size used for this epoch's gradient update.
    pub step_size: f64,
    /// Number of membership functions whose constraints bound after this epoch's update.
    pub constrained: usize,
}

/// Why training stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The epoch limit was reached.
    EpochLimit,
    /// The training RMSE reached the goal.
    GoalReached,
    /// The gradient vanished: no descent direction is left.
    ZeroGradient,
}

/// The history of a training run.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainReport {
    /// One record per epoch run.
    pub epochs: Vec<EpochRecord>,
    /// The epoch (from 1) whose system was kept: least checking error, or least training
    /// error without checking data.
    pub best_epoch: usize,
    /// Why training stopped.
    pub stop: StopReason,
}

/// Trains `model` on `train`; on return `model` is the best system seen (see
/// [`TrainReport::best_epoch`]). `on_epoch` is called after every epoch.
pub fn train(
    model: &mut Anfis,
    train: &Samples,
    check: Option<&Samples>,
    opts: &TrainOptions,
    mut on_epoch: impl FnMut(&EpochRecord),
) -> Result<TrainReport> {
    check_training(model, train, opts)?;
    let check = check.filter(|c| !c.is_empty());
    let mut schedule = StepSchedule::new(opts.initial_step, opts.step_increase, opts.step_decrease);
    // Grown as epochs run (an early stop keeps it short; nothing sized by `epochs`).
    let mut records = Vec::new();
    let mut best = model.clone();
    let mut best_err = f64::INFINITY;
    let mut best_epoch = 1;
    let mut stop = StopReason::EpochLimit;
    let n = train.len() as f64;

    for epoch in 1..=opts.epochs {
        if opts.method == Method::Hybrid {
            solve_consequents(model, train)?;
        }
        let grad = sse_gradient(model, train, opts.method == Method::Backprop)?;
        let train_rmse = (grad.sse / n).sqrt();
        let check_rmse = check.map(|c| model.rmse(c)).transpose()?;
        let judged = check_rmse.unwrap_or(train_rmse);
        if judged < best_err {
            best_err = judged;
            best_epoch = epoch;
            best.clone_from(model);
        }
        let step = schedule.size();
        let mut record = EpochRecord {
            epoch,
            train_rmse,
            check_rmse,
            step_size: step,
            constrained: 0,
        };
        if train_rmse <= opts.goal {
            stop = StopReason::GoalReached;
        } else if epoch < opts.epochs {
            match gradient_step(model, &grad, step) {
                Some(constrained) => {
                    record.constrained = constrained;
                    schedule.observe(train_rmse);
                }
                None => stop = StopReason::ZeroGradient,
            }
        }
        on_epoch(&record);
        records.push(record);
        if stop != StopReason::EpochLimit {
            break;
        }
    }
    *model = best;
    Ok(TrainReport {
        epochs: records,
        best_epoch,
        stop,
    })
}

/// The checks `train` makes before any work: a valid system, training data with its
/// number of inputs, at least one epoch, positive step rates and a non-negative goal.
fn check_training(model: &Anfis, train: &Samples, opts: &TrainOptions) -> Result<()> {
    model.validate()?;
    if train.is_empty() {
        return Err(AnfisError::Data("no training samples".into()));
    }
    if train.n_inputs != model.n_inputs() {
        return Err(AnfisError::Data(format!(
            "training data has {} inputs, the system {}",
            train.n_inputs,
            model.n_inputs()
        )));
    }
    if opts.epochs == 0 {
        return Err(AnfisError::Model("at least one epoch is needed".into()));
    }
    let ok_rate = |v: f64| v.is_finite() && v > 0.0;
    let rates_ok =
        ok_rate(opts.initial_step) && ok_rate(opts.step_increase) && ok_rate(opts.step_decrease);
    if !rates_ok || opts.goal.is_nan() || opts.goal < 0.0 {
        return Err(AnfisError::Model(
            "the step size and its rates must be positive, the goal non-negative".into(),
        ));
    }
    Ok(())
}

/// One normalised gradient step of length `step` on every trained parameter, then the
/// premise parameters projected back into their valid ranges: the number of them the
/// projection moved, or `None` when the gradient is zero or not finite (no step taken).
fn gradient_step(model: &mut Anfis, grad: &Gradient, step: f64) -> Option<usize> {
    let norm = grad
        .premise
        .iter()
        .chain(&grad.consequent)
        .map(|g| g * g)
        .sum::<f64>()
        .sqrt();
    if !norm.is_finite() || norm <= 0.0 {
        return None;
    }
    let scale = step / norm;
    let p: Vec<f64> = model
        .premise_params()
        .iter()
        .zip(&grad.premise)
        .map(|(v, g)| v - scale * g)
        .collect();
    model.set_premise_params(&p);
    if !grad.consequent.is_empty() {
        let c: Vec<f64> = model
            .consequent_params()
            .iter()
            .zip(&grad.consequent)
            .map(|(v, g)| v - scale * g)
            .collect();
        model.set_consequent_params(&c);
    }
    Some(model.project())
}

/// The least-squares half of the hybrid rule: with the premise fixed the output is linear
/// in the consequents, `o = sum_r w_bar_r (p_r . x + r_r)`; solve for all of them at once.
pub fn solve_consequents(model: &mut Anfis, data: &Samples) -> Result<()> {
    let n = model.n_inputs();
    let width = model.consequent_width();
    let n_rules = model.rules.len();
    let offsets = model.mf_offsets();
    let mut mu = vec![0.0; offsets[n]];
    let mut w = vec![0.0; n_rules];
    let mut a = DMatrix::<f64>::zeros(data.len(), n_rules * width);
    for i in 0..data.len() {
        let x = data.input(i);
        let total = model.fire_into(x, &offsets, &mut mu, &mut w);
        if total.is_nan() || total <= 0.0 {
            return Err(AnfisError::NoRuleFires { sample: i });
        }
        for (r, &wr) in w.iter().enumerate() {
            let wb = wr / total;
            let col = r * width;
            match model.order {
                Order::Zero => a[(i, col)] = wb,
                Order::First => {
                    for (j, &xj) in x.iter().enumerate() {
                        a[(i, col + j)] = wb * xj;
                    }
                    a[(i, col + n)] = wb;
                }
            }
        }
    }
    let b = DVector::from_column_slice(&data.y);
    let theta = least_squares(a, &b)?;
    model.set_consequent_params(theta.as_slice());
    Ok(())
}
