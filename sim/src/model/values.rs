//! Parameter, input and initial-state values of a loaded model, set by name.

use modeldsl::{CoordKind, Model};

/// The numbers a model runs with: parameters (derived ones kept up to date), inputs, and
/// the initial state `[q, u]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    /// Parameter values in model order (SI).
    pub params: Vec<f64>,
    /// Input values in model order (SI).
    pub inputs: Vec<f64>,
    /// Initial state: free coordinates (speed order), then speeds.
    pub initial: Vec<f64>,
    /// Parameters set explicitly (so a derived one is not recomputed over the user's value).
    explicit: Vec<bool>,
    /// Entries of `initial` set explicitly (so one whose `init` uses parameters is not
    /// recomputed over the user's value).
    explicit_initial: Vec<bool>,
}

impl Values {
    /// The model file's defaults.
    pub fn defaults(m: &Model) -> Values {
        let mut initial: Vec<f64> = m.speeds.iter().map(|s| m.coords[s.coord].init).collect();
        initial.extend(m.speeds.iter().map(|s| s.init));
        Values {
            params: m.params.iter().map(|p| p.value).collect(),
            inputs: m.inputs.iter().map(|p| p.value).collect(),
            explicit_initial: vec![false; initial.len()],
            initial,
            explicit: vec![false; m.params.len()],
        }
    }

    /// Writes these values into the checked model `m` (parameters, inputs, the initial
    /// values of free coordinates and speeds), so that a document printed from `m` shows
    /// the values the model runs with (`equations --set …`).
    pub fn write_into(&self, m: &mut Model) {
        for (p, v) in m.params.iter_mut().zip(&self.params) {
            p.value = *v;
        }
        for (i, v) in m.inputs.iter_mut().zip(&self.inputs) {
            i.value = *v;
        }
        let n = m.speeds.len();
        for k in 0..n {
            let c = m.speeds[k].coord;
            m.coords[c].init = self.initial[k];
            m.speeds[k].init = self.initial[n + k];
        }
    }

    /// Sets a parameter, input, or the initial value of a free coordinate or speed by
    /// name (SI units). Derived parameters and initial values whose `init` uses a changed
    /// parameter are recomputed unless they were set themselves.
    pub fn set(&mut self, m: &Model, name: &str, value: f64) -> Result<(), SetError> {
        if !value.is_finite() {
            return Err(SetError::NotFinite { name: name.into() });
        }
        if let Some(i) = m.param_index(name) {
            self.params[i] = value;
            self.explicit[i] = true;
            self.update_derived(m);
            return Ok(());
        }
        if let Some(i) = m.input_index(name) {
            self.inputs[i] = value;
            return Ok(());
        }
        let n = m.speeds.len();
        if let Some(i) = m.speed_index(name) {
            let dependent = m.speed_constraints.iter().map(|c| c.dependent);
            let determined = m.configuration_constraints.iter().map(|c| c.dependent);
            if dependent.chain(determined).any(|d| d == i) {
                return Err(SetError::DependentSpeed { name: name.into() });
            }
            self.initial[n + i] = value;
            self.explicit_initial[n + i] = true;
            return Ok(());
        }
        if let Some(j) = m.coord_index(name) {
            return match m.coords[j].kind {
                CoordKind::Free { speed } => {
                    self.initial[speed] = value;
                    self.explicit_initial[speed] = true;
                    Ok(())
                }
                _ => Err(SetError::NotFree { name: name.into() }),
            };
        }
        Err(SetError::Unknown {
            name: name.into(),
            model: m.name.clone(),
        })
    }

    /// Parses and applies a `NAME=VALUE` override.
    pub fn set_str(&mut self, m: &Model, assignment: &str) -> Result<(), SetError> {
        let (name, value) = assignment
            .split_once('=')
            .ok_or_else(|| SetError::NoEquals {
                assignment: assignment.into(),
            })?;
        let v: f64 = value.trim().parse().map_err(|_| SetError::NotANumber {
            assignment: assignment.into(),
            value: value.trim().into(),
        })?;
        self.set(m, name.trim(), v)
    }

    /// Whether parameter `i` was set explicitly (a derived one set so is no longer
    /// computed from the others).
    pub fn is_explicit(&self, i: usize) -> bool {
        self.explicit.get(i).copied().unwrap_or(false)
    }

    fn update_derived(&mut self, m: &Model) {
        for (i, p) in m.params.iter().enumerate() {
            let derived = p.expr.as_ref().filter(|_| !self.explicit[i]);
            if let Some(v) = derived.and_then(|e| modeldsl::eval_expr(e, &self.params)) {
                self.params[i] = v;
            }
        }
        let n = m.speeds.len();
        for (k, s) in m.speeds.iter().enumerate() {
            let exprs = [(k, &m.coords[s.coord].init_expr), (n + k, &s.init_expr)];
            for (slot, expr) in exprs {
                let follows = expr.as_ref().filter(|_| !self.explicit_initial[slot]);
                if let Some(v) = follows.and_then(|e| modeldsl::eval_expr(e, &self.params)) {
                    self.initial[slot] = v;
                }
            }
        }
    }
}

/// Why a value could not be set by name ([`Values::set`], [`Values::set_str`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetError {
    /// The value is NaN or infinite.
    #[error("the value for `{name}` must be a finite number")]
    NotFinite {
        /// The name set.
        name: String,
    },
    /// The coordinate is driven or dependent, so it has no initial value.
    #[error("`{name}` is a driven or dependent coordinate; it has no initial value to set")]
    NotFree {
        /// The coordinate.
        name: String,
    },
    /// The speed is dependent: a constraint gives its value.
    #[error("`{name}` is a dependent speed: its initial value follows from its constraint")]
    DependentSpeed {
        /// The speed.
        name: String,
    },
    /// The model has nothing of that name.
    #[error("`{name}` is not a parameter, input, coordinate or speed of model `{model}`")]
    Unknown {
        /// The name set.
        name: String,
        /// The model's name.
        model: String,
    },
    /// The assignment has no `=`.
    #[error("`--set {assignment}`: expected NAME=VALUE")]
    NoEquals {
        /// The assignment as given.
        assignment: String,
    },
    /// The value is not a number.
    #[error("`--set {assignment}`: `{value}` is not a number")]
    NotANumber {
        /// The assignment as given.
        assignment: String,
        /// The value part.
        value: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Model {
        let text = "model m\n\
            param v = 5\n\
            param r = 0.5\n\
            body wheel {\n  parent N\n  joint revolute y coord phi speed w\n  mass 1\n  inertia (1, 1, 1)\n}\n\
            init w = -v/r\n\
            init phi = 2*r\n";
        modeldsl::compile(text, "m.mdl").unwrap()
    }

    #[test]
    fn an_initial_value_written_with_parameters_follows_them_unless_set_itself() {
        let m = model();
        let mut v = Values::defaults(&m);
        assert_eq!(v.initial, vec![1.0, -10.0]);
        v.set(&m, "v", 8.0).unwrap();
        assert_eq!(v.initial, vec![1.0, -16.0]);
        v.set(&m, "r", 1.0).unwrap();
        assert_eq!(v.initial, vec![2.0, -8.0]);
        // Set itself, a value has the last word over its expression.
        v.set(&m, "w", 3.0).unwrap();
        v.set(&m, "v", 2.0).unwrap();
        assert_eq!(v.initial, vec![2.0, 3.0]);
    }
}
