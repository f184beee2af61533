//! `signal NAME ["description"]`: a function of time supplied at run time.
//!
//! A signal declares three names in the shared namespace — `NAME`, `NAME_dot` and
//! `NAME_ddot`, its value and first and second time derivatives — and becomes three
//! inputs, appended after the inputs declared with `input`, each marked with its
//! [`SignalSlot`]. Expressions use them as inputs, so a signal may appear wherever an
//! input may.

use super::Lowerer;
use super::resolve::Sym;
use crate::ast::{File, Ident, Stmt};
use crate::ir::{self, SignalSlot, signal_slot_names};

/// What each slot is, for the "defined twice" label.
const SLOT_WHAT: [&str; 3] = [
    "a signal",
    "the rate of signal",
    "the acceleration of signal",
];

/// Declares every signal's three names, in file order, and enters them in the symbol
/// table as inputs numbered from `first_input`. A name that is reserved or taken is
/// reported and left out of the table; the signal keeps its slots, so the numbering of
/// the others holds.
pub fn declare<'f>(
    lw: &mut Lowerer,
    file: &'f File,
    first_input: usize,
) -> Vec<(&'f Ident, &'f Option<String>)> {
    let mut out = Vec::new();
    for s in &file.stmts {
        let Stmt::Signal(name, doc) = s else { continue };
        let base = first_input + 3 * out.len();
        for (order, slot) in signal_slot_names(&name.name).into_iter().enumerate() {
            let ok = if order == 0 {
                lw.declare(name, SLOT_WHAT[0])
            } else {
                let what = format!("{} `{}`", SLOT_WHAT[order], name.name);
                lw.declare_name(&slot, name.span, &what, Some(&name.name))
            };
            if ok {
                lw.syms.insert(slot, Sym::Signal(base + order, order as u8));
            }
        }
        out.push((name, doc));
    }
    out
}

/// Appends the three input slots of each declared signal to `inputs` and returns the
/// signals of the IR.
pub fn lower(
    signals: &[(&Ident, &Option<String>)],
    inputs: &mut Vec<ir::Input>,
) -> Vec<ir::Signal> {
    let mut out = Vec::new();
    for (k, (name, doc)) in signals.iter().enumerate() {
        let base = inputs.len();
        let docs = [
            (*doc).clone(),
            Some(format!("first time derivative of signal `{}`", name.name)),
            Some(format!("second time derivative of signal `{}`", name.name)),
        ];
        for (order, (slot, doc)) in signal_slot_names(&name.name)
            .into_iter()
            .zip(docs)
            .enumerate()
        {
            inputs.push(ir::Input {
                name: slot,
                value: 0.0,
                unit: None,
                doc,
                signal: Some(SignalSlot {
                    signal: k,
                    order: order as u8,
                }),
            });
        }
        out.push(ir::Signal {
            name: name.name.clone(),
            doc: (*doc).clone(),
            inputs: [base, base + 1, base + 2],
        });
    }
    out
}
