//! Which series drives which signal or input, checked against the model once, and the
//! writing of the slots before each evaluation.

use std::sync::Arc;

use modeldsl::{CoordKind, Expr, Model};

use super::Series;

/// A series driving one of a model's signals: its value, rate and acceleration slots all
/// follow the series' interpolant.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalBinding {
    /// Index into [`Model::signals`].
    pub signal: usize,
    /// The samples.
    pub series: Arc<Series>,
}

/// A series driving an ordinary input (declared with `input`): only its value follows
/// the series (the interpolant, not piecewise-constant steps). An input that a driven
/// coordinate's expression uses cannot be bound — the coordinate's rate would miss the
/// input's derivative; declare it as a `signal` instead.
#[derive(Clone, Debug, PartialEq)]
pub struct InputBinding {
    /// Index into [`Model::inputs`] (not one of a signal's slots).
    pub input: usize,
    /// The samples.
    pub series: Arc<Series>,
}

/// A binding of either kind, as [`bind`] resolves a name.
#[derive(Clone, Debug, PartialEq)]
pub enum Binding {
    /// The name is a signal's.
    Signal(SignalBinding),
    /// The name is an ordinary input's.
    Input(InputBinding),
}

/// Why a series cannot drive what it was bound to.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BindError {
    /// The name is not a signal or an input of the model.
    #[error("`{name}` is not a signal or an input of model `{model}`")]
    Unknown {
        /// The name.
        name: String,
        /// The model's name.
        model: String,
    },
    /// The name is a signal's rate or acceleration slot.
    #[error(
        "`{name}` is a time derivative of signal `{signal}`: bind `{signal}` itself; its rate and acceleration follow from its series"
    )]
    Slot {
        /// The slot's name.
        name: String,
        /// The signal's name.
        signal: String,
    },
    /// An ordinary input used by a driven coordinate's expression.
    #[error(
        "input `{name}` is used by the driven coordinate `{coord}`, whose rate and acceleration would miss the input's derivatives: declare it as `signal {name}` to drive it with a series"
    )]
    Driven {
        /// The input's name.
        name: String,
        /// The driven coordinate's name.
        coord: String,
    },
    /// Two series for the same signal or input.
    #[error("{what} is bound twice")]
    Twice {
        /// `signal `y`` or `input `c``.
        what: String,
    },
    /// An index beyond the model's signals or inputs.
    #[error("there is no {what} {index} in model `{model}`")]
    Index {
        /// `signal` or `input`.
        what: &'static str,
        /// The index.
        index: usize,
        /// The model's name.
        model: String,
    },
}

/// Why a bound series could not give its values at a time ([`Drive::apply`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{what}: {source}")]
pub struct DriveError {
    /// The signal or input driven (`signal `y``, `input `c``).
    pub what: String,
    /// The series' failure (a time outside its range).
    #[source]
    pub source: super::SeriesError,
}

/// What a name can be bound to: a signal or an ordinary input, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Index into [`Model::signals`].
    Signal(usize),
    /// Index into [`Model::inputs`].
    Input(usize),
}

impl Target {
    /// Resolves `name` — a signal or an ordinary input of `model` — with the checks of
    /// [`Drive::new`] (before any series is read).
    pub fn resolve(model: &Model, name: &str) -> Result<Target, BindError> {
        let target = if let Some(signal) = model.signal_index(name) {
            Target::Signal(signal)
        } else if let Some(input) = model.input_index(name) {
            Target::Input(input)
        } else {
            return Err(BindError::Unknown {
                name: name.to_string(),
                model: model.name.clone(),
            });
        };
        if let Target::Input(input) = target {
            check_input(model, input)?;
        }
        Ok(target)
    }

    /// The binding of `series` to this target.
    pub fn with(self, series: Arc<Series>) -> Binding {
        match self {
            Target::Signal(signal) => Binding::Signal(SignalBinding { signal, series }),
            Target::Input(input) => Binding::Input(InputBinding { input, series }),
        }
    }
}

/// Resolves `name` — a signal or an ordinary input of `model` — to a binding of `series`
/// ([`Target::resolve`], then [`Target::with`]).
pub fn bind(model: &Model, name: &str, series: Arc<Series>) -> Result<Binding, BindError> {
    Target::resolve(model, name).map(|t| t.with(series))
}

/// An ordinary input may be bound unless it is a signal's slot or a driven expression
/// uses it.
fn check_input(model: &Model, input: usize) -> Result<(), BindError> {
    let inp = &model.inputs[input];
    if let Some(slot) = inp.signal {
        return Err(BindError::Slot {
            name: inp.name.clone(),
            signal: model.signals[slot.signal].name.clone(),
        });
    }
    match driven_user(model, input) {
        Some(coord) => Err(BindError::Driven {
            name: inp.name.clone(),
            coord,
        }),
        None => Ok(()),
    }
}

