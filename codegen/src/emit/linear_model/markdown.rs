//! The `--format markdown` emitter: the symbolic linear model as a document, with the
//! Jacobian blocks in LaTeX (GitHub-renderable) and their shared intermediate variables.

use std::fmt::Write;

use super::LinearIntermediates;
use crate::emit::expr::latex;
use crate::emit::names::{tex_name, tex_sym};
use crate::jacobian::Jacobians;
use crate::sym::{Id, Pool, Sym};
use crate::tape::op_count;

/// Longest entry (characters of LaTeX) a block may have to be printed as one matrix.
const MATRIX_ENTRY_MAX: usize = 48;
/// Largest block dimension printed as one matrix.
const MATRIX_DIM_MAX: usize = 8;

/// `1 intermediate variable`, `2 intermediate variables`.
fn count(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

fn math(out: &mut String, lhs: &str, rhs: &str) {
    let _ = writeln!(out, "$$\n{lhs} = {rhs}\n$$\n");
}

/// A block as a `bmatrix` when it is small and its entries short, else entry by entry
/// (nonzero ones only).
fn block(out: &mut String, pool: &Pool, sym: &str, rows: &[Vec<Id>], name: &dyn Fn(Sym) -> String) {
    let tex: Vec<Vec<String>> = rows
        .iter()
        .map(|r| r.iter().map(|&e| latex(pool, e, name)).collect())
        .collect();
    let ncols = rows.first().map_or(0, Vec::len);
    if rows.is_empty() || ncols == 0 {
        let _ = writeln!(out, "${sym}$ is empty.\n");
        return;
    }
    if rows.iter().flatten().all(|&e| pool.is_zero(e)) {
        let _ = writeln!(out, "${sym} = 0$ ({} × {ncols}).\n", rows.len());
        return;
    }
    let small = rows.len() <= MATRIX_DIM_MAX
        && ncols <= MATRIX_DIM_MAX
        && tex.iter().flatten().all(|t| t.len() <= MATRIX_ENTRY_MAX);
    if small {
        let body: Vec<String> = tex.iter().map(|r| r.join(" & ")).collect();
        math(
            out,
            sym,
            &format!(
                "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
                body.join(" \\\\ ")
            ),
        );
        return;
    }
    let _ = writeln!(
        out,
        "${sym}$ ({} × {ncols}), nonzero entries:\n",
        rows.len()
    );
    for (i, r) in tex.iter().enumerate() {
        for (j, t) in r.iter().enumerate() {
            if !pool.is_zero(rows[i][j]) {
                math(
                    out,
                    &format!("\\left({sym}\\right)_{{{},{}}}", i + 1, j + 1),
                    t,
                );
            }
        }
    }
}

/// The title, the sizes and names of the state, inputs and outputs, and the method.
fn header(out: &mut String, jac: &Jacobians, source_file: &str) {
    use crate::emit::escape::markdown_code;
    let m = &jac.model;
    let n = jac.n_speeds();
    let _ = writeln!(out, "# Linear model: `{}`\n", m.name);
    let _ = writeln!(
        out,
        "Derived symbolically by kanesim from {}. SI units throughout.\n",
        markdown_code(source_file)
    );
    let tex_list = |v: Vec<String>| {
        v.iter()
            .map(|s| format!("${}$", tex_name(s)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        out,
        "- state $x$ ({}): {}",
        2 * n,
        tex_list(jac.state_names())
    );
    let inputs: Vec<String> = m.inputs.iter().map(|i| i.name.clone()).collect();
    let _ = writeln!(
        out,
        "- inputs $w$ ({}): {}",
        inputs.len(),
        if inputs.is_empty() {
            "none".into()
        } else {
            tex_list(inputs)
        }
    );
    let outputs: Vec<String> = m.outputs.iter().map(|o| format!("`{}`", o.name)).collect();
    let _ = writeln!(
        out,
        "- outputs $y$ ({}): {}\n",
        outputs.len(),
        if outputs.is_empty() {
            "none".into()
        } else {
            outputs.join(", ")
        }
    );
    let _ = writeln!(
        out,
        "With the kinematical equations $\\dot q = Q$, the residual $R = f - M \\dot u$ (the speed \
         derivatives $\\dot u$ held as symbols) and the outputs $y = Y$, the linear model about \
         an operating point, where $M \\dot u = f$ is solved first, is\n"
    );
    let _ = writeln!(
        out,
        "$$\nA = \\begin{{bmatrix}} \\partial Q/\\partial x \\\\ M^{{-1}} \\partial R/\\partial x \\end{{bmatrix}}, \\quad \
         B = \\begin{{bmatrix}} \\partial Q/\\partial w \\\\ M^{{-1}} \\partial R/\\partial w \\end{{bmatrix}}, \\quad \
         C = \\frac{{\\partial Y}}{{\\partial x}} + \\frac{{\\partial Y}}{{\\partial \\dot u}} A_{{u}}, \\quad \
         D = \\frac{{\\partial Y}}{{\\partial w}} + \\frac{{\\partial Y}}{{\\partial \\dot u}} B_{{u}}\n$$\n"
    );
    let _ = writeln!(
        out,
        "where $A_u$, $B_u$ are the speed rows of $A$ and $B$. $M$ (below) and $f$ are those of `kanesim equations`; $M$ is never inverted symbolically.\n"
    );
}

/// Emits the Markdown document of the symbolic linear model `jac`; `source_file` is
/// named in the header.
pub fn emit_markdown(jac: &Jacobians, source_file: &str) -> String {
    let m = &jac.model;
    let name = |s: Sym| tex_sym(m, s);
    let n = jac.n_speeds();
    let mut out = String::new();
    header(&mut out, jac, source_file);
    if !jac.coord_values.is_empty() {
        let _ = writeln!(out, "## Driven and dependent coordinates (substituted)\n");
        for &(j, e) in &jac.coord_values {
            math(
                &mut out,
                &tex_name(&m.coords[j].name),
                &latex(&jac.pool, e, &name),
            );
        }
    }
    let blocks = jac.blocks();
    let mut roots: Vec<Id> = Vec::new();
    for r in 0..n {
        roots.extend_from_slice(&jac.mass[r][r..]);
    }
    roots.extend_from_slice(&jac.forcing);
    for b in blocks {
        for row in b {
            roots.extend_from_slice(row);
        }
    }
    let ops = op_count(&jac.pool, &roots);
    let z = LinearIntermediates::of(jac);
    let pool = &z.pool;
    let _ = writeln!(out, "## Intermediate variables\n");
    let _ = writeln!(
        out,
        "{}, the same as the M-file's; operation count of the mass matrix, the forcing and all \
         blocks over the shared expression graph: {ops}.\n",
        count(z.defs().len(), "intermediate variable")
    );
    for &(v, e) in z.defs() {
        math(&mut out, &format!("z_{{{v}}}"), &latex(pool, e, &name));
    }
    let syms = [
        (
            "\\partial Q/\\partial x",
            "Kinematical equations by the state",
        ),
        (
            "\\partial Q/\\partial w",
            "Kinematical equations by the inputs",
        ),
        ("\\partial R/\\partial x", "Residual by the state"),
        ("\\partial R/\\partial w", "Residual by the inputs"),
        ("\\partial Y/\\partial x", "Outputs by the state"),
        ("\\partial Y/\\partial w", "Outputs by the inputs"),
        (
            "\\partial Y/\\partial \\dot u",
            "Outputs by the speed derivatives",
        ),
    ];
    let mass: Vec<Vec<Id>> = (0..n)
        .map(|r| (0..n).map(|s| z.mass(r, s)).collect())
        .collect();
    let _ = writeln!(out, "## Mass matrix\n");
    block(&mut out, pool, "M", &mass, &name);
    let forcing: Vec<Vec<Id>> = z.forcing().iter().map(|&e| vec![e]).collect();
    let _ = writeln!(out, "## Forcing\n");
    block(&mut out, pool, "f", &forcing, &name);
    for (b, (sym, title)) in syms.iter().enumerate() {
        let _ = writeln!(out, "## {title}\n");
        block(&mut out, pool, sym, &z.block(b), &name);
    }
    out
}
