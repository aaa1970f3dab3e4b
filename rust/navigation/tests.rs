//! Runs of the simulation on small rooms.

use super::simulation::distance_to_polyline;
use super::*;

use crate::lattice::map_from_text as map;

/// A 16 x 11 room with a wall border and a block of obstacles in the middle.
fn room() -> (usize, usize, Vec<u8>) {
    map("WWWWWWWWWWWWWWWW\n\
         W..............W\n\
         W..............W\n\
         W..............W\n\
         W......##......W\n\
         W......##......W\n\
         W......##......W\n\
         W..............W\n\
         W..............W\n\
         W..............W\n\
         WWWWWWWWWWWWWWWW")
}

/// The map with the 7 cm cells of the paper's E3.
fn e3_grid(width: usize, height: usize, cells: &[u8]) -> Grid<'_> {
    Grid::new(width, height, cells)
        .unwrap()
        .with_cell_size(0.07)
        .unwrap()
}

fn ideal() -> Options {
    Options {
        noise: Noise::NONE,
        ..Options::default()
    }
}

#[test]
fn an_ideal_robot_reaches_the_goal_centre_without_contact() {
    let (width, height, cells) = room();
    let run = simulate(&e3_grid(width, height, &cells), (2, 5), (13, 5), &ideal()).unwrap();
    assert_eq!(run.outcome, Outcome::Reached);
    assert!(run.summary.final_error < 0.001, "{:?}", run.summary);
    assert_eq!(run.summary.contacts, 0);
    assert!(run.summary.plans > 1, "replanned every 5 moves");
    let moves = run.plans[0].route.len() - 1;
    assert_eq!(run.summary.moves, moves, "{:?}", run.plans);
    assert!(run.summary.deviation_max < 0.002, "{:?}", run.summary);
    let total = run.summary.turning_time + run.summary.driving_time;
    assert!((total - run.summary.travel_time).abs() < 1e-9);
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let (width, height, cells) = room();
    let options = Options {
        seed: 11,
        ..Options::default()
    };
    let a = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 8), &options).unwrap();
    let b = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 8), &options).unwrap();
    assert_eq!(a, b);
    let other = Options {
        seed: 12,
        ..options
    };
    let c = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 8), &other).unwrap();
    assert_ne!(a.summary, c.summary);
}

#[test]
fn a_route_through_a_wall_makes_contact() {
    let (width, height, cells) = room();
    let route: Vec<Point> = (2..=13).map(|x| (x, 5)).collect();
    for contact in [ContactMode::Slide, ContactMode::Stop] {
        let options = Options {
            route: Some(route.clone()),
            contact,
            ..ideal()
        };
        let run = simulate(&e3_grid(width, height, &cells), (2, 5), (13, 5), &options).unwrap();
        assert!(run.summary.contacts > 0, "{contact:?}");
        let first = run.summary.first_contact.unwrap();
        // The disc meets the obstacle's side at x = 7 cells - radius.
        let expected = (7.0 * 0.07 - 0.0355 - 2.5 * 0.07) / Robot::EPUCK.max_speed();
        assert!((first - expected).abs() < 0.1, "{first} vs {expected}");
        assert!(run.contacts.iter().any(|contact| contact.cell.0 == 7));
        assert!(run.samples.iter().any(|sample| sample.touching));
    }
}

#[test]
fn replanning_recovers_from_an_injected_slip() {
    let (width, height, cells) = room();
    let slip = Slip {
        time: 1.0,
        dx: 0.0,
        dy: 0.02,
        dtheta: 0.4,
    };
    let with = Options {
        slips: vec![slip],
        ..ideal()
    };
    let recovered = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 2), &with).unwrap();
    assert_eq!(recovered.outcome, Outcome::Reached);
    assert!(recovered.summary.final_error < 0.001);
    let without = Options {
        controller: Controller {
            replan_every: 0,
            ..Controller::default()
        },
        ..with
    };
    let lost = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 2), &without).unwrap();
    assert_ne!(lost.outcome, Outcome::Reached);
    assert!(lost.summary.final_error > 0.05, "{:?}", lost.summary);
}

#[test]
fn a_robot_off_the_goal_centre_drives_there_once_more() {
    let (width, height, cells) = room();
    let ideal_run = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 2), &ideal()).unwrap();
    // A kick sideways in the last move, unseen by the encoders.
    let late = Slip {
        time: ideal_run.summary.travel_time - 0.2,
        dx: 0.0,
        dy: 0.015,
        dtheta: 0.0,
    };
    let options = Options {
        slips: vec![late],
        ..ideal()
    };
    let run = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 2), &options).unwrap();
    assert_eq!(run.outcome, Outcome::Reached);
    assert!(run.summary.final_error < 0.001, "{:?}", run.summary);
    assert_eq!(run.summary.moves, ideal_run.summary.moves + 1);
    assert_eq!(run.fixes.len(), ideal_run.fixes.len() + 1);
}

