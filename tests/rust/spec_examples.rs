//! The worked examples of the specification and a few hand-computed cases, each
//! checked on the crate and on the reference.

use crate::reference::{self, Outside};
use crate::support::{diffusion, plan_on};
use caplan::{
    diffuse_goal_distance, enlarge, extract_route, measure, shade_concave, Costs, DiffusionOptions,
    Error, Lattice, PlanOptions, Point, Route, Variant,
};

/// The ASCII form with one trimmed line per row and no blank lines.
fn normalised(text: &str) -> String {
    text.lines()
        .map(str::trim)
        .filter(|line| !line.is_empty())
        .map(|line| format!("{line}\n"))
        .collect()
}

fn lattice(text: &str) -> Lattice {
    Lattice::from_ascii(text).expect("a valid ASCII lattice")
}

/// The input of a shading example: the expected picture with its shade removed.
fn unshaded(expected: &str) -> String {
    expected.replace('+', ".")
}

/// ECR turns `unshaded(expected)` into `expected`, on the crate and on the reference.
fn assert_shades_to(expected: &str) {
    let expected = normalised(expected);
    let mut kernel = lattice(&unshaded(&expected));
    let codes = kernel.codes();
    let (width, height) = (kernel.width(), kernel.height());
    let stats = shade_concave(&mut kernel);
    assert_eq!(kernel.to_ascii(), expected, "crate");
    assert_eq!(stats.cells, expected.matches('+').count());
    let (shaded, _) = reference::shade(&codes, width, height, Outside::Wall);
    assert_eq!(crate::support::ascii(&shaded, width), expected, "reference");
}

// The drawings of docs/model.md §3 are excerpts: a cell on the lattice's edge has the outside
// (wall, not in B) as three of its neighbours and can never match a pattern, so each
// shape is drawn here with free cells around it.

#[test]
fn l_shape_fills_to_its_octagonal_hull() {
    assert_shades_to(
        "
        ..............
        ..............
        ......+#......
        .....++#......
        ....+++#......
        ...#####......
        ..............
        ..............
        ",
    );
}

#[test]
fn u_shape_fills_completely() {
    assert_shades_to(
        "
        ................
        ................
        ...#++++++#.....
        ...#++++++#.....
        ...#++++++#.....
        ...########.....
        ................
        ................
        ",
    );
}

#[test]
fn rectangle_is_unchanged() {
    assert_shades_to(
        "
        ..............
        ..............
        .....####.....
        .....####.....
        ..............
        ..............
        ",
    );
}

#[test]
fn edge_at_45_degrees_is_unchanged() {
    assert_shades_to(
        "
        ..............
        ..............
        ...........#..
        ..........##..
        .........###..
        ..............
        ..............
        ",
    );
}

#[test]
fn walls_are_not_in_b_so_room_corners_stay_free() {
    // The U-shape again, drawn in walls: nothing is shaded.
    assert_shades_to(
        "
        ................
        ................
        ...W......W.....
        ...W......W.....
        ...W......W.....
        ...WWWWWWWW.....
        ................
        ",
    );
}

/// One enlargement step of `map`, on the crate and on the reference, is `expected`.
fn assert_enlarges_to(map: &str, steps: usize, merge: bool, expected: &str) {
    let expected = normalised(expected);
    let mut kernel = lattice(map);
    let (width, height) = (kernel.width(), kernel.height());
    let mut codes = kernel.codes();
    let mut outside = Outside::Wall;
    if merge {
        kernel.merge_walls_into_obstacles();
        codes = crate::support::merged(&codes);
        outside = Outside::Obstacle;
    }
    enlarge(&mut kernel, steps);
    assert_eq!(kernel.to_ascii(), expected, "crate");
    let enlarged = reference::enlarge(&codes, width, height, steps, outside);
    assert_eq!(
        crate::support::ascii(&enlarged, width),
        expected,
        "reference"
    );
}

