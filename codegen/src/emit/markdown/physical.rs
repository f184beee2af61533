//! Mass-matrix and forcing entries written in the model's own symbols where that is
//! short: `M_{1,1} = m_{1} \, l_{1}^{2} + …` instead of `M_{1,1} = z_{5}`.
//!
//! An entry is *expanded*: every intermediate it uses is replaced by its definition, in
//! turn expanded, through [`Pool::subs`] (the pool's canonical constructors, nothing
//! more), so the printed expression is the one the intermediates stood for. The
//! expansion is printed when its LaTeX is at most [`MAX_PHYSICAL_LATEX`] characters;
//! otherwise the entry keeps its intermediates. [`referenced`] then tells which
//! intermediates the document still uses, so the list of definitions shows only those.

use std::collections::{BTreeSet, HashMap};

use modeldsl::Model;

use super::super::Intermediates;
use super::super::expr::latex;
use super::super::names::tex_sym;
use crate::sym::{Id, Node, Pool, Sym};

/// The longest LaTeX source, in characters, of an entry written in the model's own
/// symbols; a longer expansion keeps the intermediate names. LaTeX source is some three
/// times as long as what it renders (`\left(`, `\,`, `_{…}`), so this is about 60
/// rendered characters, within one line: the double pendulum's $M_{1,1}$, 151 characters
/// of `m_{1} \, l_{1}^{2} + m_{2} \, \left(\left(l_{1} \, \cos\left(\theta_{2}\right) …`,
/// is short.
pub(super) const MAX_PHYSICAL_LATEX: usize = 200;

/// Expansions with more nodes than this, counted as a tree (a shared node once per
/// use), are not built: a cheap first test, since such an expansion prints far longer
/// than [`MAX_PHYSICAL_LATEX`] (a node prints as more than half a character, `-x` being
/// the densest), and building the big ones would only grow the pool.
const MAX_TREE_NODES: usize = 2 * MAX_PHYSICAL_LATEX;

/// What the document prints for the mass matrix and the forcing: each entry either as
/// the intermediates wrote it or expanded into the model's symbols.
pub(super) struct Printed {
    /// The mass matrix's upper triangle, row by row.
    mass: Vec<Id>,
    /// The forcing vector.
    forcing: Vec<Id>,
    /// Number of speeds.
    n: usize,
}

impl Printed {
    /// Chooses, for every non-zero entry of `z`'s mass matrix and forcing, its expansion
    /// when that prints short, else the entry as it is (adding the expansions to `z.pool`).
    pub(super) fn of(z: &mut Intermediates, model: &Model) -> Printed {
        let n = model.speeds.len();
        let mut expander = Expander::of(z);
        let mut pick = |z: &mut Intermediates, e: Id| match expander.expand(z, e) {
            Some(x) if printed_len(z, model, x) <= MAX_PHYSICAL_LATEX => x,
            _ => e,
        };
        let mut mass = Vec::with_capacity(n * (n + 1) / 2);
        for r in 0..n {
            for s in r..n {
                let e = z.mass(r, s);
                mass.push(pick(z, e));
            }
        }
        let forcing = (0..n).map(|r| pick(z, z.forcing()[r])).collect();
        Printed { mass, forcing, n }
    }

    /// Mass-matrix entry `(r, s)` as printed, `r ≤ s`.
    pub(super) fn mass(&self, r: usize, s: usize) -> Id {
        self.mass[r * self.n - r * (r + 1) / 2 + s]
    }

    /// Forcing entry `r` as printed.
    pub(super) fn forcing(&self, r: usize) -> Id {
        self.forcing[r]
    }

    /// Every printed mass-matrix entry (upper triangle) and forcing entry.
    pub(super) fn all(&self) -> impl Iterator<Item = Id> + '_ {
        self.mass.iter().chain(&self.forcing).copied()
    }
}

/// Characters of `e`'s LaTeX as the document prints it.
fn printed_len(z: &Intermediates, model: &Model, e: Id) -> usize {
    let namer = z.dynamics_namer();
    latex(&z.pool, e, &|s: Sym| tex_sym(model, namer(s)))
        .chars()
        .count()
}

