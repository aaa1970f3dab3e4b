//! Runs among moving obstacles: doors that close and open, carts that cross the
//! robot's way, walkers; the camera shows them to the planner at each fix.

use super::navigator::tests::drive_teleported;
use super::*;
use crate::lattice::map_from_text as map;

/// A 24 x 9 room of 7 cm cells split by a wall with a 3-cell door at x = 12.
fn split_room() -> (usize, usize, Vec<u8>) {
    map("WWWWWWWWWWWWWWWWWWWWWWWW\n\
         W..........W...........W\n\
         W..........W...........W\n\
         W......................W\n\
         W......................W\n\
         W......................W\n\
         W..........W...........W\n\
         W..........W...........W\n\
         WWWWWWWWWWWWWWWWWWWWWWWW")
}

fn grid(cells: &[u8]) -> Grid<'_> {
    Grid::new(24, 9, cells)
        .unwrap()
        .with_cell_size(0.07)
        .unwrap()
}

fn ideal(movers: Vec<Mover>) -> Options {
    Options {
        noise: Noise::NONE,
        plan: PlanOptions {
            inflate: 0,
            ..PlanOptions::default()
        },
        movers,
        ..Options::default()
    }
}

/// A 1 x 3 door standing in the doorway that slides up into the wall at `speed` m/s
/// (its waypoints in cells, 7 cm a cell).
fn door(speed: f64, looping: bool) -> Mover {
    Mover {
        size: (1, 3),
        waypoints: vec![(11.0, 3.0), (11.0, 0.0)],
        speed,
        looping,
        delay: 0.0,
    }
}

#[test]
fn a_door_that_stays_shut_leaves_the_robot_blocked_after_its_timeout() {
    let (_, _, cells) = split_room();
    let shut = Mover {
        waypoints: vec![(11.0, 3.0)],
        ..door(0.1, false)
    };
    let options = Options {
        waiting: Waiting {
            interval: 0.5,
            timeout: 4.0,
        },
        ..ideal(vec![shut])
    };
    let run = simulate(&grid(&cells), (3, 4), (20, 4), &options).unwrap();
    assert_eq!(run.outcome, Outcome::Blocked);
    assert!(
        (run.summary.waiting_time - 4.0).abs() < 0.2,
        "{:?}",
        run.summary
    );
    assert_eq!(run.summary.moves, 0);
    // Without moving obstacles a closed door is no route at once.
    let mut closed = cells.clone();
    for y in 3..6 {
        closed[y * 24 + 11] = 1;
    }
    let run = simulate(&grid(&closed), (3, 4), (20, 4), &ideal(Vec::new())).unwrap();
    assert_eq!(run.outcome, Outcome::NoRoute);
}

#[test]
fn the_robot_waits_for_a_door_to_open_and_drives_through() {
    let (_, _, cells) = split_room();
    // Shut for the first 3 cells' worth of travel at 0.07 m/s (3 s), open after 6 s.
    let slow = Mover {
        waypoints: vec![(11.0, 3.0), (11.0, 3.0), (11.0, 0.0)],
        ..door(0.035, false)
    };
    let run = simulate(&grid(&cells), (3, 4), (20, 4), &ideal(vec![slow])).unwrap();
    assert_eq!(run.outcome, Outcome::Reached, "{:?}", run.summary);
    assert!(run.summary.waiting_time > 1.0, "{:?}", run.summary);
    assert_eq!(run.summary.contacts, 0);
    assert_eq!(run.movers.len(), 1);
}

