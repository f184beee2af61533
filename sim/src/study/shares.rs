//! The shares a merge is given: each part declares which share it is (`K/N`); together
//! they must be every share of one `N`, each exactly once. Checked before any value is
//! looked at, so that a wrong part is named with what is wrong with it.

use std::collections::BTreeMap;

use crate::study::StudyError;
use crate::study::isolation::table::Shard;

/// How many missing shares an error lists.
const MISSING_SHOWN: usize = 5;

/// One part of a merge as it declares itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DeclaredShare<'a> {
    /// The part's name (its file path), for messages.
    pub part: &'a str,
    /// The share it declares; `None`: a whole result, not a share.
    pub shard: Option<Shard>,
}

/// Checks that `parts` declare shares `1/N`, …, `N/N` of one `N`, each exactly once;
/// returns `N`. The error names the part and what is wrong (`part b.json declares share
/// 2/2 but a.json declares 1/3`).
pub fn check_shares(parts: &[DeclaredShare<'_>]) -> Result<usize, StudyError> {
    let first = parts.first().ok_or("a merge needs at least one part")?;
    let shard_of = |p: &DeclaredShare<'_>| {
        p.shard.ok_or_else(|| {
            format!(
                "part {} declares no share (`shard`): it is a whole result, not a share to merge",
                p.part
            )
        })
    };
    for p in parts {
        let s = shard_of(p)?;
        if s.index == 0 || s.index > s.count {
            return Err(StudyError::Failed(format!(
                "part {} declares share {}/{}, which is no share (K/N needs 1 <= K <= N)",
                p.part, s.index, s.count
            )));
        }
    }
    let count = shard_of(first)?.count;
    let mut owner: BTreeMap<usize, &str> = BTreeMap::new();
    for p in parts {
        let s = shard_of(p)?;
        if s.count != count {
            return Err(StudyError::Failed(format!(
                "part {} declares share {}/{} but {} declares {}/{count}",
                p.part,
                s.index,
                s.count,
                first.part,
                shard_of(first)?.index
            )));
        }
        if let Some(earlier) = owner.insert(s.index, p.part) {
            return Err(StudyError::Failed(format!(
                "part {} declares share {}/{count}, as {earlier} does: each share must be given once",
                p.part, s.index
            )));
        }
    }
    if owner.len() < count {
        // The first few missing (N may be large: it is what the parts say).
        let missing: Vec<String> = (1..=count)
            .filter(|k| !owner.contains_key(k))
            .take(MISSING_SHOWN)
            .map(|k| format!("{k}/{count}"))
            .collect();
        let more = if count - owner.len() > MISSING_SHOWN {
            format!(" and {} more", count - owner.len() - MISSING_SHOWN)
        } else {
            String::new()
        };
        return Err(StudyError::Failed(format!(
            "no part declares share {}{more} (its values would be missing: no value for them)",
            missing.join(", ")
        )));
    }
    Ok(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(part: &str, index: usize, count: usize) -> DeclaredShare<'_> {
        DeclaredShare {
            part,
            shard: Some(Shard { index, count }),
        }
    }

    #[test]
    fn every_share_of_one_count_exactly_once() {
        assert_eq!(
            check_shares(&[part("b", 2, 2), part("a", 1, 2)]).unwrap(),
            2
        );
        let err = check_shares(&[part("a.json", 1, 3), part("b.json", 2, 2)])
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            "part b.json declares share 2/2 but a.json declares 1/3"
        );
        let err = check_shares(&[part("a.json", 2, 2), part("b.json", 2, 2)])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("part b.json declares share 2/2, as a.json does"),
            "{err}"
        );
        let err = check_shares(&[part("a.json", 1, 3), part("b.json", 3, 3)])
            .unwrap_err()
            .to_string();
        assert!(err.contains("no part declares share 2/3"), "{err}");
        let whole = DeclaredShare {
            part: "w.json",
            shard: None,
        };
        let err = check_shares(&[part("a.json", 1, 2), whole])
            .unwrap_err()
            .to_string();
        assert!(err.contains("part w.json declares no share"), "{err}");
        for (index, count) in [(0, 2), (0, 0), (3, 2)] {
            let err = check_shares(&[part("a.json", 1, 2), part("z.json", index, count)]);
            let err = err.unwrap_err().to_string();
            assert!(
                err.contains(&format!(
                    "part z.json declares share {index}/{count}, which is no share"
                )),
                "{err}"
            );
        }
        assert!(check_shares(&[]).is_err());
        // A huge N is a missing-shares error, not an allocation of N slots.
        let err = check_shares(&[part("a.json", 1, usize::MAX)])
            .unwrap_err()
            .to_string();
        assert!(err.contains("no part declares share 2/"), "{err}");
        assert!(err.contains("more"), "{err}");
    }
}