#[test]
fn obstacle_enlargement_has_priority_over_wall_enlargement() {
    assert_enlarges_to(
        "
        WWWWWWW
        W.....W
        W..#..W
        W.....W
        WWWWWWW
        ",
        1,
        false,
        "
        WWWWWWW
        WwooowW
        Wwo#owW
        WwooowW
        WWWWWWW
        ",
    );
}

#[test]
fn second_step_grows_from_virtual_states_and_keeps_the_priority() {
    assert_enlarges_to(
        "
        WWWWWWWWW
        W.......W
        W.......W
        W...#...W
        W.......W
        W.......W
        WWWWWWWWW
        ",
        2,
        false,
        "
        WWWWWWWWW
        WwwwwwwwW
        WwooooowW
        Wwoo#oowW
        WwooooowW
        WwwwwwwwW
        WWWWWWWWW
        ",
    );
}

#[test]
fn outside_behaves_as_wall_and_as_obstacle_for_pathp() {
    assert_enlarges_to("...\n...\n...\n", 1, false, "www\nw.w\nwww\n");
    assert_enlarges_to("...\n...\n...\n", 1, true, "ooo\no.o\nooo\n");
    // PATHP's merge turns walls into obstacles: the wall's halo is virtual obstacle.
    assert_enlarges_to(".....\n..W..\n.....\n", 1, true, "ooooo\noo#oo\nooooo\n");
}

#[test]
fn start_and_goal_are_never_enlarged() {
    assert_enlarges_to("S#G\n", 3, false, "S#G\n");
}

fn exact(diagonal: f64, corner_cutting: bool) -> DiffusionOptions {
    diffusion(diagonal, corner_cutting, false, None)
}

/// The route of the crate and of the reference on `text`.
fn routes(text: &str, options: &DiffusionOptions) -> (Option<Vec<Point>>, Option<Vec<Point>>) {
    let kernel = lattice(text);
    let (width, height) = (kernel.width(), kernel.height());
    let field = diffuse_goal_distance(&kernel, options).expect("a goal");
    let got = extract_route(&kernel, &field, options).map(|route| route.cells);
    let codes = kernel.codes();
    let distance = reference::diffuse_exact(
        &codes,
        width,
        height,
        options.costs.lateral(),
        options.costs.diagonal(),
        options.corner_cutting,
    );
    let expected = reference::route(
        &codes,
        width,
        height,
        &distance,
        options.costs.lateral(),
        options.costs.diagonal(),
        options.corner_cutting,
        false,
    );
    (got, expected)
}

#[test]
fn route_prefers_the_lowest_gd() {
    // (1, 0) costs 1.5 + 1 and (1, 1) costs 1 + 1.5 from the start: both lie on a
    // cheapest path; (1, 1) has the lower GD.
    let (got, expected) = routes("S..\n..G\n", &exact(1.5, true));
    let want = Some(vec![(0, 0), (1, 1), (2, 1)]);
    assert_eq!(expected, want);
    assert_eq!(got, want);
}

#[test]
fn route_breaks_gd_ties_by_distance_to_goal() {
    // Unit costs: E (1, 0) and SE (1, 1) both have GD 2; E is nearer the goal.
    let (got, expected) = routes("S..G\n....\n....\n", &exact(1.0, true));
    let want = Some(vec![(0, 0), (1, 0), (2, 0), (3, 0)]);
    assert_eq!(expected, want);
    assert_eq!(got, want);
}

#[test]
fn route_breaks_remaining_ties_in_the_fixed_order() {
    // SW (0, 1) and SE (2, 1) tie on GD and on distance to the goal: SW comes first.
    let (got, expected) = routes(".S.\n.#.\n.G.\n", &exact(1.5, true));
    let want = Some(vec![(1, 0), (0, 1), (1, 2)]);
    assert_eq!(expected, want);
    assert_eq!(got, want);
    // Without corner cutting the diagonals past the obstacle are forbidden; W and E
    // tie on everything, and W comes first.
    let (got, expected) = routes(".S.\n.#.\n.G.\n", &exact(1.5, false));
    let want = Some(vec![(1, 0), (0, 0), (0, 1), (0, 2), (1, 2)]);
    assert_eq!(expected, want);
    assert_eq!(got, want);
}

