//! Every printed name of a model's symbols, for every document: Rust identifiers for the
//! generated module, LaTeX for the Markdown documents, MATLAB identifiers for the M-file.
//!
//! The conventions are shared: intermediate variable `k` of a model's
//! [`Intermediates`](super::Intermediates) is `z<k>` in Rust and MATLAB and `z_{k}` in
//! LaTeX; the derivative of speed `u` is `u_dot` (Rust, MATLAB) and `\dot{u}` (LaTeX).
//!
//! A model's names are validated by the language's lexer, but the emitters do not rely
//! on that: every name is checked again here, keywords and names that would collide with
//! a document's own variables get a trailing underscore, and a Rust name is parsed as a
//! Rust identifier. Nothing a model file says can inject code into the build.

use std::collections::HashSet;

use modeldsl::Model;
use proc_macro2::{Ident, Span, TokenStream};
use quote::{ToTokens, quote};

use super::EmitError;
use crate::sym::Sym;

/// The name of intermediate variable `k` in Rust and MATLAB.
pub fn intermediate_name(k: u32) -> String {
    format!("z{k}")
}

/// The name of the derivative of the speed named `speed` in Rust and MATLAB.
pub fn speed_dot_name(speed: &str) -> String {
    format!("{speed}_dot")
}

// ---- Rust ----

/// The items of a generated module (constants, functions, the `Terms` struct). A local
/// of the same name would shadow a function the body calls, or — for a constant — be
/// read as a pattern matching that constant, which does not compile.
pub const MODULE_ITEMS: &[&str] = &[
    "NAME",
    "SOURCE_FILE",
    "SOURCE_HASH",
    "N_SPEEDS",
    "N_STATES",
    "N_PARAMS",
    "N_INPUTS",
    "N_OUTPUTS",
    "N_COORDS",
    "N_SWITCHES",
    "N_CONSTRAINTS",
    "DEPENDENT_SPEEDS",
    "DEPENDENT_COORDINATES",
    "COORDINATES",
    "SPEEDS",
    "PARAMS",
    "INPUTS",
    "OUTPUTS",
    "PARAM_DEFAULTS",
    "INPUT_DEFAULTS",
    "INITIAL_STATE",
    "Terms",
    "terms",
    "Shared",
    "mass_matrix",
    "forcing",
    "outputs",
    "switches",
    "constraints",
    "sign",
    "solve",
    "rhs",
    "SingularMass",
    "rhs_dyn",
    "terms_dyn",
    "outputs_dyn",
    "switches_dyn",
    "constraints_dyn",
];

/// Names the generated function bodies use for themselves (arguments and locals), and
/// the prelude's enum variants, which a `let` cannot bind.
const RESERVED: &[&str] = &[
    "t", "x", "p", "inputs", "dx", "udot", "qdot", "mass", "shared", "Some", "None", "Ok", "Err",
];

/// Allocates unique, valid Rust identifiers for model names.
#[derive(Debug, Default)]
pub struct Names {
    taken: HashSet<String>,
}

/// True if `s` looks like one of the emitter's own locals: intermediates `z<k>` and
/// mass-matrix entries `m<r>_<s>`.
fn is_intermediate(s: &str) -> bool {
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    if let Some(rest) = s.strip_prefix('z') {
        return digits(rest);
    }
    match s.strip_prefix('m').and_then(|rest| rest.split_once('_')) {
        Some((a, b)) => digits(a) && digits(b),
        None => false,
    }
}

fn is_plain_ident(s: &str) -> bool {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) if c == '_' || c.is_ascii_alphabetic() => {}
        _ => return false,
    }
    chars.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

impl Names {
    /// A fresh allocator.
    pub fn new() -> Names {
        Names::default()
    }

