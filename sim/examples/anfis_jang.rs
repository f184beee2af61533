//! Reproduces Jang's (1993) Examples 1 and 4 and draws the RMSE curves for docs/ANFIS.md.
//!
//! Usage: `cargo run --release -p sim --example anfis_jang -- docs/img/anfis_jang.svg`
//! (prints the figures quoted in docs/ANFIS.md on stdout; a `.png` name writes a PNG).

use plotters::coord::Shift;
use plotters::prelude::*;
use sim::anfis::{
    Anfis, MfKind, Order, RuleKind, Samples, Structure, TrainOptions, TrainReport, jang, train,
};
use sim::plot::picture::FONT_FAMILY;
use sim::plot::{Drawing, PlotError, write_picture};

fn fit(
    mfs: usize,
    names: &[&str],
    trn: &Samples,
    chk: Option<&Samples>,
    epochs: usize,
    k0: f64,
) -> TrainReport {
    let s = Structure {
        mfs: vec![mfs],
        mf_kind: MfKind::Gbell,
        rules: RuleKind::Grid,
        order: Order::First,
    };
    let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    let mut fis = Anfis::initial(&s, &names, "y", trn).expect("structure");
    let o = TrainOptions {
        epochs,
        initial_step: k0,
        ..Default::default()
    };
    train(&mut fis, trn, chk, &o, |_| {}).expect("training")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "anfis_jang.svg".into());
    let sinc = jang::sinc_surface();
    let ex1_default = fit(4, &["x", "y"], &sinc, None, 250, 0.01);
    let ex1_big = fit(4, &["x", "y"], &sinc, None, 250, 0.5);
    let (trn, chk) = jang::mackey_glass_pairs();
    let ex4 = fit(2, &["a", "b", "c", "d"], &trn, Some(&chk), 500, 0.01);

    let last = |r: &TrainReport| r.epochs.last().map(|e| e.train_rmse).unwrap_or(f64::NAN);
    println!(
        "example 1, initial step 0.01: final train RMSE {:.6}",
        last(&ex1_default)
    );
    println!(
        "example 1, initial step 0.5:  final train RMSE {:.6}",
        last(&ex1_big)
    );
    for k0 in [0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.45, 0.55, 0.6, 0.7, 1.0] {
        println!(
            "example 1, initial step {k0}: final train RMSE {:.6}",
            last(&fit(4, &["x", "y"], &sinc, None, 250, k0))
        );
    }
    let b = &ex4.epochs[ex4.best_epoch - 1];
    println!(
        "example 4: best epoch {} train RMSE {:.6} check RMSE {:.6}; epoch 1 train {:.6} check {:.6}",
        ex4.best_epoch,
        b.train_rmse,
        b.check_rmse.unwrap_or(f64::NAN),
        ex4.epochs[0].train_rmse,
        ex4.epochs[0].check_rmse.unwrap_or(f64::NAN)
    );

    let curves = Curves {
        ex1_default: &ex1_default,
        ex1_big: &ex1_big,
        ex4: &ex4,
    };
    write_picture(&out, &curves, (1000, 420))?;
    println!("wrote {out}");
    Ok(())
}

/// The RMSE curves of Examples 1 and 4, side by side.
struct Curves<'a> {
    ex1_default: &'a TrainReport,
    ex1_big: &'a TrainReport,
    ex4: &'a TrainReport,
}

impl Drawing for Curves<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (ex1_default, ex1_big, ex4) = (self.ex1_default, self.ex1_big, self.ex4);
        let (left, right) = root.split_horizontally(500);

        let series = |r: &TrainReport, check: bool| -> Vec<(f64, f64)> {
            r.epochs
                .iter()
                .map(|e| {
                    let v = if check {
                        e.check_rmse.unwrap_or(f64::NAN)
                    } else {
                        e.train_rmse
                    };
                    (e.epoch as f64, v)
                })
                .collect()
        };

        let mut c1 = ChartBuilder::on(&left)
            .caption("Example 1: sinc(x)sinc(y), 16 rules", (FONT_FAMILY, 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0f64..250f64, (5e-4f64..0.2f64).log_scale())?;
        c1.configure_mesh()
            .x_desc("epoch")
            .y_desc("training RMSE")
            .draw()?;
        c1.draw_series(LineSeries::new(series(ex1_default, false), &BLUE))?
            .label("initial step 0.01 (MATLAB default)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        c1.draw_series(LineSeries::new(series(ex1_big, false), &RED))?
            .label("initial step 0.5")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        c1.draw_series(LineSeries::new(
            vec![(0.0, 0.01), (250.0, 0.01)],
            BLACK.mix(0.4),
        ))?
        .label("0.01")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.4)));
        c1.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;

        let mut c2 = ChartBuilder::on(&right)
            .caption("Example 4: Mackey-Glass, 16 rules", (FONT_FAMILY, 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0f64..500f64, 1e-3f64..3e-3f64)?;
        c2.configure_mesh()
            .x_desc("epoch")
            .y_desc("RMSE")
            .y_label_formatter(&|v| format!("{v:.4}"))
            .draw()?;
        c2.draw_series(LineSeries::new(series(ex4, false), &BLUE))?
            .label("training (this code)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        c2.draw_series(LineSeries::new(series(ex4, true), &RED))?
            .label("checking (this code)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        let blue_dash = BLUE.mix(0.5);
        let red_dash = RED.mix(0.5);
        c2.draw_series(LineSeries::new(
            vec![(0.0, 0.0016), (500.0, 0.0016)],
            blue_dash,
        ))?
        .label("Jang 1993 training 0.0016")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue_dash));
        c2.draw_series(LineSeries::new(
            vec![(0.0, 0.0015), (500.0, 0.0015)],
            red_dash,
        ))?
        .label("Jang 1993 checking 0.0015")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], red_dash));
        c2.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}
