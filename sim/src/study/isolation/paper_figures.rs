//! The report's section against the paper's Figs 9–11: the rigid camera's start-up and
//! residual, the dominant frequencies, the ANFIS against the passive damper in the first
//! half second (with the labelled look-ahead variant), and the decay rate a tenfold fall
//! within that half second needs, against the modes that could supply it.

use std::fmt::Write;

use super::IsolationStudy;
use super::closed_loop::Strategy;
use super::decay;
use super::metrics::AxisMetrics;

/// The paper's Fig. 9 figures: the camera without isolation reaches 5 mm in the first
/// half second, then keeps a residual vibration of about 0.5 mm.
const PAPER_RIGID_FIRST_HALF_MM: f64 = 5.0;
/// See [`PAPER_RIGID_FIRST_HALF_MM`].
const PAPER_RIGID_RESIDUAL_MM: f64 = 0.5;

/// Writes the section.
pub(super) fn paper_section(s: &mut String, study: &IsolationStudy) {
    let _ = writeln!(s, "## Against the paper's Figs 9–11\n");
    let Some(sc) = study.scenario("paper_free") else {
        return;
    };
    let (Some(rigid), Some(anfis), Some(nominal), Some(best)) = (
        sc.run(Strategy::Rigid),
        sc.run(Strategy::Anfis),
        sc.run(Strategy::PassiveNominal),
        sc.run(Strategy::PassiveBest),
    ) else {
        return;
    };
    let rz = &rigid.metrics.camera_z;
    let _ = writeln!(
        s,
        "- **Fig. 9 (no isolation).** Paper: the camera's z reaches {PAPER_RIGID_FIRST_HALF_MM} mm in \
         the first 0.5 s, then ~{PAPER_RIGID_RESIDUAL_MM} mm. Here (rigid mount, paper_free scenario): \
         peak {:.3} mm in 0–0.5 s, peak {:.3} mm from 1 s on. {}",
        rz.peak_0_0p5_m * 1e3,
        rz.peak_steady_m * 1e3,
        verdict_fig9(rz)
    );
    isolation_statement(s, study, sc);
    decay_statement(s, study);
    let tz: Vec<String> = anfis
        .schedule
        .iter()
        .filter_map(|d| d.f_z_hz.map(|f| format!("{f:.2}")))
        .collect();
    let _ = writeln!(
        s,
        "- **Fig. 10 (dominant frequencies in z).** The FFT of each 0.5 s window gives f_z = {} Hz.",
        tz.join(", ")
    );
    let (a, n, b) = (
        &anfis.metrics.camera_z,
        &nominal.metrics.camera_z,
        &best.metrics.camera_z,
    );
    let _ = writeln!(
        s,
        "- **Fig. 11 (ANFIS against passive).** Paper: the passive damper is worse in the first \
         0.5 s; after 1 s both keep the camera near zero. Here, camera z std in 0–0.5 s: ANFIS \
         {:.3} mm, passive nominal {:.3} mm, best passive {:.3} mm; from 1 s on: {:.3}, {:.3}, \
         {:.3} mm. In the first half second the ANFIS and the nominal damper use the same C: no \
         FFT exists before the first window ends, so the loop cannot have the paper's \
         first-half-second advantage.",
        a.std_0_0p5_m * 1e3,
        n.std_0_0p5_m * 1e3,
        b.std_0_0p5_m * 1e3,
        a.std_steady_m * 1e3,
        n.std_steady_m * 1e3,
        b.std_steady_m * 1e3,
    );
    if let Some(la) = sc.run(Strategy::AnfisLookAhead) {
        let first = la.schedule.first().map_or(f64::NAN, |d| d.c);
        let l = &la.metrics.camera_z;
        let _ = writeln!(
            s,
            "- **Look-ahead variant (labelled: no real loop can do it).** Given the FFT of the \
             recorded drive's own first window before it happens, the ANFIS would start at C = \
             {first:.2} N s/m: camera z std in 0–0.5 s {:.3} mm ({} the nominal damper's {:.3} \
             mm).",
            l.std_0_0p5_m * 1e3,
            if l.std_0_0p5_m < n.std_0_0p5_m {
                "below"
            } else {
                "not below"
            },
            n.std_0_0p5_m * 1e3
        );
    }
    let _ = writeln!(s);
}