    /// An identifier for `name`, unique among those allocated so far.
    pub fn ident(&mut self, name: &str) -> Result<Ident, EmitError> {
        if !is_plain_ident(name) {
            return Err(EmitError::InvalidIdentifier {
                name: name.to_string(),
            });
        }
        let mut s = name.to_string();
        while RESERVED.contains(&s.as_str())
            || MODULE_ITEMS.contains(&s.as_str())
            || is_intermediate(&s)
            || s == "_"
            || self.taken.contains(&s)
            || syn::parse_str::<Ident>(&s).is_err()
        {
            s.push('_');
        }
        self.taken.insert(s.clone());
        Ok(Ident::new(&s, Span::call_site()))
    }
}

/// The Rust identifier of intermediate variable `k`.
pub fn intermediate(k: u32) -> Ident {
    Ident::new(&intermediate_name(k), Span::call_site())
}

/// Rust identifiers for every symbol of a model, allocated once per emitted module.
#[derive(Debug)]
pub struct RustNames {
    params: Vec<Ident>,
    inputs: Vec<Ident>,
    coords: Vec<Ident>,
    speeds: Vec<Ident>,
    speed_dots: Vec<Ident>,
    /// The allocator, for the module's further locals (e.g. the forcing entries).
    pub alloc: Names,
}

impl RustNames {
    /// Allocates the identifiers of `m`'s symbols.
    pub fn new(m: &Model) -> Result<RustNames, EmitError> {
        let mut n = Names::new();
        let mut all = |names: Vec<String>| -> Result<Vec<Ident>, EmitError> {
            names.iter().map(|x| n.ident(x)).collect()
        };
        let params = all(m.params.iter().map(|x| x.name.clone()).collect())?;
        let inputs = all(m.inputs.iter().map(|x| x.name.clone()).collect())?;
        let coords = all(m.coords.iter().map(|x| x.name.clone()).collect())?;
        let speeds = all(m.speeds.iter().map(|x| x.name.clone()).collect())?;
        let speed_dots = all(m.speeds.iter().map(|x| speed_dot_name(&x.name)).collect())?;
        Ok(RustNames {
            params,
            inputs,
            coords,
            speeds,
            speed_dots,
            alloc: n,
        })
    }

    /// The identifier of parameter `i`.
    pub fn param(&self, i: usize) -> &Ident {
        &self.params[i]
    }

    /// The identifier of input `i`.
    pub fn input(&self, i: usize) -> &Ident {
        &self.inputs[i]
    }

    /// The identifier of coordinate `j`.
    pub fn coord(&self, j: usize) -> &Ident {
        &self.coords[j]
    }

    /// The identifier of speed `i`.
    pub fn speed(&self, i: usize) -> &Ident {
        &self.speeds[i]
    }

    /// The identifier of the derivative of speed `i`.
    pub fn speed_dot(&self, i: usize) -> &Ident {
        &self.speed_dots[i]
    }

    /// The identifier of a symbol in an emitted expression.
    pub fn sym_ident(&self, s: Sym) -> Ident {
        match s {
            Sym::Time => Ident::new("t", Span::call_site()),
            Sym::Param(i) => self.params[i as usize].clone(),
            Sym::Input(i) => self.inputs[i as usize].clone(),
            Sym::Coord(i) => self.coords[i as usize].clone(),
            Sym::Speed(i) => self.speeds[i as usize].clone(),
            Sym::SpeedDot(i) => self.speed_dots[i as usize].clone(),
            Sym::Var(k) => intermediate(k),
        }
    }

    /// The tokens of a symbol in an emitted expression.
    pub fn sym(&self, s: Sym) -> TokenStream {
        match s {
            Sym::Time => quote!(t),
            Sym::Param(i) => self.params[i as usize].to_token_stream(),
            Sym::Input(i) => self.inputs[i as usize].to_token_stream(),
            Sym::Coord(i) => self.coords[i as usize].to_token_stream(),
            Sym::Speed(i) => self.speeds[i as usize].to_token_stream(),
            Sym::SpeedDot(i) => self.speed_dots[i as usize].to_token_stream(),
            Sym::Var(k) => intermediate(k).to_token_stream(),
        }
    }
}

// ---- LaTeX ----

