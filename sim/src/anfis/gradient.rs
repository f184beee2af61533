//! The backward pass: the squared error `E = sum (y - o)^2` over a data set and its
//! derivatives with respect to every premise parameter and (optionally) every
//! consequent coefficient, by the chain rule through layers 5 to 1.

use super::data::Samples;
use super::error::{AnfisError, Result};
use super::forward::rule_output;
use super::model::{Anfis, Order};

/// The error of a system on a data set and its gradient.
#[derive(Clone, Debug, PartialEq)]
pub struct Gradient {
    /// Sum of squared errors `E`.
    pub sse: f64,
    /// `dE/d` premise parameter, in [`Anfis::premise_params`] order.
    pub premise: Vec<f64>,
    /// `dE/d` consequent coefficient, in [`Anfis::consequent_params`] order; empty unless
    /// requested.
    pub consequent: Vec<f64>,
}

/// `E` and its gradient on `data`; the consequent part only when `consequent` is true.
pub fn sse_gradient(model: &Anfis, data: &Samples, consequent: bool) -> Result<Gradient> {
    let n = model.n_inputs();
    if data.n_inputs != n {
        return Err(AnfisError::Data(format!(
            "data has {} inputs, the system {n}",
            data.n_inputs
        )));
    }
    let offsets = model.mf_offsets();
    let n_mf = offsets[n];
    let p_off = premise_offsets(model);
    let total = p_off[n_mf];
    let n_rules = model.rules.len();
    let width = model.consequent_width();

    let mut premise = vec![0.0; total];
    let mut cons = vec![0.0; if consequent { n_rules * width } else { 0 }];
    let mut mu = vec![0.0; n_mf];
    let mut dmu = vec![0.0; total]; // d mu / d own parameters
    let mut de_dmu = vec![0.0; n_mf];
    let mut w = vec![0.0; n_rules];
    let mut z = vec![0.0; n_rules];
    let mut prefix = vec![0.0; n + 1];
    let mut sse = 0.0;

    for i in 0..data.len() {
        let x = data.input(i);
        let mut m = 0;
        for (j, input) in model.inputs.iter().enumerate() {
            for mf in &input.mfs {
                mu[m] = mf.eval_with_grad(x[j], &mut dmu[p_off[m]..p_off[m + 1]]);
                m += 1;
            }
        }
        let mut sum_w = 0.0;
        let mut num = 0.0;
        for (r, rule) in model.rules.iter().enumerate() {
            let wr = rule
                .antecedent
                .iter()
                .enumerate()
                .fold(1.0, |acc, (j, &k)| acc * mu[offsets[j] + k]);
            w[r] = wr;
            z[r] = rule_output(model.order, &rule.consequent, x);
            sum_w += wr;
            num += wr * z[r];
        }
        if sum_w.is_nan() || sum_w <= 0.0 {
            return Err(AnfisError::NoRuleFires { sample: i });
        }
        let out = num / sum_w;
        let e = data.y[i] - out;
        sse += e * e;
        let de_dout = -2.0 * e;

        de_dmu.fill(0.0);
        for (r, rule) in model.rules.iter().enumerate() {
            // dE/dw_r = dE/do * (z_r - o) / sum_w
            let de_dw = de_dout * (z[r] - out) / sum_w;
            // d w_r / d mu_j = product of the other inputs' degrees (prefix * suffix)
            prefix[0] = 1.0;
            for (j, &k) in rule.antecedent.iter().enumerate() {
                prefix[j + 1] = prefix[j] * mu[offsets[j] + k];
            }
            let mut suffix = 1.0;
            for (j, &k) in rule.antecedent.iter().enumerate().rev() {
                de_dmu[offsets[j] + k] += de_dw * prefix[j] * suffix;
                suffix *= mu[offsets[j] + k];
            }
            if consequent {
                let g = de_dout * w[r] / sum_w;
                add_consequent_gradient(model.order, &mut cons[r * width..(r + 1) * width], g, x);
            }
        }
        for mfi in 0..n_mf {
            let d = de_dmu[mfi];
            if d != 0.0 {
                for p in p_off[mfi]..p_off[mfi + 1] {
                    premise[p] += d * dmu[p];
                }
            }
        }
    }
    Ok(Gradient {
        sse,
        premise,
        consequent: cons,
    })
}