#[test]
fn noise_makes_the_odometry_drift() {
    let (width, height, cells) = room();
    let options = Options {
        noise: Noise::preset("high").unwrap(),
        controller: Controller {
            replan_every: 0,
            ..Controller::default()
        },
        ..Options::default()
    };
    let run = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 8), &options).unwrap();
    assert!(run.summary.drift_final > 0.001, "{:?}", run.summary);
    assert_ne!(run.wheels.left_radius, Robot::EPUCK.wheel_radius);
}

#[test]
fn no_route_ends_the_run() {
    let (width, height, cells) = map("WWWWWWWW\nW..W...W\nW..W...W\nWWWWWWWW");
    let run = simulate(&e3_grid(width, height, &cells), (1, 1), (5, 1), &ideal()).unwrap();
    assert_eq!(run.outcome, Outcome::NoRoute);
    assert_eq!(run.samples.len(), 1);
    assert!(run.plans.is_empty());
}

#[test]
fn bad_parameters_are_errors() {
    let (width, height, cells) = room();
    let bad_time = Options {
        max_time: 0.0,
        ..ideal()
    };
    assert!(simulate(&e3_grid(width, height, &cells), (2, 2), (13, 8), &bad_time).is_err());
    let bad_route = Options {
        route: Some(vec![(2, 2), (3, 3)]),
        ..ideal()
    };
    assert!(simulate(&e3_grid(width, height, &cells), (2, 2), (13, 8), &bad_route).is_err());
    assert!(matches!(
        simulate(&e3_grid(width, height, &cells), (0, 0), (13, 8), &ideal()),
        Err(Error::Blocked { .. })
    ));
}

#[test]
fn runs_of_many_seeds_keep_their_order() {
    let (width, height, cells) = room();
    let options = Options::default();
    let runs = simulate_many(
        &e3_grid(width, height, &cells),
        (2, 2),
        (13, 8),
        &options,
        &[3, 1],
    )
    .unwrap();
    assert_eq!(runs.iter().map(|run| run.seed).collect::<Vec<_>>(), [3, 1]);
    let single = simulate(
        &e3_grid(width, height, &cells),
        (2, 2),
        (13, 8),
        &Options { seed: 1, ..options },
    )
    .unwrap();
    assert_eq!(runs[1], single);
}

#[test]
fn polyline_distance_measures_the_nearest_segment() {
    let line = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)];
    assert!((distance_to_polyline((0.5, 0.2), &line) - 0.2).abs() < 1e-12);
    assert!((distance_to_polyline((1.3, 0.5), &line) - 0.3).abs() < 1e-12);
    assert!((distance_to_polyline((-1.0, 0.0), &line) - 1.0).abs() < 1e-12);
}

#[test]
fn a_long_run_keeps_a_thinned_trajectory_and_the_same_summary() {
    let (width, height, cells) = room();
    let grid = e3_grid(width, height, &cells);
    let options = Options {
        seed: 3,
        ..Options::default()
    };
    let whole = simulate_keeping(&grid, ((2, 2), (13, 8)), &options, MAX_SAMPLES).unwrap();
    let thinned = simulate_keeping(&grid, ((2, 2), (13, 8)), &options, 8).unwrap();
    assert!(whole.samples.len() > 64, "{}", whole.samples.len());
    assert!(thinned.samples.len() <= 8 + 1);
    assert_eq!(thinned.summary, whole.summary);
    assert_eq!(thinned.samples.first(), whole.samples.first());
    assert_eq!(thinned.samples.last(), whole.samples.last());
    let stride = whole.samples.len().div_ceil(8);
    for pair in thinned.samples.windows(2) {
        assert!(pair[0].time < pair[1].time);
    }
    assert!(thinned.samples.len() >= whole.samples.len() / stride / 2);
    // Every kept sample but the last is the whole run's sample of its period.
    for sample in &thinned.samples[..thinned.samples.len() - 1] {
        assert!(whole.samples.contains(sample));
    }
}

#[test]
fn time_limits_beyond_the_period_limit_are_refused() {
    let (width, height, cells) = room();
    let options = Options {
        max_time: 1e9,
        ..Options::default()
    };
    let error = simulate(&e3_grid(width, height, &cells), (2, 2), (13, 8), &options).unwrap_err();
    assert!(error.to_string().contains("--max-time"), "{error}");
}
