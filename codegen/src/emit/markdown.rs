//! The Markdown emitter: a document a person reads (the analogue of Autosim's RTF
//! output), with LaTeX math that renders on GitHub (`$…$`, `$$…$$`).
//!
//! It leads with the physics — the coordinates and speeds with their indices, the
//! kinematical equations, the mass matrix by rows and the forcing, each labelled with its
//! speed, the outputs — then defines the intermediate variables they use (the same
//! [`Intermediates`], with the same numbers, as the generated Rust), then lists the
//! body-frame kinematics and the model's data. Every name is printed by
//! [`super::names::tex_name`]. A mass-matrix or forcing entry whose expansion into the
//! model's own symbols prints short is written that way (`physical`), and the
//! intermediates only it used are not listed.

mod physical;

use std::collections::BTreeSet;
use std::fmt::Write;

use modeldsl::{CoordKind, Joint, Model};

use super::escape::{markdown_cell, markdown_code, markdown_text};
use super::expr::latex;
use super::names::{tex_name, tex_sym};
use super::{Further, Intermediates};
use crate::kane::Equations;
use crate::sym::{Id, Sym};
use crate::tape::op_count;
use physical::{Printed, referenced};

/// A displayed equation `lhs = rhs`.
fn math(out: &mut String, lhs: &str, rhs: &str) {
    let _ = writeln!(out, "$$\n{lhs} = {rhs}\n$$\n");
}

/// `1 intermediate variable`, `2 intermediate variables`.
fn count(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// The document under construction: the equations, their intermediates, the text.
struct Doc<'a> {
    eq: &'a Equations,
    z: Intermediates,
    /// The mass-matrix and forcing entries as printed.
    printed: Printed,
    /// The body-frame kinematics' rows, in the order of `further`'s roots.
    kinematics: Vec<KinRow>,
    /// The kinematics, written with the dynamics' intermediates and their own.
    further: Further,
    /// The shown numbers of the dynamics' intermediates the document uses.
    listed: BTreeSet<u32>,
    out: String,
}