/// The shown numbers of the dynamics' intermediates `e` uses directly (`e` may use
/// other intermediates too, those of [`Intermediates::further`]).
fn shown_vars(z: &Intermediates, e: Id) -> Vec<u32> {
    let namer = z.dynamics_namer();
    z.pool
        .free_syms(e)
        .into_iter()
        .filter_map(|s| match namer(s) {
            Sym::Var(k) if z.is_dynamics_var(s) => Some(k),
            _ => None,
        })
        .collect()
}

/// The shown numbers of every dynamics intermediate `roots` use, directly or through
/// other intermediates' definitions.
pub(super) fn referenced(z: &Intermediates, roots: impl IntoIterator<Item = Id>) -> BTreeSet<u32> {
    let mut used: BTreeSet<u32> = roots.into_iter().flat_map(|e| shown_vars(z, e)).collect();
    // A definition uses only lower numbers: one pass from the top closes the set.
    for d in z.dynamics_defs().iter().rev() {
        if used.contains(&d.shown) {
            used.extend(shown_vars(z, d.expr));
        }
    }
    used
}

/// Expands dynamics expressions into the model's symbols, remembering each
/// intermediate's expansion and tree size.
pub(super) struct Expander {
    /// Shown number → definition.
    defs: HashMap<u32, Id>,
    /// Shown number → tree size of its expansion (saturating).
    sizes: HashMap<u32, usize>,
    /// Shown number → its expansion, built on demand.
    done: HashMap<u32, Id>,
}

impl Expander {
    /// An expander of `z`'s dynamics intermediates.
    pub(super) fn of(z: &Intermediates) -> Expander {
        let mut x = Expander {
            defs: z
                .dynamics_defs()
                .iter()
                .map(|d| (d.shown, d.expr))
                .collect(),
            sizes: HashMap::new(),
            done: HashMap::new(),
        };
        for d in z.dynamics_defs() {
            let size = x.tree_size(z, d.expr);
            x.sizes.insert(d.shown, size);
        }
        x
    }

    /// Nodes of `e` as a tree with every intermediate replaced by its expansion.
    fn tree_size(&self, z: &Intermediates, e: Id) -> usize {
        let namer = z.dynamics_namer();
        let mut size: HashMap<Id, usize> = HashMap::new();
        for n in crate::sym::walk::postorder(&z.pool, &[e]) {
            let s = match z.pool.node(n) {
                Node::Sym(s @ Sym::Var(_)) => match namer(*s) {
                    Sym::Var(k) => self.sizes.get(&k).copied().unwrap_or(1),
                    _ => 1,
                },
                node => node
                    .children()
                    .iter()
                    .fold(1usize, |acc, c| acc.saturating_add(size[c])),
            };
            size.insert(n, s);
        }
        size[&e]
    }

    /// `e` with every dynamics intermediate replaced by its expansion, or `None` when
    /// `e` uses none or the expansion would exceed [`MAX_TREE_NODES`].
    pub(super) fn expand(&mut self, z: &mut Intermediates, e: Id) -> Option<Id> {
        let direct = shown_vars(z, e);
        if direct.is_empty() || self.tree_size(z, e) > MAX_TREE_NODES {
            return None;
        }
        // Every intermediate needed, built in increasing (dependency) order.
        let mut needed: BTreeSet<u32> = direct.into_iter().collect();
        let mut stack: Vec<u32> = needed.iter().copied().collect();
        while let Some(k) = stack.pop() {
            for j in shown_vars(z, *self.defs.get(&k)?) {
                if needed.insert(j) {
                    stack.push(j);
                }
            }
        }
        for k in needed {
            if !self.done.contains_key(&k) {
                let x = self.substitute(z, self.defs[&k]);
                self.done.insert(k, x);
            }
        }
        Some(self.substitute(z, e))
    }

    /// `e` with each of its intermediates replaced by its (already built) expansion and
    /// each alias by the symbol it stands for.
    fn substitute(&self, z: &mut Intermediates, e: Id) -> Id {
        let map: HashMap<Sym, Id> = {
            let namer = z.dynamics_namer();
            z.pool
                .free_syms(e)
                .into_iter()
                .filter(|s| matches!(s, Sym::Var(_)))
                .map(|s| (s, namer(s)))
                .collect::<Vec<_>>()
        }
        .into_iter()
        .map(|(s, shown)| {
            let image = match shown {
                Sym::Var(k) => self.done[&k],
                other => z.pool.sym(other),
            };
            (s, image)
        })
        .collect();
        subs(&mut z.pool, e, &map)
    }
}

