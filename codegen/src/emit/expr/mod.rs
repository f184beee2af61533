//! Expression printers: one engine (`print.rs`) that walks the DAG and asks a style how
//! to write each construct, and the three styles — plain text (the M-file's MATLAB), LaTeX
//! (the Markdown documents) and Rust, as tokens or as `syn` expressions (the generated
//! module).

mod ir;
mod latex;
mod print;
mod rust;
mod syn_rust;
mod text;

pub use latex::latex;
pub use rust::{SIGN_FN, ir_uses_sign, rust_tokens, rust_tokens_ir, sign_fn_item, uses_sign};
pub use syn_rust::{path, rust_syn};
pub use text::{text, text_with_conditional};