impl Doc<'_> {
    fn model(&self) -> &Model {
        &self.eq.model
    }

    /// LaTeX of an expression of the intermediates' pool.
    fn tex(&self, e: Id) -> String {
        let m = &self.eq.model;
        let namer = self.z.dynamics_namer();
        latex(&self.z.pool, e, &|s: Sym| tex_sym(m, namer(s)))
    }

    /// LaTeX of an expression of the kinematics (their own intermediates shown after the
    /// outputs').
    fn further_tex(&self, e: Id) -> String {
        let m = &self.eq.model;
        let namer = self.z.further_namer(&self.further);
        latex(&self.z.pool, e, &|s: Sym| tex_sym(m, namer(s)))
    }

    /// LaTeX of an output expression (its intermediates shown after the dynamics').
    fn output_tex(&self, e: Id) -> String {
        let m = &self.eq.model;
        let namer = self.z.output_namer();
        latex(&self.z.pool, e, &|s: Sym| tex_sym(m, namer(s)))
    }

    fn header(&mut self, source_file: &str) {
        let m = &self.eq.model;
        let _ = writeln!(self.out, "# Equations of motion: `{}`\n", m.name);
        if let Some(title) = m.title.as_deref().filter(|t| !t.is_empty()) {
            let _ = writeln!(self.out, "{}\n", markdown_text(title));
        }
        let source_file = markdown_code(source_file);
        let _ = writeln!(
            self.out,
            "Derived by kanesim with Kane's method from {source_file}. Every quantity is in SI \
             units. The equations of motion are $\\dot q = W(q)\\,u$ (the kinematical equations) and \
             $M(q, t)\\,\\dot u = f(q, u, t)$; row and column $r$ of $M$ and entry $r$ of $f$ belong \
             to speed $r$ of the table below. Entries of $M$ and $f$ are written in the model's \
             own symbols where that is short; the symbols $z_{{k}}$ are intermediate \
             variables, defined after the equations (the generated Rust names $z_{{k}}$ \
             `z<k>`).\n"
        );
    }

    fn coordinates(&mut self) {
        let mut rows = String::new();
        let m = self.model();
        for (i, s) in m.speeds.iter().enumerate() {
            let q = &m.coords[s.coord].name;
            let _ = writeln!(
                rows,
                "| {} | ${}$ (`{}`) | ${}$ (`{q}`) |",
                i + 1,
                tex_name(&s.name),
                s.name,
                tex_name(q)
            );
        }
        let _ = writeln!(
            self.out,
            "## Coordinates and speeds\n\n| $r$ | speed $u_r$ | free coordinate |\n|---|---|---|\n{rows}"
        );
        self.speed_definitions();
        if self.eq.coord_values.is_empty() {
            return;
        }
        let _ = writeln!(
            self.out,
            "### Driven and dependent coordinates\n\nComputed from the free coordinates, time, \
             parameters and inputs before everything else.\n"
        );
        for &(j, e) in &self.eq.coord_values {
            let m = &self.eq.model;
            let kind = match m.coords[j].kind {
                CoordKind::Dependent(_) => "dependent (constraint)",
                _ => "driven",
            };
            let _ = writeln!(self.out, "`{}`, {kind}:\n", m.coords[j].name);
            let rhs = latex(&self.eq.pool, e, &|s: Sym| tex_sym(m, s));
            math(&mut self.out, &tex_name(&m.coords[j].name), &rhs);
        }
    }

    /// The model's chosen speeds (`speed NAME = EXPR`), when it chooses any.
    fn speed_definitions(&mut self) {
        let m = &self.eq.model;
        let defined: Vec<String> = m
            .speeds
            .iter()
            .filter_map(|s| {
                let d = s.definition.as_ref()?;
                Some(format!(
                    "- `{}` = `{}`\n",
                    s.name,
                    modeldsl::expr_to_string(m, d)
                ))
            })
            .collect();
        if defined.is_empty() {
            return;
        }
        let _ = writeln!(
            self.out,
            "### Chosen speeds\n\nThe model defines these speeds; every other speed is its \
             joint's own (the rate of its coordinate, or a free or spherical joint's velocity \
             component). The kinematical equations below solve the definitions for the \
             coordinates' rates.\n\n{}",
            defined.concat()
        );
    }

    fn kinematical_equations(&mut self) {
        let ops = op_count(&self.eq.pool, &self.eq.qdot);
        let _ = writeln!(
            self.out,
            "## Kinematical equations\n\nOperation count: {ops}.\n"
        );
        for i in 0..self.model().speeds.len() {
            let q = &self.model().coords[self.model().speeds[i].coord].name;
            let lhs = format!("\\dot{{{}}}", tex_name(q));
            let rhs = self.tex(self.z.qdot()[i]);
            math(&mut self.out, &lhs, &rhs);
        }
    }

    fn mass_and_forcing(&mut self) {
        let n = self.model().speeds.len();
        let mut roots = Vec::new();
        for r in 0..n {
            roots.extend_from_slice(&self.eq.mass[r][r..]);
        }
        roots.extend_from_slice(&self.eq.forcing);
        let ops = op_count(&self.eq.pool, &roots);
        let _ = writeln!(
            self.out,
            "## Mass matrix\n\n$M$ is symmetric; its entries on and above the diagonal, row by \
             row. Entries not listed are zero. Operation count of the mass matrix and the forcing \
             over the shared expression graph: {ops}.\n"
        );
        for r in 0..n {
            let speed = &self.eq.model.speeds[r].name;
            let _ = writeln!(self.out, "### Row {}: `{speed}`\n", r + 1);
            for s in r..n {
                let e = self.printed.mass(r, s);
                if self.z.pool.is_zero(e) {
                    continue;
                }
                let lhs = format!("M_{{{},{}}}", r + 1, s + 1);
                let rhs = self.tex(e);
                math(&mut self.out, &lhs, &rhs);
            }
        }
        let _ = writeln!(self.out, "## Forcing\n");
        for r in 0..n {
            let speed = &self.eq.model.speeds[r].name;
            let _ = writeln!(self.out, "Speed {}, `{speed}`:\n", r + 1);
            let rhs = self.tex(self.printed.forcing(r));
            math(&mut self.out, &format!("f_{{{}}}", r + 1), &rhs);
        }
    }

    fn outputs(&mut self) {
        if self.model().outputs.is_empty() {
            return;
        }
        let ops = op_count(&self.eq.pool, &self.eq.outputs);
        let _ = writeln!(self.out, "## Outputs\n\nOperation count: {ops}.\n");
        for (o, &e) in self.eq.model.outputs.iter().zip(self.z.outputs()) {
            let rhs = self.output_tex(e);
            math(&mut self.out, &tex_name(&o.name), &rhs);
        }
    }

    /// The switching functions, when the right-hand side has branches.
    fn switches(&mut self) {
        if self.eq.switches.is_empty() {
            return;
        }
        let _ = writeln!(
            self.out,
            "## Switching functions

The right-hand side changes branch only where one of \
             these changes sign (`switches` in the generated module, in this order):\n"
        );
        let m = &self.eq.model;
        let namer = self.z.switch_namer();
        let tex = |e: Id| latex(&self.z.pool, e, &|s: Sym| tex_sym(m, namer(s)));
        let defs = self.z.switch_defs();
        if !defs.is_empty() {
            let _ = writeln!(
                self.out,
                "First their {}, as the generated `switches` computes them:\n",
                count(defs.len(), "intermediate variable")
            );
        }
        let mut lines = Vec::new();
        for d in defs {
            lines.push((format!("z_{{{}}}", d.shown), tex(d.expr)));
        }
        for (k, &g) in self.z.switches().iter().enumerate() {
            lines.push((format!("g_{{{k}}}"), tex(g)));
        }
        for (lhs, rhs) in lines {
            math(&mut self.out, &lhs, &rhs);
        }
    }

    /// Where the rolling wheels' constraints come from, when the model has wheels.
    fn wheels(&mut self) {
        let m = &self.eq.model;
        if m.wheels.is_empty() {
            return;
        }
        let names: Vec<String> = m
            .wheels
            .iter()
            .map(|w| format!("`{}`", m.bodies[w.body].name))
            .collect();
        let _ = writeln!(
            self.out,
            "{} without slipping on the ground, the plane through the \
             origin of $N$ normal to gravity. A wheel of radius $R$ and axle $a$ touches it \
             at $r_c = R\\,w / |w|$ from its centre, $w = n - (n \\cdot a)\\,a$ with $n$ the \
             direction of gravity (in the wheel's axes); the speed constraints of a wheel \
             are the two ground-plane components of the velocity of its material point \
             there, $v_{{\\mathrm{{centre}}}} + \\omega \\times r_c$, and a wheel with a \
             height coordinate has the contact's depth below the ground among the \
             configuration constraints.\n",
            if names.len() == 1 {
                format!("The wheel {} rolls", names[0])
            } else {
                format!("The wheels {} roll", names.join(", "))
            }
        );
    }

    /// The speed constraints, when the model has some, and what they do to the
    /// equations.
    fn speed_constraints(&mut self) {
        let constraints = &self.eq.speed_constraints;
        if constraints.is_empty() {
            return;
        }
        let m = &self.eq.model;
        let dependent: Vec<String> = constraints
            .iter()
            .map(|c| format!("${}$", tex_sym(m, Sym::Speed(c.dependent as u32))))
            .collect();
        let _ = writeln!(
            self.out,
            "## Speed constraints\n\n\
             Each constraint $g_k = 0$ below eliminates one speed: {}. The dependent speeds stay \
             states, and their equations keep each $g_k$ constant along a motion (the \
             generated `constraints` computes the residuals $g_k$, in this order). With \
             $u_D = C u_I + c$ solving the constraints and $\\dot u_D = C \\dot u_I + d$ \
             their derivative, Kane's equations of the independent speeds take the \
             nonholonomic partial velocities $W = [I;\\ C]$: $\\tilde M \\dot u_I = \
             \\tilde f$ with $\\tilde M = W^T M W$, $\\tilde f = W^T (f - M \\hat d)$. \
             The mass matrix and forcing below are the symmetric form of both, \
             $\\begin{{bmatrix}} \\tilde M + C^T C & -C^T \\\\ -C & I \\end{{bmatrix}} \
             \\dot u = \\begin{{bmatrix}} \\tilde f - C^T d \\\\ d \\end{{bmatrix}}$ \
             (rows and columns in speed order).\n",
            dependent.join(", ")
        );
        self.wheels();
        let configuration = &self.eq.configuration_constraints;
        if !configuration.is_empty() {
            let determined: Vec<String> = configuration
                .iter()
                .map(|c| format!("${}$", tex_sym(m, Sym::Coord(c.coordinate as u32))))
                .collect();
            let _ = writeln!(
                self.out,
                "The configuration constraints $h_k = 0$ (listed last) determine {}: each \
                 enters as its time derivative, the last {} of the $g_k$, and the initial \
                 state is solved from it.\n",
                determined.join(", "),
                configuration.len()
            );
        }
        let namer = self.z.constraint_namer();
        let tex = |e: Id| latex(&self.z.pool, e, &|s: Sym| tex_sym(m, namer(s)));
        let mut lines = Vec::new();
        for d in self.z.constraint_defs() {
            lines.push((format!("z_{{{}}}", d.shown), tex(d.expr)));
        }
        let n_speed = constraints.len();
        for (k, &g) in self.z.constraints().iter().enumerate() {
            let lhs = if k < n_speed {
                format!("g_{{{k}}}")
            } else {
                format!("h_{{{}}}", k - n_speed)
            };
            lines.push((lhs, tex(g)));
        }
        for (lhs, rhs) in lines {
            math(&mut self.out, &lhs, &rhs);
        }
    }

    fn intermediates(&mut self) {
        let (all, outputs) = (self.z.dynamics_defs(), self.z.output_defs());
        let dynamics: Vec<_> = all
            .iter()
            .filter(|d| self.listed.contains(&d.shown))
            .copied()
            .collect();
        let omitted = if dynamics.len() < all.len() {
            format!(
                " (the generated Rust computes {} more, used only by entries written out \
                 above in the model's symbols; their numbers are skipped)",
                all.len() - dynamics.len()
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            self.out,
            "## Intermediate variables\n\n{} of the kinematical equations, mass matrix and \
             forcing{omitted}{}, in the order they are computed.\n",
            count(dynamics.len(), "intermediate variable"),
            if outputs.is_empty() {
                String::new()
            } else {
                format!(
                    ", then {} of the outputs",
                    count(outputs.len(), "intermediate variable")
                )
            }
        );
        for d in dynamics {
            let rhs = self.tex(d.expr);
            math(&mut self.out, &format!("z_{{{}}}", d.shown), &rhs);
        }
        for d in outputs {
            let rhs = self.output_tex(d.expr);
            math(&mut self.out, &format!("z_{{{}}}", d.shown), &rhs);
        }
    }

    fn kinematics(&mut self) {
        let defs = self.further.defs();
        let own = match (defs.first(), defs.last()) {
            (Some(a), Some(b)) if a.shown == b.shown => format!(
                " and one of their own, $z_{{{}}}$, defined first (the generated Rust does \
                 not compute it)",
                a.shown
            ),
            (Some(a), Some(b)) => format!(
                " and {} of their own, $z_{{{}}}$ to $z_{{{}}}$, defined first (the generated \
                 Rust does not compute them)",
                defs.len(),
                a.shown,
                b.shown
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            self.out,
            "## Kinematics\n\nBody-frame components: $\\omega$ is the angular velocity, $v$ the \
             velocity of the mass centre, $\\omega_{{r,\\cdot}}$ and $v_{{r,\\cdot}}$ their partials \
             with respect to speed $r$ (only non-zero ones are listed), written with the \
             intermediate variables above{own}.\n\n<details>\n<summary>Every body's kinematics</summary>\n"
        );
        if !defs.is_empty() {
            let _ = writeln!(self.out, "### Intermediate variables of the kinematics\n");
        }
        for d in defs {
            let rhs = self.further_tex(d.expr);
            math(&mut self.out, &format!("z_{{{}}}", d.shown), &rhs);
        }
        let mut current = usize::MAX;
        for (row, &e) in self.kinematics.iter().zip(self.further.roots()) {
            if row.body != current {
                current = row.body;
                let body = &self.eq.model.bodies[row.body].name;
                let _ = writeln!(self.out, "### Body `{body}`\n");
            }
            let rhs = self.further_tex(e);
            math(&mut self.out, &row.label, &rhs);
        }
        let _ = writeln!(self.out, "</details>\n");
    }

    fn model_data(&mut self) {
        let mut s = String::from(
            "## Parameters\n\n| name | value (SI) | given as | description |\n|---|---|---|---|\n",
        );
        for p in &self.eq.model.params {
            let given = match (&p.expr, &p.unit) {
                (Some(_), _) => "derived".to_string(),
                (None, Some(u)) => markdown_cell(u),
                (None, None) => String::new(),
            };
            let doc = markdown_cell(p.doc.as_deref().unwrap_or(""));
            let _ = writeln!(s, "| `{}` | {} | {given} | {doc} |", p.name, p.value);
        }
        if !self.eq.model.inputs.is_empty() {
            s.push_str("\n## Inputs\n\n| name | default (SI) | description |\n|---|---|---|\n");
            for p in &self.eq.model.inputs {
                let doc = markdown_cell(p.doc.as_deref().unwrap_or(""));
                let _ = writeln!(s, "| `{}` | {} | {doc} |", p.name, p.value);
            }
        }
        s.push_str("\n## Bodies\n\n| body | parent | joint |\n|---|---|---|\n");
        let m = &self.eq.model;
        for b in &m.bodies {
            let parent = m.frame_name(b.parent);
            let _ = writeln!(
                s,
                "| `{}` | `{parent}` | {} |",
                b.name,
                joint_text(m, &b.joint)
            );
        }
        self.out.push_str(&s);
    }
}

fn joint_text(m: &Model, j: &Joint) -> String {
    let c = |k: usize| m.coords[k].name.as_str();
    let axis = |a: &[f64; 3]| format!("({}, {}, {})", a[0], a[1], a[2]);
    match j {
        Joint::Revolute { axis: a, coord } => {
            format!("revolute about {}, `{}`", axis(a), c(*coord))
        }
        Joint::Prismatic { axis: a, coord } => {
            format!("prismatic along {}, `{}`", axis(a), c(*coord))
        }
        Joint::Free { coords } => format!("free, `{}`", coords.map(c).join("`, `")),
        Joint::Spherical { coords } => {
            format!("spherical, `{}`", coords.map(c).join("`, `"))
        }
        Joint::FreeQuaternion { coords } => {
            format!("free quaternion, `{}`", coords.map(c).join("`, `"))
        }
        Joint::Fixed => "fixed".into(),
    }
}

/// Emits the Markdown equations document of `eq`, whose intermediates are `z`;
/// `source_file` is named in the header.
pub fn emit_markdown(eq: &Equations, z: &Intermediates, source_file: &str) -> String {
    let mut z = z.clone();
    // The kinematics first: their rewritten nodes are built as they always were.
    let kinematics = kinematics_rows(eq, &mut z.pool);
    let exprs: Vec<Id> = kinematics.iter().map(|k| k.expr).collect();
    let rewritten = z.rewrite_all(&exprs);
    let further = z.further(&rewritten);
    let printed = Printed::of(&mut z, &eq.model);
    let roots = z.qdot().iter().copied().chain(printed.all());
    let kin_exprs = further.defs().iter().map(|d| d.expr);
    let listed = referenced(
        &z,
        roots
            .chain(kin_exprs)
            .chain(further.roots().iter().copied()),
    );
    let mut doc = Doc {
        eq,
        z,
        printed,
        kinematics,
        further,
        listed,
        out: String::new(),
    };
    doc.header(source_file);
    doc.coordinates();
    doc.kinematical_equations();
    doc.speed_constraints();
    doc.mass_and_forcing();
    doc.outputs();
    doc.switches();
    doc.intermediates();
    doc.kinematics();
    doc.model_data();
    doc.out
}

/// One kinematic quantity listed in the document.
struct KinRow {
    body: usize,
    label: String,
    expr: Id,
}

/// Angular velocity, mass-centre velocity and their non-zero partials, per body.
fn kinematics_rows(eq: &Equations, pool: &mut crate::sym::Pool) -> Vec<KinRow> {
    let m = &eq.model;
    let axes = ["x", "y", "z"];
    let mut rows = Vec::new();
    for b in 0..m.bodies.len() {
        let k = &eq.kinematics.bodies[b];
        let cm = eq.kinematics.point(
            pool,
            m,
            &modeldsl::PointRef {
                frame: modeldsl::Frame::Body(b),
                which: modeldsl::PointKind::Cm,
            },
        );
        let mut push = |label: String, expr: Id, pool: &crate::sym::Pool| {
            if !pool.is_zero(expr) {
                rows.push(KinRow {
                    body: b,
                    label,
                    expr,
                });
            }
        };
        for (i, a) in axes.iter().enumerate() {
            push(format!("\\omega_{{{a}}}"), k.omega.0[i], pool);
        }
        for (i, a) in axes.iter().enumerate() {
            push(format!("v_{{{a}}}"), cm.vel.0[i], pool);
        }
        for (r, part) in k.omega_partials.iter().enumerate() {
            if let Some(w) = part {
                for (i, a) in axes.iter().enumerate() {
                    push(format!("\\omega_{{{},{a}}}", r + 1), w.0[i], pool);
                }
            }
        }
        for (r, part) in cm.vel_partials.iter().enumerate() {
            if let Some(v) = part {
                for (i, a) in axes.iter().enumerate() {
                    push(format!("v_{{{},{a}}}", r + 1), v.0[i], pool);
                }
            }
        }
    }
    rows
}

#[cfg(test)]
#[path = "markdown_tests.rs"]
mod tests;
