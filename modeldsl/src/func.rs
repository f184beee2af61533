//! The built-in functions of the expression language and how they apply to numbers.
//!
//! Besides the smooth functions there are the branch functions `min`, `max`, `sign`
//! (with `sign(0) = 0`) and the conditional `if(l OP r, a, b)`, stored as
//! [`Func::If`] with the comparison `OP` and the four arguments `[l, r, a, b]`. Each
//! branch function has a switching function whose sign change switches its branch: the
//! argument of `sign` and `abs`, `a - b` of `min(a, b)` and `max(a, b)`, `l - r` of a
//! conditional.

use serde::{Deserialize, Serialize};

/// A comparison: the condition `l OP r` of a conditional.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Cmp {
    /// `l < r`
    Lt,
    /// `l <= r`
    Le,
    /// `l > r`
    Gt,
    /// `l >= r`
    Ge,
}

impl Cmp {
    /// The operator as written in the language (and in Rust).
    pub fn symbol(self) -> &'static str {
        match self {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Gt => ">",
            Cmp::Ge => ">=",
        }
    }

    /// Whether `l OP r` holds; false when either is NaN.
    pub fn holds(self, l: f64, r: f64) -> bool {
        match self {
            Cmp::Lt => l < r,
            Cmp::Le => l <= r,
            Cmp::Gt => l > r,
            Cmp::Ge => l >= r,
        }
    }
}

/// The sign of `x`: 1 for positive, -1 for negative, 0 for zero (either sign of zero),
/// NaN for NaN. Unlike [`f64::signum`], which gives 1 at 0.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        // zero (of either sign) and NaN are their own sign
        x
    }
}

/// A built-in function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Func {
    /// sine
    Sin,
    /// cosine
    Cos,
    /// tangent
    Tan,
    /// arc sine
    Asin,
    /// arc cosine
    Acos,
    /// arc tangent
    Atan,
    /// two-argument arc tangent `atan2(y, x)`
    Atan2,
    /// square root
    Sqrt,
    /// exponential
    Exp,
    /// natural logarithm
    Ln,
    /// absolute value
    Abs,
    /// the smaller of two values, `min(a, b)`
    Min,
    /// the larger of two values, `max(a, b)`
    Max,
    /// the sign, `sign(x)`: -1, 0 or 1 (see [`sign`])
    Sign,
    /// the conditional `if(l OP r, a, b)`: `a` where `l OP r` holds, else `b`. Its four
    /// arguments are `[l, r, a, b]`.
    If(Cmp),
}

impl Func {
    /// The function's name in the language.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Atan2 => "atan2",
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Abs => "abs",
            Func::Min => "min",
            Func::Max => "max",
            Func::Sign => "sign",
            Func::If(_) => "if",
        }
    }

    /// How many arguments it takes (a conditional: its comparison's two sides and its
    /// two branches).
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 | Func::Min | Func::Max => 2,
            Func::If(_) => 4,
            _ => 1,
        }
    }

    /// True for the functions with branches: `abs`, `min`, `max`, `sign` and the
    /// conditional.
    pub fn is_branch(self) -> bool {
        matches!(
            self,
            Func::Abs | Func::Min | Func::Max | Func::Sign | Func::If(_)
        )
    }

    /// Looks a function up by its name in the language. `if` is not a plain function
    /// (its first argument is a comparison) and is not found here.
    pub fn from_name(name: &str) -> Option<Func> {
        Some(match name {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "asin" => Func::Asin,
            "acos" => Func::Acos,
            "atan" => Func::Atan,
            "atan2" => Func::Atan2,
            "sqrt" => Func::Sqrt,
            "exp" => Func::Exp,
            "ln" => Func::Ln,
            "abs" => Func::Abs,
            "min" => Func::Min,
            "max" => Func::Max,
            "sign" => Func::Sign,
            _ => return None,
        })
    }

    /// Applies the function to numbers (`args.len()` must equal [`Func::arity`]).
    pub fn apply(self, args: &[f64]) -> f64 {
        let x = args[0];
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Atan2 => x.atan2(args[1]),
            Func::Sqrt => x.sqrt(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Abs => x.abs(),
            Func::Min => x.min(args[1]),
            Func::Max => x.max(args[1]),
            Func::Sign => sign(x),
            Func::If(c) => {
                if c.holds(x, args[1]) {
                    args[2]
                } else {
                    args[3]
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_is_zero_at_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(2.5), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
        assert!(sign(f64::NAN).is_nan());
        assert_eq!(Func::Sign.apply(&[0.0]), 0.0);
    }

    #[test]
    fn branch_functions_apply() {
        assert_eq!(Func::Min.apply(&[2.0, -3.0]), -3.0);
        assert_eq!(Func::Max.apply(&[2.0, -3.0]), 2.0);
        // at a tie `<` and `>` fail, `<=` and `>=` hold
        let pick = |c: Cmp, l: f64, r: f64| Func::If(c).apply(&[l, r, 10.0, 20.0]);
        assert_eq!(pick(Cmp::Lt, 1.0, 1.0), 20.0);
        assert_eq!(pick(Cmp::Le, 1.0, 1.0), 10.0);
        assert_eq!(pick(Cmp::Gt, 1.0, 1.0), 20.0);
        assert_eq!(pick(Cmp::Ge, 1.0, 1.0), 10.0);
        assert_eq!(pick(Cmp::Lt, 0.0, 1.0), 10.0);
        assert_eq!(pick(Cmp::Gt, 0.0, 1.0), 20.0);
        assert_eq!(pick(Cmp::Ge, f64::NAN, 1.0), 20.0);
    }
}
