use super::*;

#[test]
fn the_default_grid_runs_from_0_to_10_mps_in_steps_of_5_cm_per_s() {
    let speeds = BicycleConfig::new(Path::new(BICYCLE_FILE)).speeds();
    assert_eq!(speeds.len(), 201);
    assert_eq!(speeds[0], 0.0);
    assert_eq!(speeds[200], 10.0);
    assert!((speeds[86] - 4.3).abs() < 1e-15);
}

#[test]
fn the_neutral_zeros_are_left_out_and_a_lean_eigenvalue_near_zero_is_kept() {
    let z = |re: f64, im: f64| Complex::new(re, im);
    // Smallest first: three neutral zeros, then a capsize eigenvalue passing through
    // zero (smaller than the rounding threshold), then the rest.
    let all = [
        z(0.0, 0.0),
        z(1e-15, 0.0),
        z(-2e-15, 0.0),
        z(3e-9, 0.0),
        z(-0.8, 4.0),
        z(-0.8, -4.0),
        z(-14.0, 0.0),
    ];
    assert_eq!(zeros_in(&all), 4);
    let kept = lean_and_steer(&all, 3);
    assert_eq!(
        kept,
        vec![z(-14.0, 0.0), z(-0.8, -4.0), z(-0.8, 4.0), z(3e-9, 0.0)]
    );
    assert_eq!(rightmost(&kept), (3e-9, false));
    assert_eq!(rightmost(&kept[..3]), (-0.8, true));
}

#[test]
fn a_model_without_a_forward_speed_is_refused_naming_the_parameter() {
    let config = BicycleConfig::new(Path::new("models/rolling_disc.mdl"));
    let err = open(&config).err().expect("the rolling disc has no `v`");
    assert!(err.to_string().contains("`v`"), "{err}");
}