/// Where each membership function's parameters start in the premise vector, in
/// [`Anfis::premise_params`] order, and (last) the vector's length.
fn premise_offsets(model: &Anfis) -> Vec<usize> {
    let mut p_off = Vec::new();
    let mut total = 0;
    for mf in model.inputs.iter().flat_map(|i| i.mfs.iter()) {
        p_off.push(total);
        total += mf.kind.param_count();
    }
    p_off.push(total);
    p_off
}

/// Adds `g` times the derivative of a rule's output with respect to its consequent
/// coefficients `c` at input `x`: 1 for a constant, `(x, 1)` for a first-order rule.
fn add_consequent_gradient(order: Order, c: &mut [f64], g: f64, x: &[f64]) {
    match order {
        Order::Zero => c[0] += g,
        Order::First => {
            let n = x.len();
            for (cj, &xj) in c[..n].iter_mut().zip(x) {
                *cj += g * xj;
            }
            c[n] += g;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::membership::MfKind;
    use super::super::model::Structure;
    use super::super::rules::RuleKind;
    use super::*;

    /// A 2-input data set with a smooth nonlinear target, not on any grid.
    fn data() -> Samples {
        let mut x = Vec::new();
        let mut y = Vec::new();
        for i in 0..37 {
            let a = -1.0 + 2.0 * ((i as f64 * 0.618_034) % 1.0);
            let b = 0.5 + 3.0 * ((i as f64 * 0.414_214) % 1.0);
            x.extend([a, b]);
            y.push((1.3 * a).sin() * b + 0.2 * b * b);
        }
        Samples::new(2, x, y).unwrap()
    }

    fn sse(m: &Anfis, d: &Samples) -> f64 {
        m.rmse(d).unwrap().powi(2) * d.len() as f64
    }

    /// Checks the analytic gradient against a fourth-order central difference for every
    /// premise and consequent parameter of a trained-looking system of `kind`.
    fn check(kind: MfKind, rules: RuleKind, order: Order) {
        let d = data();
        let s = Structure {
            mfs: vec![3],
            mf_kind: kind,
            rules,
            order,
        };
        let mut m = Anfis::initial(&s, &["a".into(), "b".into()], "y", &d).unwrap();
        // move away from the symmetric start so that no sample sits on a kink
        let p: Vec<f64> = m
            .premise_params()
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.011 * ((i % 3) as f64 + 1.0) * if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        m.set_premise_params(&p);
        m.project();
        let c: Vec<f64> = (0..m.consequent_params().len())
            .map(|i| ((i * 37 % 11) as f64 - 5.0) * 0.1)
            .collect();
        m.set_consequent_params(&c);

        let g = sse_gradient(&m, &d, true).unwrap();
        assert!((g.sse - sse(&m, &d)).abs() <= 1e-12 * g.sse);
        let check_one =
            |params: &[f64], set: &dyn Fn(&mut Anfis, &[f64]), analytic: &[f64], what: &str| {
                for i in 0..params.len() {
                    let h = 1e-4 * params[i].abs().max(1.0);
                    let at = |dp: f64| {
                        let mut q = params.to_vec();
                        q[i] += dp;
                        let mut mm = m.clone();
                        set(&mut mm, &q);
                        sse(&mm, &d)
                    };
                    let num = (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h);
                    let err = (analytic[i] - num).abs();
                    assert!(
                        err <= 1e-7 * num.abs() + 1e-9,
                        "{kind:?} {what} {i}: analytic {} numeric {num}",
                        analytic[i]
                    );
                }
            };
        check_one(
            &m.premise_params(),
            &|mm, q| mm.set_premise_params(q),
            &g.premise,
            "premise",
        );
        check_one(
            &c,
            &|mm, q| mm.set_consequent_params(q),
            &g.consequent,
            "consequent",
        );
    }

    #[test]
    fn gbell_network_gradient_matches_finite_differences() {
        check(MfKind::Gbell, RuleKind::Grid, Order::First);
        check(MfKind::Gbell, RuleKind::Paired, Order::Zero);
    }

    #[test]
    fn gauss_network_gradient_matches_finite_differences() {
        check(MfKind::Gauss, RuleKind::Grid, Order::First);
    }

    #[test]
    fn tri_network_gradient_matches_finite_differences() {
        check(MfKind::Tri, RuleKind::Grid, Order::First);
    }

    #[test]
    fn trap_network_gradient_matches_finite_differences() {
        check(MfKind::Trap, RuleKind::Grid, Order::Zero);
    }
}