/// The rigid camera's residual against the paper's, and the isolated camera's at every
/// constant damping from 1 to 4 N s/m that the best-passive search tried.
fn isolation_statement(s: &mut String, study: &IsolationStudy, sc: &super::ScenarioResult) {
    let Some(rigid) = sc.run(Strategy::Rigid) else {
        return;
    };
    let r = rigid.metrics.camera_z.std_steady_m;
    let cut = 2.0 * study.platform.isolator_hz().into_iter().fold(0.0, f64::max);
    let points: Vec<String> = sc
        .passive_sweep
        .iter()
        .filter(|p| (1.0..=4.0 + 1e-9).contains(&p.c))
        .map(|p| {
            format!(
                "C = {:.2}: {:.3} mm ({:.2}×)",
                p.c,
                p.z_std_steady_m * 1e3,
                p.z_std_steady_m / r
            )
        })
        .collect();
    let nominal_low = sc.run(Strategy::PassiveNominal).map_or(f64::NAN, |run| {
        super::ranking::low_share_of(run, cut, &[super::platform::names::CAMERA[1]])
    });
    let z_only = [super::platform::names::CAMERA[1]];
    let rigid_low = super::ranking::low_share_of(rigid, cut, &z_only);
    let above = |std: f64, low: f64| std * (1.0 - low).max(0.0).sqrt();
    let (rigid_above, nominal_above) = (
        above(r, rigid_low),
        sc.run(Strategy::PassiveNominal).map_or(f64::NAN, |run| {
            above(run.metrics.camera_z.std_steady_m, nominal_low)
        }),
    );
    let worst = sc
        .passive_sweep
        .iter()
        .filter(|p| (1.0..=4.0 + 1e-9).contains(&p.c))
        .map(|p| p.z_std_steady_m / r)
        .fold(f64::NAN, f64::max);
    let _ = writeln!(
        s,
        "- **Residual and isolation.** Rigid camera z std from 1 s on: {:.3} mm ({} the 0.3–1 mm \
         band around the paper's ~{PAPER_RIGID_RESIDUAL_MM} mm; the imbalance is capped by the \
         {}° attitude limit); {:.0} % of the rigid camera's power from 1 s on lies below {cut:.1} \
         Hz. Isolated, constant C from 1 to 4 N s/m: {}; at most {:.2}× the rigid figure ({} the \
         0.3× asked). Under the nominal damper {:.0} % of the camera's z power from 1 s on lies \
         below {cut:.1} Hz, where the isolator reduces motion little or amplifies it (rigid: \
         {:.0} %). Above {cut:.1} Hz alone (the z std scaled by the spectral share above), the \
         camera's z std from 1 s on is {:.4} mm rigid and {:.4} mm under the nominal damper \
         ({:.3}×).",
        r * 1e3,
        if (0.3e-3..=1e-3).contains(&r) {
            "inside"
        } else {
            "outside"
        },
        super::scenarios::MAX_ATTITUDE_DEG,
        super::ranking::low_share(rigid, cut) * 100.0,
        points.join(", "),
        worst,
        if worst <= 0.3 { "within" } else { "not within" },
        nominal_low * 100.0,
        rigid_low * 100.0,
        rigid_above * 1e3,
        nominal_above * 1e3,
        nominal_above / rigid_above
    );
}

/// The decay rate a tenfold fall within the first window needs, the source's apparent
/// rate in each one-way scenario, and the platform's modes that reach it.
fn decay_statement(s: &mut String, study: &IsolationStudy) {
    let need = decay::required_rate();
    let sources: Vec<String> = study
        .scenarios
        .iter()
        .filter(|sc| sc.mount.max_attitude_rad.is_some())
        .map(|sc| {
            format!(
                "{} {:.2} 1/s",
                sc.scenario.name,
                decay::apparent_rate(&sc.mount)
            )
        })
        .collect();
    let modes = &study.platform.modes_nominal;
    let list = |m: &[&decay::ModeDecay]| -> String {
        let parts: Vec<String> = m
            .iter()
            .map(|d| format!("{:.2} Hz at {:.2} 1/s", d.frequency_hz, d.decay_per_s))
            .collect();
        if parts.is_empty() {
            "none".into()
        } else {
            parts.join(", ")
        }
    };
    let fast: Vec<&decay::ModeDecay> = modes.iter().filter(|d| d.decay_per_s >= need).collect();
    let all: Vec<&decay::ModeDecay> = modes.iter().collect();
    let _ = writeln!(
        s,
        "- **What a tenfold fall in 0.5 s needs.** A decay rate of at least ln 10 / 0.5 s = \
         {need:.2} 1/s. With a rigid mount the camera follows the mount, so only the source can \
         supply it: the helicopter drive's own motion falls from its first window to its second \
         at an apparent rate of {} (a negative rate would mean it grows). The platform's modes at the \
         nominal C = {} N s/m: {}; those fast enough: {}. They can shorten the isolated \
         camera's own transient, not the drive's.",
        if sources.is_empty() {
            "n/a".to_string()
        } else {
            sources.join(", ")
        },
        study.loop_settings.c_nominal,
        list(&all),
        list(&fast)
    );
}

fn verdict_fig9(rz: &AxisMetrics) -> &'static str {
    let first = rz.peak_0_0p5_m * 1e3;
    let residual = rz.peak_steady_m * 1e3;
    if first > residual * 2.0 {
        "A start-up transient larger than the residual vibration, as in the paper."
    } else {
        "No start-up transient larger than the residual vibration: the paper's Fig. 9 shape is not reproduced."
    }
}
