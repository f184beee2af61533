//! Expression printers: one engine (`print.rs`) that walks the DAG and asks a style how
//! to write each construct, and the three styles — plain text (the M-file's MATLAB), LaTeX
//! (the Markdown documents) and Rust tokens (the generated module).

mod ir;
mod latex;
mod print;
mod rust;
mod text;

pub use latex::latex;
pub use rust::{SIGN_FN, ir_uses_sign, rust_tokens, rust_tokens_ir, sign_fn_item, uses_sign};
pub use text::{text, text_with_conditional};
