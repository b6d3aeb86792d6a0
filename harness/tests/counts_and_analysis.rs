//! The exact particle counts of both cases (through the harness's own
//! preparation, as the binary does it), and the analysis helpers: the
//! least-squares fit and the sweep's trend check.

use harness::analysis::trend::{linear_fit, trend};
use harness::casefile::RunSettings;
use harness::run::job::{prepare_block, prepare_plate};
use mps_core::cases::{BlockCase, Counts, PlateCase};

const S: RunSettings = RunSettings {
    end_time: 0.1,
    output_interval: 0.1,
    allow_unhealthy: false,
};

#[test]
fn exact_particle_counts_of_both_cases() {
    let p = std::path::Path::new("plate.toml");
    for angle in [0.0f32, 2.0, 10.0] {
        for (case, want) in [
            // The triangular pool: 107 rows of 93 and 92, walls 116 rows.
            (PlateCase::paper(angle), (9898, 300, 1330)),
            // The square lattice, the paper's 11 532.
            (PlateCase::paper_square(angle), (10000, 300, 1232)),
        ] {
            let j = prepare_plate("p".into(), p, "", case, S, "unused".into()).unwrap();
            let c: Counts = j.built.counts;
            assert_eq!((c.fluid, c.rigid, c.wall + c.dummy), want);
            assert_eq!(j.built.gauges, 3);
        }
    }
    let a = harness::casefile::BlockAnalysis {
        floor_clearance_l0: 4.0,
        bottom_contact_l0: 1.5,
    };
    for d in [500.0f32, 1000.0, 2000.0] {
        let j = prepare_block(
            "b".into(),
            p,
            "",
            BlockCase::paper(d),
            a,
            S,
            "unused".into(),
        )
        .unwrap();
        let c: Counts = j.built.counts;
        assert_eq!(c.total(), 3308);
        // The triangular pool: 54 rows of 47 and 46 columns, 697 walls.
        assert_eq!((c.fluid, c.rigid, c.wall + c.dummy), (2511, 100, 697));
        assert_eq!(j.built.gauges, 1);
        // The square lattice of the same water, walls 90 l0 high.
        let sq = BlockCase::paper_square(d);
        let j = prepare_block("b".into(), p, "", sq, a, S, "unused".into()).unwrap();
        let c: Counts = j.built.counts;
        assert_eq!((c.fluid, c.rigid, c.wall + c.dummy), (2500, 100, 708));
    }
}

#[test]
fn least_squares_fit_and_r_squared() {
    let (a, b, r2) = linear_fit(&[500.0, 1000.0, 2000.0], &[1500.0, 2500.0, 4500.0]).unwrap();
    assert!((a - 500.0).abs() < 1e-9 && (b - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    // y = x with one point off: R^2 = 1 - SS_res/SS_tot computed by hand.
    let (a, b, r2) = linear_fit(&[0.0, 1.0, 2.0], &[0.0, 2.0, 2.0]).unwrap();
    assert!((b - 1.0).abs() < 1e-12 && (a - 1.0 / 3.0).abs() < 1e-12);
    let ss_res =
        (0.0f64 - 1.0 / 3.0).powi(2) + (2.0f64 - 4.0 / 3.0).powi(2) + (2.0f64 - 7.0 / 3.0).powi(2);
    let ss_tot = (0.0f64 - 4.0 / 3.0).powi(2) + 2.0 * (2.0f64 - 4.0 / 3.0).powi(2);
    assert!((r2 - (1.0 - ss_res / ss_tot)).abs() < 1e-12);
    assert!(linear_fit(&[1.0, 1.0], &[2.0, 3.0]).is_none());
    assert!(linear_fit(&[1.0], &[2.0]).is_none());
}

#[test]
fn trend_check_of_the_sweep() {
    // The paper's shape: Cp(0) below Cp(1), Cp(2); falling from there.
    let good: Vec<(f64, f64)> = vec![
        (0.0, 20.0),
        (1.0, 40.0),
        (2.0, 35.0),
        (3.0, 30.0),
        (4.0, 25.0),
    ];
    let t = trend(&good);
    assert_eq!(t.from_angle, Some(1.0));
    assert!(t.rises.is_empty());
    assert_eq!(t.pairs, 3);
    assert!(t.slope.unwrap() < 0.0);
    assert_eq!(t.zero_below_one, Some(true));
    assert_eq!(t.zero_below_two, Some(true));
    // Cp(2) > Cp(1): checked from 2; a rise at 3 -> 4 is reported.
    let bad: Vec<(f64, f64)> = vec![
        (4.0, 31.0),
        (0.0, 50.0),
        (1.0, 30.0),
        (2.0, 40.0),
        (3.0, 29.0),
    ];
    let t = trend(&bad);
    assert_eq!(t.from_angle, Some(2.0));
    assert_eq!(t.rises, vec![(3.0, 4.0, 29.0, 31.0)]);
    assert_eq!(t.zero_below_one, Some(false));
    assert_eq!(t.zero_below_two, Some(false));
    // Without 0 deg the comparison is not made.
    let t = trend(&[(2.0, 3.0), (3.0, 2.0)]);
    assert_eq!(t.zero_below_one, None);
    assert!(t.rises.is_empty());
}