#[test]
fn a_cart_across_the_way_is_a_contact_of_its_own() {
    let (_, _, cells) = split_room();
    // A cart sweeping up and down the right room, faster than the camera looks.
    let cart = Mover {
        size: (2, 2),
        waypoints: vec![(15.0, 1.0), (15.0, 6.0)],
        speed: 0.3,
        looping: true,
        delay: 0.0,
    };
    let options = Options {
        controller: Controller {
            replan_every: 50,
            ..Controller::default()
        },
        ..ideal(vec![cart])
    };
    let run = simulate(&grid(&cells), (3, 4), (20, 4), &options).unwrap();
    assert_eq!(run.summary.contacts, 0, "{:?}", run.summary);
    assert!(run.summary.mover_contacts > 0, "{:?}", run.summary);
    assert!(run.contacts.iter().all(|contact| contact.mover == Some(0)));
}

#[test]
fn walkers_are_seeded_and_kept_clear_of_the_endpoints() {
    let (_, _, cells) = split_room();
    let options = Options {
        people: 2,
        max_time: 20.0,
        ..ideal(Vec::new())
    };
    let a = simulate(&grid(&cells), (3, 4), (20, 4), &options).unwrap();
    let b = simulate(&grid(&cells), (3, 4), (20, 4), &options).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.movers.len(), 2);
    assert!(a.movers.iter().all(|walker| walker.size == (7, 7)));
    // Walkers as tall as the room cross the robot: they do not push it, and it never
    // leaves the room.
    assert!(a.summary.mover_contacts > 0, "{:?}", a.summary);
    let diagonal = (24.0f64).hypot(9.0) * 0.07;
    assert!(a.summary.final_error < diagonal, "{:?}", a.summary);
    assert!(a.summary.distance < diagonal, "{:?}", a.summary);
}

#[test]
fn replans_on_a_map_that_does_not_change_read_the_kept_field() {
    let (_, _, cells) = split_room();
    let grid = grid(&cells);
    let mut navigator = Navigator::new(&grid, (3, 4), (20, 4), &ideal(Vec::new())).unwrap();
    navigator.encoders([0.0, 0.0]);
    let fixes = drive_teleported(&mut navigator, 200, |navigator| {
        let planner = navigator.planner().unwrap();
        // Never changed since it was made: every plan read the kept field.
        assert_eq!(planner.last_update().change.name(), "new");
        assert_eq!(planner.last_update().plan.source.name(), "kept");
    });
    assert!(fixes > 2);
}

#[test]
fn obstacles_outside_the_map_are_refused() {
    let (_, _, cells) = split_room();
    let outside = Mover {
        waypoints: vec![(24.0, 3.0)],
        ..door(0.1, false)
    };
    let error = simulate(&grid(&cells), (3, 4), (20, 4), &ideal(vec![outside])).unwrap_err();
    assert_eq!(
        error.to_string(),
        "moving obstacle 1: at waypoint (24, 3) its 1 x 3 cells leave the 24 x 9 map"
    );
}

#[test]
fn a_cart_crossing_a_waiting_robot_touches_it_once_and_does_not_move_it() {
    let (_, _, cells) = split_room();
    let shut = Mover {
        waypoints: vec![(11.0, 3.0)],
        ..door(0.1, false)
    };
    // One pass down the left room through the robot's cell, (3, 4), and on to the wall.
    let cart = Mover {
        size: (2, 2),
        waypoints: vec![(2.0, 1.0), (2.0, 6.0)],
        speed: 0.07,
        looping: false,
        delay: 1.0,
    };
    let options = Options {
        waiting: Waiting {
            interval: 0.5,
            timeout: 10.0,
        },
        ..ideal(vec![shut, cart])
    };
    let run = simulate(&grid(&cells), (3, 4), (20, 4), &options).unwrap();
    assert_eq!(run.outcome, Outcome::Blocked);
    assert_eq!(run.summary.mover_contacts, 1, "{:?}", run.summary);
    assert_eq!(run.contacts[0].mover, Some(1));
    assert!(run.summary.mover_contact_time > 1.0, "{:?}", run.summary);
    assert_eq!(run.summary.distance, 0.0);
    let start = run.samples[0].pose;
    assert!(run.samples.iter().all(|sample| sample.pose == start));
}
