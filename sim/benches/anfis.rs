//! ANFIS training speed: epochs per second of Jang's hybrid rule on Jang's Example 4
//! (Mackey–Glass, 4 inputs, 16 rules, 500 pairs) and on the paper's system (2 inputs,
//! 3 gbell functions each, paired rules) with 400 samples; plus the full 500-epoch
//! Example 4 run (target: under 2 s).

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sim::anfis::{Anfis, MfKind, Order, RuleKind, Samples, Structure, TrainOptions, jang, train};

/// The paper's 2-input, 3-MF system on a 20 x 20 grid of (fy, fz) with a smooth target.
fn paper_data() -> Samples {
    let mut x = Vec::new();
    let mut y = Vec::new();
    for i in 0..20 {
        for k in 0..20 {
            let (fy, fz) = (1.0 + 0.5 * f64::from(i), 2.0 + 0.4 * f64::from(k));
            x.extend([fy, fz]);
            y.push(300.0 + 40.0 * (0.3 * fy).sin() * (0.25 * fz).cos() + 2.0 * fz);
        }
    }
    Samples::new(2, x, y).expect("consistent shapes")
}

fn system(mfs: usize, rules: RuleKind, names: &[&str], data: &Samples) -> Anfis {
    let s = Structure {
        mfs: vec![mfs],
        mf_kind: MfKind::Gbell,
        rules,
        order: Order::First,
    };
    let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    Anfis::initial(&s, &names, "y", data).expect("valid structure")
}

fn run(fis: &Anfis, trn: &Samples, chk: Option<&Samples>, epochs: usize) -> f64 {
    let mut m = fis.clone();
    let opts = TrainOptions {
        epochs,
        ..Default::default()
    };
    let report = train(&mut m, trn, chk, &opts, |_| {}).expect("training runs");
    report.epochs[report.best_epoch - 1].train_rmse
}

fn benches(c: &mut Criterion) {
    let (trn, chk) = jang::mackey_glass_pairs();
    let mg = system(2, RuleKind::Grid, &["x_18", "x_12", "x_6", "x"], &trn);
    let paper = paper_data();
    let fig6 = system(3, RuleKind::Paired, &["fy", "fz"], &paper);
    let fig6_grid = system(3, RuleKind::Grid, &["fy", "fz"], &paper);

    let mut g = c.benchmark_group("anfis_epochs");
    g.throughput(Throughput::Elements(20));
    g.bench_function("example4_mackey_glass_16_rules_500_pairs", |b| {
        b.iter(|| run(black_box(&mg), &trn, Some(&chk), 20))
    });
    g.bench_function("paper_2_inputs_3_mfs_paired_400_samples", |b| {
        b.iter(|| run(black_box(&fig6), &paper, None, 20))
    });
    g.bench_function("paper_2_inputs_3_mfs_grid_400_samples", |b| {
        b.iter(|| run(black_box(&fig6_grid), &paper, None, 20))
    });
    g.finish();

    // The errors of the timed 500-epoch run, for the side-by-side table with
    // anfis-toolbox (bench/peers/anfis_peer.py trains on the same pairs).
    let mut m = mg.clone();
    let opts = TrainOptions {
        epochs: 500,
        ..Default::default()
    };
    let report = train(&mut m, &trn, Some(&chk), &opts, |_| {}).expect("training runs");
    let best = &report.epochs[report.best_epoch - 1];
    let checksum: f64 = [&trn.x, &trn.y, &chk.x, &chk.y]
        .iter()
        .flat_map(|v| v.iter())
        .sum();
    println!(
        "example4_500_epochs errors: train_rmse {:.6} check_rmse {:.6} best_epoch {} data_checksum {checksum:.12}",
        best.train_rmse,
        best.check_rmse.unwrap_or(f64::NAN),
        report.best_epoch
    );

    let mut g = c.benchmark_group("anfis_full_run");
    g.sample_size(10);
    g.bench_function("example4_500_epochs", |b| {
        b.iter(|| run(black_box(&mg), &trn, Some(&chk), 500))
    });
    g.finish();
}

criterion_group!(anfis, benches);
criterion_main!(anfis);
