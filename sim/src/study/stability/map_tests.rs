//! Shares and their merge; the JSON round trip.

use super::*;

fn spec() -> MapSpec {
    MapSpec {
        name: "m".into(),
        title: "t".into(),
        fixed: vec![("Omega_t".into(), 0.0)],
        x: GridAxis::linear("Ixx_f", 0.02, 0.04, 3),
        y: GridAxis::linear("Mb2", 0.121, 0.131, 2),
        measure: Measure::Stability,
    }
}

fn point(index: usize) -> PointResult {
    PointResult {
        index,
        value: Some(0.99 + index as f64 * 1e-3),
        frequency_hz: Some(1.5),
        error: None,
    }
}

fn part(shard: Option<Shard>) -> StabilityMap {
    let s = spec();
    let range = shard.map_or(0..s.len(), |sh| sh.cells(s.len()));
    StabilityMap {
        spec: s,
        model: "models/calibre3.mdl".into(),
        model_hash: "0123456789abcdef".into(),
        shard,
        points: range.map(point).collect(),
    }
}

#[test]
fn shares_merge_into_the_whole_map_byte_for_byte() {
    let whole = part(None);
    let shares: Vec<(String, StabilityMap)> = (1..=4)
        .map(|k| {
            let s = Shard { index: k, count: 4 };
            let text = part(Some(s)).to_json();
            (
                format!("p{k}"),
                StabilityMap::from_json(&text, "p").unwrap(),
            )
        })
        .collect();
    let merged = merge(&shares).unwrap();
    assert_eq!(merged.to_json(), whole.to_json());
    // A missing share, a repeated share, a foreign model are refused.
    assert!(merge(&shares[..3]).unwrap_err().contains("in no share"));
    let mut twice = shares.clone();
    twice.push(shares[0].clone());
    assert!(merge(&twice).unwrap_err().contains("in two shares"));
    let mut foreign = shares.clone();
    foreign[1].1.model_hash = "ffffffffffffffff".into();
    assert!(
        merge(&foreign)
            .unwrap_err()
            .contains("another map or model")
    );
}

#[test]
fn points_follow_the_grid_row_major() {
    let s = spec();
    let o = s.overrides(4);
    assert_eq!(o[1], ("Ixx_f".to_string(), 0.03));
    assert_eq!(o[2], ("Mb2".to_string(), 0.131));
    let m = part(None);
    assert_eq!(m.at(1, 1).map(|p| p.index), Some(4));
}