/// One bound series and the inputs it writes: value, rate, acceleration (`None` where
/// nothing is written).
#[derive(Clone, Debug)]
struct Entry {
    /// `signal `y`` or `input `c``, for messages.
    what: String,
    series: Arc<Series>,
    slots: [Option<usize>; 3],
}

/// Bindings checked against a model, ready to write the inputs at any time. The default
/// drives nothing.
#[derive(Clone, Debug, Default)]
pub struct Drive {
    entries: Vec<Entry>,
}

impl Drive {
    /// Checks `signals` and `inputs` against `model` (indices in range, nothing bound
    /// twice, no signal slot bound as an input, no input of a driven expression bound).
    pub fn new(
        model: &Model,
        signals: &[SignalBinding],
        inputs: &[InputBinding],
    ) -> Result<Drive, BindError> {
        let mut entries: Vec<Entry> = Vec::new();
        let index_error = |what, index| BindError::Index {
            what,
            index,
            model: model.name.clone(),
        };
        for b in signals {
            let s = model
                .signals
                .get(b.signal)
                .ok_or_else(|| index_error("signal", b.signal))?;
            entries.push(Entry {
                what: format!("signal `{}`", s.name),
                series: b.series.clone(),
                slots: s.inputs.map(Some),
            });
        }
        for b in inputs {
            let input = model
                .inputs
                .get(b.input)
                .ok_or_else(|| index_error("input", b.input))?;
            check_input(model, b.input)?;
            entries.push(Entry {
                what: format!("input `{}`", input.name),
                series: b.series.clone(),
                slots: [Some(b.input), None, None],
            });
        }
        for (k, e) in entries.iter().enumerate() {
            if entries[..k].iter().any(|f| f.slots[0] == e.slots[0]) {
                return Err(BindError::Twice {
                    what: e.what.clone(),
                });
            }
        }
        Ok(Drive { entries })
    }

    /// True if nothing is bound.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Writes every bound slot of `inputs` (a model's input values) at time `t`; the error
    /// names the signal or input and the series' range.
    pub fn apply(&self, t: f64, inputs: &mut [f64]) -> Result<(), DriveError> {
        for e in &self.entries {
            let v = e.series.eval(t).map_err(|source| DriveError {
                what: e.what.clone(),
                source,
            })?;
            for (slot, v) in e.slots.iter().zip(v) {
                if let Some(i) = slot {
                    inputs[*i] = v;
                }
            }
        }
        Ok(())
    }

    /// Copies back from `saved` the inputs this drive writes (to undo a run's writes).
    pub fn restore(&self, saved: &[f64], inputs: &mut [f64]) {
        for i in self.entries.iter().flat_map(|e| e.slots.iter().flatten()) {
            inputs[*i] = saved[*i];
        }
    }

    /// The breakpoints of a run over `(t0, t_end)`: `switch_times` (strictly increasing)
    /// and the sample times of every bound series, where its interpolant changes from one
    /// polynomial to the next, merged in increasing order. Just `switch_times` when nothing
    /// is bound.
    pub fn breakpoints(&self, t0: f64, t_end: f64, switch_times: &[f64]) -> Vec<f64> {
        let mut all = switch_times.to_vec();
        for e in &self.entries {
            all.extend(e.series.times().iter().filter(|&&t| t > t0 && t < t_end));
        }
        if !self.entries.is_empty() {
            all.sort_by(f64::total_cmp);
            all.dedup();
        }
        all
    }

    /// Checks that every series covers `[t0, t_end]`; the error names the first signal or
    /// input that does not, the time it misses and its range.
    pub fn check_span(&self, t0: f64, t_end: f64) -> Result<(), (f64, String)> {
        for e in &self.entries {
            for t in [t0, t_end] {
                if let Err(err) = e.series.eval(t) {
                    return Err((t, format!("{}: {err}", e.what)));
                }
            }
        }
        Ok(())
    }
}

/// The first driven coordinate whose expression uses input `input`.
fn driven_user(model: &Model, input: usize) -> Option<String> {
    model.coords.iter().find_map(|c| match &c.kind {
        CoordKind::Driven(e) if uses_input(e, input) => Some(c.name.clone()),
        _ => None,
    })
}

fn uses_input(e: &Expr, input: usize) -> bool {
    match e {
        Expr::Input(i) => *i == input,
        Expr::Neg(a) => uses_input(a, input),
        Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) | Expr::Pow(a, b) => {
            uses_input(a, input) || uses_input(b, input)
        }
        Expr::Call(_, args) => args.iter().any(|a| uses_input(a, input)),
        Expr::Num(_)
        | Expr::Pi
        | Expr::Time
        | Expr::Param(_)
        | Expr::Coord(_)
        | Expr::Speed(_)
        | Expr::Kin { .. } => false,
    }
}
