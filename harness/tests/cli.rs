//! Command-line parsing: the angle forms, densities, lists and options.

use clap::Parser;
use harness::cli::{
    parse_angle, parse_angle_list, parse_density, parse_seconds, parse_shard, AngleList, Cli,
    Command, DensityArg, Shard, SweepCase,
};

fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
    Cli::try_parse_from(std::iter::once("harness").chain(args.iter().copied()))
}

#[test]
fn angle_forms() {
    for (s, v) in [
        ("2deg", 2.0f32),
        ("2", 2.0),
        ("2.5deg", 2.5),
        ("0", 0.0),
        ("45deg", 45.0),
        ("10 deg", 10.0),
        ("7.25°", 7.25),
    ] {
        assert_eq!(parse_angle(s), Ok(v), "{s}");
        let cli = parse(&["plate", s]).unwrap();
        assert_eq!(cli.command, Command::Plate { angle: v }, "{s}");
    }
}

#[test]
fn angles_out_of_range_or_malformed_are_rejected() {
    for s in [
        "46", "50deg", "-1", "-0.5deg", "abc", "2rad", "", "nan", "inf", "2degdeg",
    ] {
        assert!(parse_angle(s).is_err(), "{s} accepted");
        assert!(
            parse(&["plate", s]).is_err(),
            "{s} accepted on the command line"
        );
    }
    assert!(parse_angle("50deg")
        .unwrap_err()
        .contains("outside 0 to 45"));
}

#[test]
fn densities() {
    assert_eq!(parse_density("500"), Ok(DensityArg::One(500.0)));
    assert_eq!(parse_density("750.5"), Ok(DensityArg::One(750.5)));
    assert_eq!(parse_density("all"), Ok(DensityArg::All));
    assert_eq!(
        parse(&["block", "2000"]).unwrap().command,
        Command::Block {
            density: DensityArg::One(2000.0)
        }
    );
    assert_eq!(
        parse(&["block", "all"]).unwrap().command,
        Command::Block {
            density: DensityArg::All
        }
    );
    for s in ["0", "-5", "x", "inf", "nan"] {
        assert!(parse_density(s).is_err(), "{s}");
        assert!(parse(&["block", s]).is_err(), "{s}");
    }
}

#[test]
fn angle_lists_and_ranges() {
    assert_eq!(
        parse_angle_list("0,2,8"),
        Ok(AngleList(vec![0.0, 2.0, 8.0]))
    );
    assert_eq!(
        parse_angle_list("0..3"),
        Ok(AngleList(vec![0.0, 1.0, 2.0, 3.0]))
    );
    assert_eq!(
        parse_angle_list("1deg, 2.5deg,4..5"),
        Ok(AngleList(vec![1.0, 2.5, 4.0, 5.0]))
    );
    assert!(parse_angle_list("0,50").is_err());
    assert!(parse_angle_list("5..2").is_err());
    assert!(parse_angle_list("1,,2").is_err());
    let cli = parse(&["sweep", "plate", "--angles", "0..2"]).unwrap();
    assert_eq!(
        cli.command,
        Command::Sweep {
            case: SweepCase::Plate,
            angles: Some(AngleList(vec![0.0, 1.0, 2.0])),
            shard: None,
        }
    );
    let cli = parse(&["sweep", "plate"]).unwrap();
    assert_eq!(
        cli.command,
        Command::Sweep {
            case: SweepCase::Plate,
            angles: None,
            shard: None,
        }
    );
    assert!(parse(&["sweep", "block"]).is_err());
}

#[test]
fn shard_and_collect() {
    let cli = parse(&["sweep", "plate", "--shard", "2/3", "--angles", "0,1"]).unwrap();
    assert_eq!(
        cli.command,
        Command::Sweep {
            case: SweepCase::Plate,
            angles: Some(AngleList(vec![0.0, 1.0])),
            shard: Some(Shard { index: 2, count: 3 }),
        }
    );
    assert_eq!(parse_shard(" 1 / 1 "), Ok(Shard { index: 1, count: 1 }));
    for (s, why) in [
        ("0/2", "K must be from 1 to N = 2"),
        ("3/2", "K must be from 1 to N = 2"),
        ("1/0", "N (the number of shards) must be at least 1"),
        ("abc", "is not K/N"),
        ("-1/2", "K `-1` is not a whole number"),
        ("1/2/3", "N `2/3` is not a whole number"),
    ] {
        let e = parse_shard(s).unwrap_err();
        assert!(e.contains(why), "{s}: {e}");
    }
    // Round robin: positions 0, 3, 6 to shard 1 of 3; 1, 4 to shard 2.
    let s = Shard { index: 2, count: 3 };
    let taken: Vec<usize> = (0..7).filter(|&i| s.takes(i)).collect();
    assert_eq!(taken, vec![1, 4]);
    let cli = parse(&["collect", "a", "b", "--out", "c"]).unwrap();
    assert_eq!(
        cli.command,
        Command::Collect {
            dirs: vec!["a".into(), "b".into()]
        }
    );
    assert!(parse(&["collect"]).is_err(), "collect needs a folder");
}

#[test]
fn global_options_before_or_after_the_subcommand() {
    let a = parse(&[
        "--out",
        "x",
        "--end-time",
        "0.01",
        "--quiet",
        "plate",
        "2deg",
    ])
    .unwrap();
    let b = parse(&[
        "plate",
        "2deg",
        "--out",
        "x",
        "--end-time",
        "0.01",
        "--quiet",
    ])
    .unwrap();
    for c in [a, b] {
        assert_eq!(c.out.as_deref(), Some(std::path::Path::new("x")));
        assert_eq!(c.end_time, Some(0.01));
        assert!(c.quiet);
        assert_eq!(c.command, Command::Plate { angle: 2.0 });
    }
    assert!(parse(&["plate", "2", "--end-time", "-1"]).is_err());
    assert!(parse(&["plate", "2", "--end-time", "0"]).is_err());
    assert!(parse(&["plate", "2", "--output-interval", "abc"]).is_err());
    assert_eq!(parse_seconds("0.15"), Ok(0.15));
    assert_eq!(parse_seconds("1.5s"), Ok(1.5));
}

#[test]
fn run_list_and_unknown_subcommands() {
    assert_eq!(parse(&["list"]).unwrap().command, Command::List);
    assert_eq!(
        parse(&["run", "cases/plate.toml"]).unwrap().command,
        Command::Run {
            case: "cases/plate.toml".into()
        }
    );
    assert!(parse(&["frobnicate"]).is_err());
    assert!(parse(&["plate"]).is_err());
}