#[test]
fn diffusion_values_of_a_small_map() {
    let kernel = lattice("S.#\n.#.\n..G\n");
    let cut = diffuse_goal_distance(&kernel, &exact(1.5, true)).expect("a goal");
    let inf = f64::INFINITY;
    assert_eq!(cut.values(), &[3.5, 2.5, inf, 2.5, inf, 1.0, 2.0, 1.0, 0.0]);
    // Without corner cutting (1, 0) is reached only through the start.
    let uncut = diffuse_goal_distance(&kernel, &exact(1.5, false)).expect("a goal");
    assert_eq!(
        uncut.values(),
        &[4.0, 5.0, inf, 3.0, inf, 1.0, 2.0, 1.0, 0.0]
    );
}

#[test]
fn diffusion_without_goal_is_an_error() {
    let kernel = lattice("S..\n...\n");
    assert!(diffuse_goal_distance(&kernel, &DiffusionOptions::default()).is_err());
}

#[test]
fn metrics_of_a_hand_route() {
    let route = Route {
        cells: vec![(0, 0), (1, 1), (2, 1), (2, 2)],
    };
    let metrics = measure(&route, Costs::new(1.0, 1.0).expect("costs"), 0.5);
    assert_eq!(
        (metrics.moves, metrics.lateral, metrics.diagonal),
        (3, 2, 1)
    );
    assert_eq!(metrics.distance, 3.5, "1.5 per diagonal for every variant");
    assert_eq!(metrics.cost, 3.0);
    assert!((metrics.length - 0.5 * (2.0 + std::f64::consts::SQRT_2)).abs() < 1e-12);
    // Headings SE, E, S: 45° then 90°.
    assert_eq!(metrics.rotations, 2);
    assert_eq!(metrics.turning_deg, 135.0);
    let expected = reference::metrics(&route.cells, 1.0, 1.0, 0.5);
    assert_eq!((expected.moves, expected.rotations), (3, 2));
    assert_eq!(expected.turning_deg, 135.0);
    let single = measure(
        &Route {
            cells: vec![(4, 4)],
        },
        Costs::default(),
        1.0,
    );
    assert_eq!(
        (single.moves, single.rotations, single.distance),
        (0, 0, 0.0)
    );
}

/// Map codes (0, 1, 2) and the endpoints of an ASCII map with `S` and `G`.
fn map_of(text: &str) -> (usize, usize, Vec<u8>, Point, Point) {
    let parsed = lattice(text);
    let start = parsed.start().expect("an S");
    let goal = parsed.goal().expect("a G");
    let codes = parsed
        .codes()
        .into_iter()
        .map(|code| if code >= 5 { 0 } else { code })
        .collect();
    (parsed.width(), parsed.height(), codes, start, goal)
}

/// The goal's only free neighbour, (5, 5), is shaded (its free corner is the goal
/// itself), which cuts the goal off.
const POCKET: &str = "
    S........
    .........
    .........
    ...###...
    ...#G##..
    ...##.#..
    .....##..
    .........
";

#[test]
fn shading_that_encloses_the_goal_is_dropped() {
    let (width, height, map, start, goal) = map_of(POCKET);
    let options = PlanOptions {
        inflate: 0,
        ..PlanOptions::default()
    };
    let shaded = plan_on(
        (width, height, &map),
        (start, goal),
        Variant::PathpDS,
        &options,
    )
    .expect("valid");
    let plain = plan_on(
        (width, height, &map),
        (start, goal),
        Variant::PathpD,
        &options,
    )
    .expect("valid");
    assert!(shaded.shading_dropped);
    assert!(plain.route.is_some());
    assert_eq!(
        shaded.route.as_ref().map(|route| &route.cells),
        plain.route.as_ref().map(|route| &route.cells)
    );
    assert_eq!(shaded.lattice.codes(), plain.lattice.codes());
    assert_eq!(shaded.field.values(), plain.field.values());
    let model = reference::Variant {
        lateral: 1.0,
        diagonal: 1.5,
        shades: true,
        merges_walls: false,
    };
    let expected = reference::plan(
        &map,
        width,
        height,
        start,
        goal,
        model,
        reference::PlanOptions {
            inflate: 0,
            corner_cutting: true,
            literal: false,
        },
    );
    assert!(expected.shading_dropped);
    assert_eq!(shaded.route.map(|route| route.cells), expected.route);
    // The shading itself does enclose the goal.
    let mut enclosed = lattice(POCKET);
    shade_concave(&mut enclosed);
    assert!(enclosed.shaded.get(5, 5));
}

