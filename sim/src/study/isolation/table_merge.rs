//! The merge of table shares ([`merge`]): each part must declare its share (`K/N`, every
//! share of one `N` exactly once), come from the same model and settings, and hold every
//! cell its share owns, complete (the best damping, the criterion, the RMS acceleration
//! and the line-of-sight jitter, finite), and no cell it does not own.

use super::{Cell, Response, Table};
use crate::study::StudyError;
use crate::study::shares::{DeclaredShare, check_shares};

/// Puts shares back together: every part must declare its share, the shares must be
/// every one of one count exactly once, every part must come from the same model and
/// settings as the first, and hold every cell of its share complete and no other. The
/// result is the whole table, byte for byte what an unsharded run writes. Errors name
/// the part (`part b.json declares share 2/2 but a.json declares 1/3`).
pub fn merge(parts: &[(String, Table)]) -> Result<Table, StudyError> {
    let declared: Vec<DeclaredShare<'_>> = parts
        .iter()
        .map(|(name, t)| DeclaredShare {
            part: name,
            shard: t.shard,
        })
        .collect();
    check_shares(&declared)?;
    let (first_name, first) = &parts[0];
    let mut whole = Table::empty(first.provenance.clone(), None);
    for (name, part) in parts {
        same_origin(name, part, first_name, first)?;
        matches_its_settings(name, part, &whole)?;
        let Some(shard) = part.shard else {
            return Err(StudyError::Failed(format!("part {name} declares no share")));
        };
        let owned = shard.cells(whole.n_cells());
        for c in 0..whole.n_cells() {
            let (i, j) = whole.indices(c);
            let at = format!(
                "the cell f_y = {} Hz, f_z = {} Hz",
                whole.f_y_hz[i], whole.f_z_hz[j]
            );
            if owned.contains(&c) {
                let cell = complete_cell(part, i, j).map_err(|what| {
                    format!(
                        "part {name}: {at} of its share {}/{} {what}; the part is incomplete",
                        shard.index, shard.count
                    )
                })?;
                whole.put(c, &cell);
            } else if has_any_value(part, i, j) {
                return Err(StudyError::Failed(format!(
                    "part {name} has a value for {at}, which its share {}/{} does not own",
                    shard.index, shard.count
                )));
            }
        }
    }
    whole.complete_best_c().map_err(|e| format!("merge: {e}"))?;
    Ok(whole)
}

/// The same model and every setting the same as the first part's; the error names the
/// first setting that differs.
fn same_origin(
    name: &str,
    part: &Table,
    first_name: &str,
    first: &Table,
) -> Result<(), StudyError> {
    let (p, f) = (&part.provenance, &first.provenance);
    if p.model != f.model || p.model_hash != f.model_hash {
        return Err(StudyError::Failed(format!(
            "part {name} was computed from another platform model than {first_name} \
             (`{}`, text hash {}, not `{}`, {})",
            p.model, p.model_hash, f.model, f.model_hash
        )));
    }
    if p.settings == f.settings {
        return Ok(());
    }
    let as_map = |s: &super::TableSettings| match serde_json::to_value(s) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    };
    let (ps, fs) = (as_map(&p.settings), as_map(&f.settings));
    let differing = fs
        .iter()
        .find(|(k, v)| ps.get(*k) != Some(*v))
        .map(|(k, v)| {
            let here = ps.get(k).map_or("nothing".to_string(), |x| x.to_string());
            format!("{k} = {here}, but {first_name} has {k} = {v}")
        })
        .unwrap_or_else(|| format!("other settings than {first_name}"));
    Err(StudyError::Failed(format!(
        "part {name} has {differing}: the parts of a table must be computed with the same settings"
    )))
}

/// The grids, candidates and criterion text are the ones its settings give.
fn matches_its_settings(name: &str, part: &Table, whole: &Table) -> Result<(), StudyError> {
    let what = if part.f_y_hz != whole.f_y_hz || part.f_z_hz != whole.f_z_hz {
        "its frequency grid"
    } else if part.c_candidates != whole.c_candidates {
        "its damping candidates"
    } else if part.criterion_definition != whole.criterion_definition {
        "its criterion definition"
    } else {
        return Ok(());
    };
    Err(StudyError::Failed(format!(
        "part {name}: {what} does not match its settings (`provenance.settings`)"
    )))
}

/// The cell `[i][j]` with every field a complete result needs, finite (the damping
/// positive, the others at least zero); otherwise what is wrong with it.
fn complete_cell(part: &Table, i: usize, j: usize) -> Result<Cell, StudyError> {
    let field = |name: &str, grid: &[Vec<Option<f64>>], positive: bool| {
        let v = grid[i][j].ok_or_else(|| format!("has no `{name}`"))?;
        let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
        if ok {
            Ok(v)
        } else {
            let bound = if positive { "> 0" } else { ">= 0" };
            Err(StudyError::Failed(format!(
                "has `{name}` = {v}, not a finite number {bound}"
            )))
        }
    };
    Ok(Cell {
        best_c: field("best_c", &part.best_c, true)?,
        best: Response {
            criterion: field("criterion", &part.criterion, false)?,
            rms_acceleration: field("rms_acceleration", &part.rms_acceleration, false)?,
            los_jitter_rad: field("los_jitter_rad", &part.los_jitter_rad, false)?,
        },
    })
}

/// True when any field of cell `[i][j]` has a value.
fn has_any_value(part: &Table, i: usize, j: usize) -> bool {
    [
        &part.best_c,
        &part.criterion,
        &part.rms_acceleration,
        &part.los_jitter_rad,
    ]
    .iter()
    .any(|g| g[i][j].is_some())
}