/// LaTeX for a name: `u_x` becomes `u_{x}` and `theta1` `\theta_{1}` (trailing digits
/// are a subscript), Greek names (also in subscripts) become letters, longer names go in
/// `\mathrm`.
pub fn tex_name(name: &str) -> String {
    let (head, sub) = match name.split_once('_') {
        Some((h, s)) if !h.is_empty() && !s.is_empty() => (h, Some(s)),
        _ => {
            // trailing digits are a subscript: `theta1` is θ₁, `Mb2` is Mb₂
            let letters = name.trim_end_matches(|c: char| c.is_ascii_digit());
            if letters.is_empty() || letters.len() == name.len() {
                (name, None)
            } else {
                (letters, Some(&name[letters.len()..]))
            }
        }
    };
    let head = greek(head).unwrap_or_else(|| {
        if head.chars().count() == 1 {
            head.to_string()
        } else {
            format!("\\mathrm{{{head}}}")
        }
    });
    match sub {
        Some(s) => {
            let sub: Vec<String> = s.split('_').map(subscript_part).collect();
            format!("{head}_{{{}}}", sub.join(","))
        }
        None => head,
    }
}

/// One part of a subscript: a Greek name becomes its letter, also with trailing digits
/// (`theta1` is `\theta_{1}`); anything else stays as written.
fn subscript_part(p: &str) -> String {
    let letters = p.trim_end_matches(|c: char| c.is_ascii_digit());
    match (greek(p), greek(letters)) {
        (Some(g), _) => g,
        (None, Some(g)) => format!("{g}_{{{}}}", &p[letters.len()..]),
        (None, None) => p.to_string(),
    }
}

fn greek(s: &str) -> Option<String> {
    const G: &[&str] = &[
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
        "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "phi", "chi", "psi", "omega",
        "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Phi", "Psi", "Omega",
    ];
    G.contains(&s).then(|| format!("\\{s}"))
}

/// The LaTeX name of a symbol of `m`; `Var(k)` prints as `z_{k}`. Every model name goes
/// through [`tex_name`], so one name is written one way in every formula.
pub fn tex_sym(m: &Model, s: Sym) -> String {
    match s {
        Sym::Time => "t".into(),
        Sym::Param(i) => tex_name(&m.params[i as usize].name),
        Sym::Input(i) => tex_name(&m.inputs[i as usize].name),
        Sym::Coord(i) => tex_name(&m.coords[i as usize].name),
        Sym::Speed(i) => tex_name(&m.speeds[i as usize].name),
        Sym::SpeedDot(i) => format!("\\dot{{{}}}", tex_name(&m.speeds[i as usize].name)),
        Sym::Var(k) => format!("z_{{{k}}}"),
    }
}

// ---- MATLAB ----

/// MATLAB keywords and the names the M-file uses for itself.
const MATLAB_RESERVED: &[&str] = &[
    "break",
    "case",
    "catch",
    "classdef",
    "continue",
    "else",
    "elseif",
    "end",
    "for",
    "function",
    "global",
    "if",
    "otherwise",
    "parfor",
    "persistent",
    "return",
    "spmd",
    "switch",
    "try",
    "while",
    "A",
    "B",
    "C",
    "D",
    "M",
    "f",
    "x",
    "t",
    "w",
    "p",
    "n",
    "ud",
    "Qx",
    "Qw",
    "Rx",
    "Rw",
    "Yx",
    "Yw",
    "Yud",
    "pdef",
    "ln",
    "nargin",
    "isfield",
    "zeros",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "sqrt",
    "exp",
    "log",
    "abs",
];

/// MATLAB identifiers for every symbol of a model, unique, never a keyword or one of the
/// M-file's own variables (a clash gets a trailing `_`), and never an intermediate `z<k>`.
#[derive(Clone, Debug)]
pub struct MatlabNames {
    params: Vec<String>,
    inputs: Vec<String>,
    coords: Vec<String>,
    speeds: Vec<String>,
}

