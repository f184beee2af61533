//! "Did you mean …?": the closest known name to a misspelt one, by a bounded edit
//! distance.

/// "did you mean `x`?" for the closest candidate within a small edit distance, else `fallback`.
///
/// Ties go to the candidate that sorts first. A model can have thousands of names and of
/// unknown names, so each candidate costs little: those whose length alone puts them out of
/// reach are skipped, and a distance is computed only as far as it can still win.
pub fn suggest_or<'a>(
    name: &str,
    candidates: impl Iterator<Item = &'a str>,
    fallback: &str,
) -> String {
    let limit = (name.len().max(2) / 3).max(1);
    let name: Vec<char> = name.chars().collect();
    let mut rows = (Vec::new(), Vec::new());
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        // A candidate can only win at a distance below the best's, or equal to it with a
        // name that sorts first.
        let reach = match best {
            Some((bd, bc)) if c < bc => bd,
            Some((0, _)) => continue,
            Some((bd, _)) => bd - 1,
            None => limit,
        };
        if let Some(d) = edit_distance_within(&name, c, reach, &mut rows) {
            best = Some((d, c));
        }
    }
    match best {
        Some((_, c)) => format!("did you mean `{c}`?"),
        None => fallback.to_string(),
    }
}

/// The edit distance (in characters) between `a` and `b` if it is at most `reach`, else
/// `None`; `rows` are reused buffers.
fn edit_distance_within(
    a: &[char],
    b: &str,
    reach: usize,
    rows: &mut (Vec<usize>, Vec<usize>),
) -> Option<usize> {
    // The distance is at least the difference in lengths.
    let b_len = b.chars().count();
    if a.len().abs_diff(b_len) > reach {
        return None;
    }
    let (prev, cur) = rows;
    prev.clear();
    prev.extend(0..=a.len());
    for (j, cb) in b.chars().enumerate() {
        cur.clear();
        cur.push(j + 1);
        for (i, ca) in a.iter().enumerate() {
            let sub = prev[i] + usize::from(*ca != cb);
            cur.push(sub.min(prev[i + 1] + 1).min(cur[i] + 1));
        }
        // No entry of a later row is smaller than the smallest of this one.
        if cur.iter().min().is_some_and(|&m| m > reach) {
            return None;
        }
        std::mem::swap(prev, cur);
    }
    let d = prev[a.len()];
    (d <= reach).then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plain dynamic programme, to compare with.
    fn edit_distance(a: &str, b: &str) -> usize {
        let a: Vec<char> = a.chars().collect();
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.iter().enumerate() {
            let mut cur = vec![i + 1];
            for (j, cb) in b.iter().enumerate() {
                let sub = prev[j] + usize::from(ca != cb);
                cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
            }
            prev = cur;
        }
        prev[b.len()]
    }

    #[test]
    fn the_bounded_distance_is_the_distance_within_reach() {
        let words = [
            "",
            "a",
            "ab",
            "ba",
            "abc",
            "length",
            "lenght",
            "lentgh",
            "len",
            "mass",
            "m",
            "omega",
            "omega_dot",
            "Ωmega",
            "ωmega",
            "kitten",
            "sitting",
            "theta1",
            "theta2",
        ];
        let mut rows = (Vec::new(), Vec::new());
        for a in words {
            let chars: Vec<char> = a.chars().collect();
            for b in words {
                let d = edit_distance(a, b);
                for reach in 0..8 {
                    let got = edit_distance_within(&chars, b, reach, &mut rows);
                    assert_eq!(got, (d <= reach).then_some(d), "{a:?} {b:?} within {reach}");
                }
            }
        }
    }

    #[test]
    fn the_suggestion_is_the_closest_then_the_first_in_order() {
        let fallback = "none";
        let pick = |name: &str, c: &[&str]| suggest_or(name, c.iter().copied(), fallback);
        assert_eq!(
            pick("lenght", &["mass", "length", "width"]),
            "did you mean `length`?"
        );
        // Equally close: the one that sorts first, in any order of the candidates.
        assert_eq!(pick("ab", &["ac", "aa"]), "did you mean `aa`?");
        assert_eq!(pick("ab", &["aa", "ac"]), "did you mean `aa`?");
        // Closer beats earlier in order.
        assert_eq!(
            pick("theta", &["aheta", "thetb", "theta"]),
            "did you mean `theta`?"
        );
        // Too far for a short name (one edit at most below six bytes).
        assert_eq!(pick("ab", &["cd", "abcd"]), fallback);
        assert_eq!(pick("x", &[]), fallback);
        // The reach is counted in bytes of the name, the distance in characters.
        assert_eq!(pick("ωmega", &["omega"]), "did you mean `omega`?");
    }

    #[test]
    fn the_suggestion_is_that_of_a_search_over_every_candidate() {
        // Every name of three letters from a small alphabet, against each other.
        let letters = ['a', 'b', 'é'];
        let mut names = vec![String::new()];
        for _ in 0..3 {
            let longer: Vec<String> = names
                .iter()
                .flat_map(|n| letters.iter().map(move |l| format!("{n}{l}")))
                .collect();
            names.extend(longer);
        }
        names.sort();
        names.dedup();
        let candidates: Vec<&str> = names.iter().map(String::as_str).step_by(3).collect();
        for name in &names {
            let limit = (name.len().max(2) / 3).max(1);
            let expected = candidates
                .iter()
                .map(|c| (edit_distance(name, c), *c))
                .filter(|(d, _)| *d <= limit)
                .min()
                .map_or("none".to_string(), |(_, c)| format!("did you mean `{c}`?"));
            let mut reversed = candidates.clone();
            reversed.reverse();
            for order in [&candidates, &reversed] {
                assert_eq!(
                    suggest_or(name, order.iter().copied(), "none"),
                    expected,
                    "{name}"
                );
            }
        }
    }
}
