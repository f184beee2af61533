//! The ANFIS model itself: inputs with their membership functions, Takagi–Sugeno rules,
//! its construction from data, its flat parameter vectors and its JSON form.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::data::Samples;
use super::error::{AnfisError, Result};
use super::membership::{MembershipFn, MfKind};
use super::rules::{RuleKind, antecedents};

/// The JSON format identifier written into every saved system.
pub const FORMAT: &str = "kanesim-anfis-1";

/// Order of the Takagi–Sugeno consequents.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Order {
    /// Constant consequents `z_i = r_i`.
    Zero,
    /// Linear consequents `z_i = p_i x + q_i y + ... + r_i` (equations 8a–8c).
    First,
}

/// One input of the system: its name, the data range it was built on and its
/// membership functions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Input {
    /// Column name of the input.
    pub name: String,
    /// `[min, max]` of the training data; sets the scale of the parameter constraints.
    pub range: [f64; 2],
    /// The input's membership functions.
    pub mfs: Vec<MembershipFn>,
}

/// One fuzzy if-then rule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    /// For each input, the index of the membership function this rule uses.
    pub antecedent: Vec<usize>,
    /// Consequent coefficients: `[p_1, ..., p_n, r]` (first order) or `[r]` (zero order).
    pub consequent: Vec<f64>,
}

/// The structure of a system to build from data.
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    /// Number of membership functions for each input.
    pub mfs: Vec<usize>,
    /// The shape of every membership function.
    pub mf_kind: MfKind,
    /// How rules are formed.
    pub rules: RuleKind,
    /// Consequent order.
    pub order: Order,
}

/// A first- or zero-order Takagi–Sugeno ANFIS with product T-norm, normalised firing
/// strengths and weighted-average output (the paper's §6, equations 3–9).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Anfis {
    /// Always [`FORMAT`]; identifies the JSON layout.
    pub format: String,
    /// The inputs, in the order a sample lists them.
    pub inputs: Vec<Input>,
    /// Name of the output.
    pub output: String,
    /// Consequent order.
    pub order: Order,
    /// How the rules were formed (informative; the rules themselves are explicit).
    pub rule_kind: RuleKind,
    /// The rules.
    pub rules: Vec<Rule>,
}

