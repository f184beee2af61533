//! The document's size stays polynomial in the model's: a chain's kinematics, printed
//! as trees, once grew exponentially with its length.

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
