//! The document's size stays polynomial in the model's: a chain's kinematics, printed
//! as trees, once grew exponentially with its length; and what it prints beyond the
//! dynamics (the switching functions) is named as the generated Rust names it.

use super::*;
use crate::kane::ops_tests::pendulum_cart_source;

/// The Markdown document of the `n`-link pendulum on a cart.
fn document(n: usize) -> String {
    let model = modeldsl::compile(&pendulum_cart_source(n), "chain.mdl").unwrap();
    let eq = crate::kane::derive(&model).unwrap();
    let z = Intermediates::of(&eq);
    emit_markdown(&eq, &z, "chain.mdl")
}

/// The document's "Kinematics" section.
fn kinematics_section(doc: &str) -> &str {
    let start = doc.find("## Kinematics").expect("a kinematics section");
    let end = start + doc[start..].find("</details>").expect("its end");
    &doc[start..end]
}

#[test]
fn a_long_chains_document_grows_polynomially() {
    // Doubling the links: the kinematics list some 6 n² partials (×4), the dynamics' op
    // count grows as n^2.4 (×5.3); as trees the kinematics printed 2.3 MB at 14 links
    // and doubled with each link. Checked 8 → 16 before 32 is built.
    let mut docs = vec![document(8)];
    for n in [16, 32] {
        docs.push(document(n));
        let [a, b] = [&docs[docs.len() - 2], &docs[docs.len() - 1]];
        let (ka, kb) = (kinematics_section(a).len(), kinematics_section(b).len());
        assert!(
            kb < 6 * ka,
            "kinematics, {} to {n} links: {ka} to {kb} bytes",
            n / 2
        );
        assert!(
            b.len() < 8 * a.len(),
            "document: {} to {} bytes",
            a.len(),
            b.len()
        );
    }
    let all: Vec<usize> = docs.iter().map(String::len).collect();
    assert!(all[2] < 2_000_000, "32 links: {} bytes", all[2]);
    // No displayed equation is a giant tree: every line is short.
    let longest = docs[2].lines().map(str::len).max().unwrap();
    assert!(longest < 5_000, "a line of {longest} bytes");
}

#[test]
fn the_kinematics_define_their_own_intermediates_before_using_them() {
    let doc = document(4);
    let kin = kinematics_section(&doc);
    // The equations, after the introduction (which names the range of the own ones).
    let section = doc.find("## Kinematics").unwrap();
    let (start, end) = (
        section + kin.find("<details>").unwrap(),
        section + kin.len(),
    );
    // Every z_k they use is defined in the document, its own before their use.
    let defined_at = |k: u32| doc.find(&format!("\nz_{{{k}}} = "));
    let mut own = 0;
    for (at, _) in doc[start..end].match_indices("z_{") {
        let used = start + at;
        let k: u32 = doc[used + 3..].split_once('}').unwrap().0.parse().unwrap();
        let def = defined_at(k).unwrap_or_else(|| panic!("z_{k} is not defined"));
        assert!(def < used, "z_{k} is used before its definition");
        own += usize::from(def > start);
    }
    assert!(
        own > 0,
        "the 4-link chain's kinematics name subexpressions of their own"
    );
}

#[test]
fn the_switching_functions_share_their_intermediates_numbers_with_the_rust() {
    // calibre3's skid contacts: the document defines the switching functions'
    // intermediates with the numbers the generated `switches` computes, each once.
    let src = include_str!("../../../models/calibre3.mdl");
    let out = crate::generate(src, "calibre3.mdl").unwrap();
    let section = {
        let start = out.markdown.find("## Switching functions").unwrap();
        let end = start + out.markdown[start..].find("\n## ").unwrap();
        &out.markdown[start..end]
    };
    let in_doc: Vec<u32> = section
        .lines()
        .filter_map(|l| l.strip_prefix("z_{")?.split_once("} = "))
        .map(|(k, _)| k.parse().unwrap())
        .collect();
    let body = &out.rust[out.rust.find("pub fn switches(").unwrap()..];
    let body = &body[..body.find("\n}\n").unwrap()];
    let in_rust: Vec<u32> = body
        .lines()
        .filter_map(|l| l.trim().strip_prefix("let z")?.split_once(" = "))
        .filter_map(|(k, _)| k.parse().ok())
        .collect();
    assert!(in_doc.len() > 20, "{} intermediates", in_doc.len());
    assert_eq!(in_doc, in_rust);
    // Numbered after the dynamics' and the outputs', so no number means two things.
    let z = Intermediates::of(&out.equations);
    let first = (z.dynamics_defs().len() + z.output_defs().len()) as u32 + 1;
    assert_eq!(in_doc[0], first);
    assert!(in_doc.windows(2).all(|w| w[1] == w[0] + 1));
    // Every switching function is printed with them, none as a tree.
    assert_eq!(section.matches("g_{").count(), out.equations.switches.len());
    assert!(section.lines().all(|l| l.len() < 400), "a long line");
}