#[test]
fn no_route_even_without_shading_is_not_dropped() {
    // Without corner cutting the goal of the pocket is unreachable in any case.
    let (width, height, map, start, goal) = map_of(POCKET);
    let options = PlanOptions {
        inflate: 0,
        corner_cutting: false,
        ..PlanOptions::default()
    };
    let result = plan_on(
        (width, height, &map),
        (start, goal),
        Variant::PathpDS,
        &options,
    )
    .expect("valid");
    assert!(!result.shading_dropped);
    assert!(result.route.is_none());
    assert!(result.metrics.is_none());
}

#[test]
fn shading_that_leaves_the_route_is_kept() {
    let text = "
        S.............
        ..............
        .......#......
        .......#......
        .......#......
        ...#####......
        .....G........
        ..............
    ";
    let (width, height, map, start, goal) = map_of(text);
    let options = PlanOptions {
        inflate: 0,
        ..PlanOptions::default()
    };
    let result = plan_on(
        (width, height, &map),
        (start, goal),
        Variant::PathpDS,
        &options,
    )
    .expect("valid");
    assert!(!result.shading_dropped);
    assert_eq!(result.lattice.shaded.count_ones(), 6);
    let route = result.route.expect("a route around the L");
    assert_eq!(route.cells.first(), Some(&start));
    assert_eq!(route.cells.last(), Some(&goal));
}

#[test]
fn endpoints_off_the_map_or_on_blocked_cells_are_errors() {
    let map = [0, 1, 2, 0];
    let options = PlanOptions::default();
    let run =
        |start: Point, goal: Point| plan_on((2, 2, &map), (start, goal), Variant::PathpD, &options);
    assert!(matches!(
        run((2, 0), (0, 0)),
        Err(Error::OutOfBounds { .. })
    ));
    assert!(matches!(
        run((0, 0), (0, 2)),
        Err(Error::OutOfBounds { .. })
    ));
    assert!(matches!(run((1, 0), (0, 0)), Err(Error::Blocked { .. })));
    assert!(matches!(run((0, 0), (0, 1)), Err(Error::Blocked { .. })));
    assert!(run((0, 0), (1, 1)).is_ok());
    for variant in [Variant::Pathp, Variant::PathpDS] {
        let result = plan_on((2, 2, &map), ((1, 0), (1, 1)), variant, &options);
        assert!(matches!(result, Err(Error::Blocked { .. })), "{variant:?}");
    }
}

#[test]
fn variants_follow_the_table() {
    let table = [
        (Variant::Pathp, 1.0, 1.0, false, true),
        (Variant::PathpD, 1.0, 1.5, false, false),
        (Variant::PathpDS, 1.0, 1.5, true, false),
    ];
    for (variant, lateral, diagonal, shades, merges) in table {
        assert_eq!(variant.costs().lateral(), lateral, "{variant:?}");
        assert_eq!(variant.costs().diagonal(), diagonal, "{variant:?}");
        assert_eq!(variant.shades(), shades, "{variant:?}");
        assert_eq!(variant.merges_walls(), merges, "{variant:?}");
    }
    for (name, variant) in [
        ("pathp", Variant::Pathp),
        ("d", Variant::PathpD),
        ("pathp+d", Variant::PathpD),
        ("ds", Variant::PathpDS),
        ("pathp+d+s", Variant::PathpDS),
    ] {
        assert_eq!(Variant::from_name(name).ok(), Some(variant), "{name}");
    }
    assert!(Variant::from_name("pathp+s").is_err());
}
