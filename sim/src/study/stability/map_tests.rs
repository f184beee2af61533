//! Shares and their merge; the JSON round trip.

use super::*;
use crate::study::helicopter::runs;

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
    let err = merge(&shares[..3]).unwrap_err().to_string();
    assert!(err.contains("no part declares share 4/4"), "{err}");
    let mut twice = shares.clone();
    twice.push(shares[0].clone());
    let err = merge(&twice).unwrap_err().to_string();
    assert!(
        err.contains("part p1 declares share 1/4, as p1 does"),
        "{err}"
    );
    let mut foreign = shares.clone();
    foreign[1].1.model_hash = "ffffffffffffffff".into();
    let err = merge(&foreign).unwrap_err().to_string();
    assert!(
        err.contains("part p2 was computed from another model text"),
        "{err}"
    );
}

#[test]
fn a_merge_refuses_incomplete_foreign_or_misdeclared_points_by_part() {
    let shares = |count: usize| -> Vec<(String, StabilityMap)> {
        (1..=count)
            .map(|k| (format!("p{k}"), part(Some(Shard { index: k, count }))))
            .collect()
    };
    let refused = |parts: &[(String, StabilityMap)], needle: &str| {
        let err = merge(parts).unwrap_err().to_string();
        assert!(err.contains(needle), "`{needle}` not in: {err}");
    };
    let mut p = shares(2);
    p[0].1.points[1].value = None;
    refused(
        &p,
        "part p1: point 1 (Ixx_f = 0.03, Mb2 = 0.121) has neither a value nor an error",
    );
    let mut p = shares(2);
    p[1].1.points[0].frequency_hz = None;
    refused(
        &p,
        "part p2: point 3 (Ixx_f = 0.02, Mb2 = 0.131) has a value but no `frequency_hz`",
    );
    let mut p = shares(2);
    p[1].1.points[0].value = Some(f64::NAN);
    refused(&p, "not a finite number");
    let mut p = shares(2);
    p[0].1.points[0].error = Some("no orbit".into());
    refused(&p, "has both a value and an error");
    let mut p = shares(2);
    p[0].1.points.pop();
    refused(
        &p,
        "part p1: point 2 (Ixx_f = 0.04, Mb2 = 0.121) of its share 1/2 is missing",
    );
    let mut p = shares(2);
    let extra = p[1].1.points[0].clone();
    p[0].1.points.push(extra);
    refused(
        &p,
        "part p1 has point 3 (Ixx_f = 0.02, Mb2 = 0.131), which its share 1/2 does not own",
    );
    let mut p = shares(2);
    let again = p[0].1.points[0].clone();
    p[0].1.points.push(again);
    refused(&p, "part p1 has point 0 (Ixx_f = 0.02, Mb2 = 0.121) twice");
    let mut p = shares(2);
    p[1].1.spec.fixed.push(("k_gz".into(), 3000.0));
    refused(&p, "part p2 has other `fixed` values");
    let mut p = shares(2);
    p[1].1.shard = Some(Shard { index: 2, count: 3 });
    refused(&p, "part p2 declares share 2/3 but p1 declares 1/2");
    // A failed point (its error, no value) is complete.
    let mut p = shares(2);
    p[0].1.points[0] = PointResult {
        index: 0,
        value: None,
        frequency_hz: None,
        error: Some("no periodic orbit".into()),
    };
    assert!(merge(&p).is_ok());
}

#[test]
fn a_point_field_of_the_wrong_type_is_malformed_not_missing() {
    let text = part(None)
        .to_json()
        .replacen("\"error\": null", "\"error\": 3", 1);
    let err = StabilityMap::from_json(&text, "m.json")
        .unwrap_err()
        .to_string();
    assert!(err.contains("m.json: `points.error`"), "{err}");
    let text = part(None)
        .to_json()
        .replacen("\"frequency_hz\": 1.5", "\"frequency_hz\": \"x\"", 1);
    let err = StabilityMap::from_json(&text, "m.json")
        .unwrap_err()
        .to_string();
    assert!(err.contains("m.json: `points.frequency_hz`"), "{err}");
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
    // and its largest multiplier (central differences at the Floquet tolerances, as
    // `kanesim floquet` computes them) must match the one of `kanesim floquet` at the same
    // parameters, about the orbit found by the vibration study's steady-state search.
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
    let mut m = runs::open(&model, &spec.overrides(0)).unwrap();
    let period = crate::linear::period_of(m.as_ref(), "psi").unwrap();
    // With gravity on, the helicopter settles on its skids: the Floquet analysis is taken
    // about the same orbit the map found.
    let x0 = m.values().initial.clone();
    let orbit = crate::study::helicopter::steady::steady_orbit(m.as_mut(), &x0, period).unwrap();
    m.values_mut().initial = orbit.x0;
    let f = crate::linear::floquet(m.as_mut(), period).unwrap();
    let top = f.multipliers[0].modulus;
    assert!(
        (from_map - top).abs() < 1e-5,
        "map {from_map}, floquet {top}"
    );
    assert!(from_map < 1.0, "{from_map}");
}

#[test]
fn an_axis_longer_than_a_map_can_have_is_refused_when_read() {
    let mut m = part(None);
    m.spec.x = GridAxis::linear("Ixx_f", 0.02, 0.04, MAX_AXIS_POINTS + 1);
    m.points.clear();
    let err = StabilityMap::from_json(&m.to_json(), "m.json")
        .unwrap_err()
        .to_string();
    assert!(err.contains("m.json: `x` has 61 values"), "{err}");
}

#[test]
fn verdicts_of_the_free_fuselage_do_not_follow_round_off() {
    // In the paper's set-up (free in space) the orbits have neutral directions in pairs,
    // whose computed multipliers sit a little above 1. Moving the fuselage mass by 3e-13
    // of itself, a round-off change, must leave every verdict and move no modulus by more
    // than a third of the threshold's margin.
    let model = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
    let literal = |sets: &[(String, f64)]| {
        crate::study::stability::default_maps(&model, 7, sets)
            .unwrap()
            .into_iter()
            .find(|m| m.name == "inertia_imbalance_paper_literal")
            .unwrap()
    };
    let (base, moved) = (
        literal(&[]),
        literal(&[("Mf".into(), 2.428 * (1.0 + 3e-13))]),
    );
    use crate::linear::periodic::STABLE_MODULUS;
    let margin = STABLE_MODULUS - 1.0;
    // Points 0 and 21 (Ixx_f = 0.01) are neutral, point 6 (Ixx_f = 0.12) unstable.
    for (index, stable) in [(0, true), (21, true), (6, false)] {
        let a = evaluate(&model, &base, index).value.unwrap();
        let b = evaluate(&model, &moved, index).value.unwrap();
        assert_eq!(a <= STABLE_MODULUS, stable, "point {index}: {a}");
        assert_eq!(b <= STABLE_MODULUS, stable, "point {index}: {b}");
        assert!((a - b).abs() < margin / 3.0, "point {index}: {a} vs {b}");
    }
}
