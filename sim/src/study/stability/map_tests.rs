//! Shares and their merge; the JSON round trip.

use super::*;
use crate::study::vibration::cases;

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

#[test]
fn a_map_point_agrees_with_a_floquet_run_of_its_parameters() {
    // A balanced rotor on the ground: the orbit the map's shooting finds is the rest state,
    // and its largest multiplier (finite-difference monodromy) must match the one of the
    // variational equations (`kanesim floquet`) at the same parameters.
    let model = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
    let spec = MapSpec {
        name: "check".into(),
        title: "t".into(),
        fixed: vec![
            ("Omega_t".into(), 0.0),
            ("support".into(), 1.0),
            ("ctrl".into(), 0.0),
        ],
        x: GridAxis::linear("Ixx_f", 0.03, 0.03, 1),
        y: GridAxis::linear("Mb2", 0.121, 0.121, 1),
        measure: Measure::Stability,
    };
    let point = evaluate(&model, &spec, 0);
    let from_map = point.value.unwrap_or_else(|| panic!("{point:?}"));
    let mut m = cases::open(&model, &spec.overrides(0)).unwrap();
    let period = crate::linear::period_of(m.as_ref(), "psi").unwrap();
    // With gravity on, the helicopter settles on its skids: the variational equations are
    // taken about the same orbit the map found.
    let (orbit, _) = crate::study::vibration::steady::shoot(m.as_mut(), period).unwrap();
    m.values_mut().initial = orbit.x0;
    let f = crate::linear::floquet(m.as_mut(), period).unwrap();
    let top = f.multipliers[0].modulus;
    assert!(
        (from_map - top).abs() < 1e-5,
        "map {from_map}, floquet {top}"
    );
    assert!(from_map < 1.0, "{from_map}");
}