impl Anfis {
    /// An untrained system: membership functions placed on the data's ranges as MATLAB's
    /// grid partition does, rules formed by `structure.rules`, consequents zero.
    pub fn initial(
        structure: &Structure,
        input_names: &[String],
        output: &str,
        data: &Samples,
    ) -> Result<Anfis> {
        let n = input_names.len();
        if n != data.n_inputs {
            return Err(AnfisError::Model(format!(
                "{} input names for data with {} inputs",
                n, data.n_inputs
            )));
        }
        if data.is_empty() {
            return Err(AnfisError::Data("no training samples".into()));
        }
        let mfs = match structure.mfs.len() {
            1 => vec![structure.mfs[0]; n],
            m if m == n => structure.mfs.clone(),
            m => {
                return Err(AnfisError::Model(format!(
                    "{m} membership-function counts for {n} inputs"
                )));
            }
        };
        let inputs = input_names
            .iter()
            .zip(data.ranges())
            .zip(&mfs)
            .map(|((name, (lo, hi)), &count)| {
                let mfs = MembershipFn::grid(structure.mf_kind, count, lo, hi)
                    .map_err(|e| AnfisError::Model(format!("input '{name}': {}", e.message())))?;
                Ok(Input {
                    name: name.clone(),
                    range: [lo, hi],
                    mfs,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let width = consequent_width(structure.order, n);
        let rules = antecedents(structure.rules, &mfs)?
            .into_iter()
            .map(|antecedent| Rule {
                antecedent,
                consequent: vec![0.0; width],
            })
            .collect();
        Ok(Anfis {
            format: FORMAT.to_string(),
            inputs,
            output: output.to_string(),
            order: structure.order,
            rule_kind: structure.rules,
            rules,
        })
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Names of the inputs.
    pub fn input_names(&self) -> Vec<String> {
        self.inputs.iter().map(|i| i.name.clone()).collect()
    }

    /// Number of consequent coefficients per rule (`n + 1` or 1).
    pub fn consequent_width(&self) -> usize {
        consequent_width(self.order, self.n_inputs())
    }

    /// Checks every invariant: format, parameter counts and validity, rule indices.
    pub fn validate(&self) -> Result<()> {
        if self.format != FORMAT {
            return Err(AnfisError::Model(format!(
                "unknown format '{}' (expected '{FORMAT}')",
                self.format
            )));
        }
        if self.inputs.is_empty() || self.rules.is_empty() {
            return Err(AnfisError::Model("a system needs inputs and rules".into()));
        }
        for input in &self.inputs {
            if input.mfs.is_empty() {
                return Err(AnfisError::Model(format!(
                    "input '{}' has no membership functions",
                    input.name
                )));
            }
            for mf in &input.mfs {
                mf.validate().map_err(|e| {
                    AnfisError::Model(format!("input '{}': {}", input.name, e.message()))
                })?;
            }
        }
        let width = self.consequent_width();
        for (r, rule) in self.rules.iter().enumerate() {
            let ok_ante = rule.antecedent.len() == self.n_inputs()
                && rule
                    .antecedent
                    .iter()
                    .zip(&self.inputs)
                    .all(|(&k, input)| k < input.mfs.len());
            if !ok_ante {
                return Err(AnfisError::Model(format!(
                    "rule {} has an invalid antecedent {:?}",
                    r + 1,
                    rule.antecedent
                )));
            }
            if rule.consequent.len() != width || rule.consequent.iter().any(|v| !v.is_finite()) {
                return Err(AnfisError::Model(format!(
                    "rule {} needs {width} finite consequent coefficients, got {:?}",
                    r + 1,
                    rule.consequent
                )));
            }
        }
        Ok(())
    }

    /// All premise (membership-function) parameters, input by input, function by function.
    pub fn premise_params(&self) -> Vec<f64> {
        self.inputs
            .iter()
            .flat_map(|i| i.mfs.iter().flat_map(|m| m.params.iter().copied()))
            .collect()
    }

    /// Replaces the premise parameters (same order as [`Anfis::premise_params`]).
    pub fn set_premise_params(&mut self, values: &[f64]) {
        let mut it = values.iter();
        for mf in self.inputs.iter_mut().flat_map(|i| i.mfs.iter_mut()) {
            for p in mf.params.iter_mut() {
                if let Some(&v) = it.next() {
                    *p = v;
                }
            }
        }
    }

    /// All consequent coefficients, rule by rule.
    pub fn consequent_params(&self) -> Vec<f64> {
        self.rules
            .iter()
            .flat_map(|r| r.consequent.iter().copied())
            .collect()
    }

    /// Replaces the consequent coefficients (same order as [`Anfis::consequent_params`]).
    pub fn set_consequent_params(&mut self, values: &[f64]) {
        let width = self.consequent_width();
        for (rule, chunk) in self.rules.iter_mut().zip(values.chunks(width)) {
            rule.consequent.copy_from_slice(chunk);
        }
    }

    /// Restores the premise constraints (gbell `a > 0`, `b > 0`; Gaussian `sigma > 0`;
    /// ordered triangle and trapezoid corners). Returns how many functions were changed.
    pub fn project(&mut self) -> usize {
        let mut count = 0;
        for input in &mut self.inputs {
            let scale = input.range[1] - input.range[0];
            for mf in &mut input.mfs {
                count += usize::from(mf.project(scale));
            }
        }
        count
    }

    /// The system as pretty-printed JSON; floats are written so they read back exactly.
    pub fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string_pretty(self)?)
    }

    /// Reads a system from JSON and validates it.
    pub fn from_json(text: &str) -> Result<Anfis> {
        let model: Anfis = serde_json::from_str(text)?;
        model.validate()?;
        Ok(model)
    }

    /// Writes the system as JSON to `path` atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        let mut text = self.to_json()?;
        text.push('\n');
        crate::io::write_atomic(path, text.as_bytes()).map_err(|source| AnfisError::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Reads a system from the JSON file `path` (at most [`MAX_FIS_BYTES`]).
    pub fn load(path: &Path) -> Result<Anfis> {
        use crate::io::bounded::{BoundedReadError, read_within};
        let text = read_within(path, MAX_FIS_BYTES).map_err(|e| match e {
            BoundedReadError::Io(source) => AnfisError::Io {
                path: path.to_path_buf(),
                source,
            },
            BoundedReadError::TooLarge { limit } => AnfisError::Model(format!(
                "{}: larger than the {} MiB a system file may be",
                path.display(),
                limit >> 20
            )),
        })?;
        Anfis::from_json(&text)
            .map_err(|e| AnfisError::Model(format!("{}: {}", path.display(), e.message())))
    }
}

/// The largest system file read (16 MiB; a system of 10,000 rules, the most training
/// makes, is a few megabytes).
pub const MAX_FIS_BYTES: u64 = 16 << 20;

/// Coefficients per rule for `order` with `n` inputs.
fn consequent_width(order: Order, n: usize) -> usize {
    match order {
        Order::Zero => 1,
        Order::First => n + 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn awkward_system() -> Anfis {
        let x: Vec<f64> = vec![0.1, -3.0, 0.7, 2.0, 1.0 / 3.0, 5.5];
        let data = Samples::new(2, x, vec![0.0; 3]).unwrap();
        let s = Structure {
            mfs: vec![3, 2],
            mf_kind: MfKind::Gbell,
            rules: RuleKind::Grid,
            order: Order::First,
        };
        let mut m = Anfis::initial(&s, &["fy".into(), "fz".into()], "C", &data).unwrap();
        // values that need all 17 significant digits, subnormals and extremes
        let c: Vec<f64> = (0..m.consequent_params().len())
            .map(|i| match i % 5 {
                0 => (i as f64 + 1.0).sqrt() * std::f64::consts::PI,
                1 => -1.0 / (i as f64 + 3.0),
                2 => 5e-324 * (i as f64),
                3 => 1.7976931348623157e308 / (i as f64 + 1.0),
                _ => 0.1 + 0.2,
            })
            .collect();
        m.set_consequent_params(&c);
        let mut p = m.premise_params();
        for (i, v) in p.iter_mut().enumerate() {
            *v += (i as f64).exp().fract() * 1e-3;
        }
        m.set_premise_params(&p);
        m
    }

    #[test]
    fn json_round_trip_is_bit_identical() {
        let m = awkward_system();
        let text = m.to_json().unwrap();
        let back = Anfis::from_json(&text).unwrap();
        let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
        assert_eq!(bits(back.premise_params()), bits(m.premise_params()));
        assert_eq!(bits(back.consequent_params()), bits(m.consequent_params()));
        assert_eq!(back, m);
        assert_eq!(back.to_json().unwrap(), text);
    }

    #[test]
    fn loading_rejects_inconsistent_systems() {
        let m = awkward_system();
        let mut bad = m.clone();
        bad.rules[0].antecedent[1] = 7;
        assert!(Anfis::from_json(&bad.to_json().unwrap()).is_err());
        let mut bad = m.clone();
        bad.rules[2].consequent.pop();
        assert!(Anfis::from_json(&bad.to_json().unwrap()).is_err());
        let mut bad = m.clone();
        bad.inputs[0].mfs[1].params[0] = -1.0;
        assert!(Anfis::from_json(&bad.to_json().unwrap()).is_err());
        let mut bad = m;
        bad.format = "other".into();
        assert!(Anfis::from_json(&bad.to_json().unwrap()).is_err());
        assert!(Anfis::from_json("{").is_err());
    }

    #[test]
    fn initial_system_has_the_requested_structure() {
        let m = awkward_system();
        assert_eq!(m.rules.len(), 6);
        assert_eq!(m.premise_params().len(), 5 * 3);
        assert_eq!(m.consequent_width(), 3);
        assert_eq!(m.inputs[1].range, [-3.0, 5.5]);
        let data = Samples::new(1, vec![0.0, 1.0], vec![0.0, 0.0]).unwrap();
        let s = Structure {
            mfs: vec![2, 2],
            mf_kind: MfKind::Gauss,
            rules: RuleKind::Grid,
            order: Order::Zero,
        };
        assert!(Anfis::initial(&s, &["x".into()], "y", &data).is_err());
    }
}