impl MatlabNames {
    /// Allocates the names of `m`'s symbols.
    pub fn new(m: &Model) -> Result<MatlabNames, EmitError> {
        let mut taken: HashSet<String> = HashSet::new();
        let mut alloc = |name: &str| -> Result<String, EmitError> {
            let ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
                && name.chars().all(|c| c == '_' || c.is_ascii_alphanumeric());
            if !ok {
                return Err(EmitError::InvalidMatlabIdentifier {
                    name: name.to_string(),
                });
            }
            let is_var = name
                .strip_prefix('z')
                .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()));
            let mut s = name.to_string();
            if is_var {
                s.push('_');
            }
            while MATLAB_RESERVED.contains(&s.as_str()) || taken.contains(&s) {
                s.push('_');
            }
            taken.insert(s.clone());
            Ok(s)
        };
        let params = m
            .params
            .iter()
            .map(|p| alloc(&p.name))
            .collect::<Result<_, _>>()?;
        let inputs = m
            .inputs
            .iter()
            .map(|p| alloc(&p.name))
            .collect::<Result<_, _>>()?;
        let coords = m
            .coords
            .iter()
            .map(|c| alloc(&c.name))
            .collect::<Result<_, _>>()?;
        let speeds = m
            .speeds
            .iter()
            .map(|s| alloc(&s.name))
            .collect::<Result<Vec<_>, _>>()?;
        let speed_dots_clash = speeds.iter().any(|s| taken.contains(&format!("{s}_dot")));
        if speed_dots_clash {
            return Err(EmitError::SpeedDotClash);
        }
        Ok(MatlabNames {
            params,
            inputs,
            coords,
            speeds,
        })
    }

    /// The identifier of a symbol; `Var(k)` is `z<k>`, `SpeedDot(i)` is `<speed>_dot`.
    pub fn sym(&self, s: Sym) -> String {
        match s {
            Sym::Time => "t".into(),
            Sym::Param(i) => self.params[i as usize].clone(),
            Sym::Input(i) => self.inputs[i as usize].clone(),
            Sym::Coord(i) => self.coords[i as usize].clone(),
            Sym::Speed(i) => self.speeds[i as usize].clone(),
            Sym::SpeedDot(i) => speed_dot_name(&self.speeds[i as usize]),
            Sym::Var(k) => intermediate_name(k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_and_collisions_are_escaped() {
        let mut n = Names::new();
        assert_eq!(n.ident("type").unwrap().to_string(), "type_");
        assert_eq!(n.ident("self").unwrap().to_string(), "self_");
        assert_eq!(n.ident("t").unwrap().to_string(), "t_");
        assert_eq!(n.ident("z12").unwrap().to_string(), "z12_");
        assert_eq!(n.ident("z12_").unwrap().to_string(), "z12__");
        assert_eq!(n.ident("m0_1").unwrap().to_string(), "m0_1_");
        assert_eq!(n.ident("m").unwrap().to_string(), "m");
    }

    #[test]
    fn injection_is_refused() {
        let mut n = Names::new();
        assert!(n.ident("a; std::process::exit(1)").is_err());
        assert!(n.ident("").is_err());
        assert!(n.ident("9lives").is_err());
    }

    #[test]
    fn tex_names() {
        assert_eq!(tex_name("theta"), "\\theta");
        assert_eq!(tex_name("u_x"), "u_{x}");
        assert_eq!(tex_name("Omega_t"), "\\Omega_{t}");
        assert_eq!(tex_name("k_lag"), "k_{lag}");
        assert_eq!(tex_name("Mb2"), "\\mathrm{Mb}_{2}");
        assert_eq!(tex_name("theta1"), "\\theta_{1}");
        assert_eq!(tex_name("u_theta1"), "u_{\\theta_{1}}");
        assert_eq!(tex_name("u_beta_t1"), "u_{\\beta,t1}");
        assert_eq!(tex_name("d3"), "d_{3}");
        assert_eq!(tex_name("x2_b"), "\\mathrm{x2}_{b}");
        assert_eq!(tex_name("42"), "\\mathrm{42}");
    }
}