/// [`Pool::subs`], skipped when there is nothing to replace.
fn subs(pool: &mut Pool, e: Id, map: &HashMap<Sym, Id>) -> Id {
    if map.is_empty() { e } else { pool.subs(e, map) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kane::Equations;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn equations(src: &str) -> Equations {
        let model = modeldsl::compile(src, "test.mdl").unwrap();
        crate::kane::derive(&model).unwrap()
    }

    const DOUBLE_PENDULUM: &str = include_str!("../../../../models/double_pendulum.mdl");
    const VISION_PLATFORM: &str = include_str!("../../../../models/vision_platform.mdl");
    const CALIBRE3: &str = include_str!("../../../../models/calibre3.mdl");

    /// `e`'s LaTeX as the document prints it.
    fn tex(z: &Intermediates, model: &Model, e: Id) -> String {
        let namer = z.dynamics_namer();
        latex(&z.pool, e, &|s: Sym| tex_sym(model, namer(s)))
    }

    fn uses_intermediates(z: &Intermediates, e: Id) -> bool {
        z.pool.free_syms(e).iter().any(|s| matches!(s, Sym::Var(_)))
    }

    #[test]
    fn short_entries_are_written_out_long_ones_keep_their_names() {
        let eq = equations(DOUBLE_PENDULUM);
        let mut z = Intermediates::of(&eq);
        let printed = Printed::of(&mut z, &eq.model);
        // M_{1,1}: the example of MAX_PHYSICAL_LATEX's doc comment.
        let m11 = tex(&z, &eq.model, printed.mass(0, 0));
        assert!(m11.starts_with("m_{1} \\, l_{1}^{2} + m_{2}"), "{m11}");
        assert_eq!(m11.chars().count(), 151);
        // M_{1,2} = m_2 l_2 z_4 with z_4 = l_1 cos(theta_2) + l_2.
        assert!(uses_intermediates(&z, z.mass(0, 1)));
        let m12 = tex(&z, &eq.model, printed.mass(0, 1));
        assert_eq!(
            m12,
            "m_{2} \\, l_{2} \\, \\left(l_{1} \\, \\cos\\left(\\theta_{2}\\right) + l_{2}\\right)"
        );
        // f_1 expands to more than the limit: it keeps its intermediates.
        assert_eq!(printed.forcing(0), z.forcing()[0]);
        assert!(uses_intermediates(&z, printed.forcing(0)));
        let mut x = Expander::of(&z);
        let f1 = z.forcing()[0];
        let long = x.expand(&mut z, f1).unwrap();
        assert!(tex(&z, &eq.model, long).len() > MAX_PHYSICAL_LATEX);
        // Across a big model: written out exactly when the expansion prints short.
        let eq = equations(VISION_PLATFORM);
        let mut z = Intermediates::of(&eq);
        let printed = Printed::of(&mut z, &eq.model);
        let mut x = Expander::of(&z);
        let n = eq.model.speeds.len();
        let (mut written, mut kept) = (0, 0);
        for r in 0..n {
            for s in r..n {
                let (e, p) = (z.mass(r, s), printed.mass(r, s));
                if !uses_intermediates(&z, e) {
                    assert_eq!(p, e);
                    continue;
                }
                let short = x
                    .expand(&mut z, e)
                    .is_some_and(|x| tex(&z, &eq.model, x).chars().count() <= MAX_PHYSICAL_LATEX);
                assert_eq!(p != e, short, "M[{r}][{s}]");
                assert_eq!(uses_intermediates(&z, p), !short, "M[{r}][{s}]");
                if short { written += 1 } else { kept += 1 }
            }
        }
        assert_eq!((written, kept), (7, 0), "vision_platform's M");
        let kept_f = (0..n)
            .filter(|&r| printed.forcing(r) == z.forcing()[r])
            .count();
        assert_eq!(kept_f, n, "vision_platform's forcing is long");
    }

    /// The values of the dynamics' shown intermediates at `env`, by shown number.
    fn intermediate_values(z: &Intermediates, env: &dyn Fn(Sym) -> f64) -> HashMap<u32, f64> {
        let mut vals: HashMap<u32, f64> = HashMap::new();
        for d in z.dynamics_defs() {
            let v = eval_named(z, d.expr, &vals, env);
            vals.insert(d.shown, v);
        }
        vals
    }

    /// `e` evaluated with its intermediates read from `vals`.
    fn eval_named(
        z: &Intermediates,
        e: Id,
        vals: &HashMap<u32, f64>,
        env: &dyn Fn(Sym) -> f64,
    ) -> f64 {
        let namer = z.dynamics_namer();
        z.pool.eval(e, &|s| match (s, namer(s)) {
            (Sym::Var(_), Sym::Var(k)) => vals[&k],
            (_, s) => env(s),
        })
    }

    #[test]
    fn written_out_entries_have_the_intermediates_value() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut checked = 0;
        for src in [DOUBLE_PENDULUM, VISION_PLATFORM, CALIBRE3] {
            let eq = equations(src);
            let mut z = Intermediates::of(&eq);
            let printed = Printed::of(&mut z, &eq.model);
            let n = eq.model.speeds.len();
            let mut pairs = Vec::new();
            for r in 0..n {
                for s in r..n {
                    pairs.push((z.mass(r, s), printed.mass(r, s)));
                }
                pairs.push((z.forcing()[r], printed.forcing(r)));
            }
            pairs.retain(|&(e, p)| e != p);
            assert!(
                !pairs.is_empty(),
                "{}: some entry is written out",
                eq.model.name
            );
            let m = &eq.model;
            for _ in 0..20 {
                // A random state: positive parameters, any coordinates, speeds, inputs, time.
                let mut draw = |k: usize, lo: f64| -> Vec<f64> {
                    (0..k).map(|_| rng.random_range(lo..2.0)).collect()
                };
                let params = draw(m.params.len(), 0.5);
                let inputs = draw(m.inputs.len(), -2.0);
                let coords = draw(m.coords.len(), -2.0);
                let speeds = draw(m.speeds.len(), -2.0);
                let time = draw(1, -2.0)[0];
                let env = |s: Sym| match s {
                    Sym::Param(i) => params[i as usize],
                    Sym::Input(i) => inputs[i as usize],
                    Sym::Coord(i) => coords[i as usize],
                    Sym::Speed(i) => speeds[i as usize],
                    Sym::Time => time,
                    s => panic!("{s:?} in an entry"),
                };
                let vals = intermediate_values(&z, &env);
                for &(e, p) in &pairs {
                    assert!(!uses_intermediates(&z, p));
                    let want = eval_named(&z, e, &vals, &env);
                    let got = z.pool.eval(p, &env);
                    let tol = 1e-12 * want.abs().max(1.0);
                    assert!(
                        (got - want).abs() <= tol,
                        "{}: {got} vs {want}",
                        eq.model.name
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked >= 20 * 10, "{checked} comparisons");
    }

    #[test]
    fn the_document_defines_every_intermediate_it_uses_and_no_other() {
        // How many intermediates only written-out entries use.
        for (src, unlisted) in [(DOUBLE_PENDULUM, 1), (VISION_PLATFORM, 5), (CALIBRE3, 1)] {
            let eq = equations(src);
            let z = Intermediates::of(&eq);
            let doc = super::super::emit_markdown(&eq, &z, "test.mdl");
            let defined: BTreeSet<u32> = doc
                .lines()
                .filter_map(|l| l.strip_prefix("z_{")?.split_once("} = "))
                .filter_map(|(k, _)| k.parse().ok())
                .collect();
            let used: BTreeSet<u32> = doc
                .split("z_{")
                .skip(1)
                .filter_map(|t| t.split_once('}')?.0.parse().ok())
                .collect();
            assert_eq!(used, defined, "{}", eq.model.name);
            // The kinematics' own intermediates are numbered after these, all listed.
            let all = z.dynamics_defs().len() + z.output_defs().len();
            let listed = defined.iter().filter(|&&k| k as usize <= all).count();
            assert_eq!(all - listed, unlisted, "{}", eq.model.name);
            let own = defined.iter().filter(|&&k| k as usize > all);
            assert!(own.copied().eq(all as u32 + 1..=*defined.last().unwrap()));
        }
    }
}
