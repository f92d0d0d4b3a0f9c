//! The field data: layout, configurations and their parsing.

use std::collections::BTreeSet;

use profeta_sim::field::{
    self, CORN_POINTS, ELEMENT_COUNT, ElementId, ElementKind, FieldConfig, FieldConfigError,
    TABLE_LENGTH, TABLE_WIDTH, TOMATO_POINTS, Team,
};
use profeta_sim::{mirror_point, mirror_pose};

#[test]
fn there_are_36_configurations_each_with_7_black_ears_all_distinct() {
    let configs: Vec<FieldConfig> = FieldConfig::all().collect();
    assert_eq!(configs.len(), FieldConfig::COUNT);
    let mut layouts = BTreeSet::new();
    for config in &configs {
        let elements = field::elements(*config);
        let black: BTreeSet<ElementId> =
            elements.iter().filter(|e| e.kind == ElementKind::BlackCorn).map(|e| e.id).collect();
        assert_eq!(black.len(), 7, "{config}");
        let white = elements.iter().filter(|e| e.kind == ElementKind::WhiteCorn).count();
        assert_eq!(white, 11, "{config}");
        assert!(layouts.insert(black), "{config} repeats another configuration's fake ears");
        // The fake ears stand on corn points, and the layout is mirror-symmetric.
        let fakes = config.fake_ears();
        for p in fakes {
            assert!(CORN_POINTS.contains(&p), "{config}: {p:?} carries no corn");
            assert!(fakes.contains(&p.mirror()), "{config}: {p:?} has no mirror");
        }
    }
    assert_eq!(layouts.len(), 36);
}

#[test]
fn the_elements_sit_where_the_grid_says() {
    let elements = field::elements(FieldConfig::new(5, 3).unwrap());
    assert_eq!(elements.len(), ELEMENT_COUNT);
    assert_eq!(elements.len(), 18 + 14 + 12);
    for (n, e) in elements.iter().enumerate() {
        assert_eq!(usize::from(e.id.0), n);
        let p = e.position;
        assert!(p.x > 0.0 && p.x < TABLE_LENGTH && p.y > 0.0 && p.y < TABLE_WIDTH, "{p}");
    }
    for (k, gp) in CORN_POINTS.iter().chain(TOMATO_POINTS.iter()).enumerate() {
        let p = elements[k].position;
        assert_eq!(p.x, 150.0 + 450.0 * f64::from(gp.i));
        assert_eq!(p.y, 128.0 + 250.0 * f64::from(gp.j));
    }
    // No two elements share a place; tomatoes and corn alternate on the grid.
    let places: BTreeSet<(i64, i64)> =
        elements.iter().map(|e| (e.position.x as i64, e.position.y as i64)).collect();
    assert_eq!(places.len(), ELEMENT_COUNT);
    // Names and mirrored ids.
    assert_eq!(ElementId(0).name(), "c0");
    assert_eq!(ElementId(18).name(), "t0");
    assert_eq!(ElementId(43).name(), "o11");
    let names: Vec<String> = (0..ELEMENT_COUNT as u8).map(|i| ElementId(i).name().into()).collect();
    let numbered = |prefix: &'static str, n: usize| (0..n).map(move |i| format!("{prefix}{i}"));
    let expected: Vec<String> =
        numbered("c", 18).chain(numbered("t", 14)).chain(numbered("o", 12)).collect();
    assert_eq!(names, expected);
    for e in &elements {
        let m = field::mirror_element(e.id);
        assert_eq!(elements[usize::from(m.0)].position, mirror_point(&e.position), "{}", e.id);
        assert_eq!(elements[usize::from(m.0)].kind, e.kind, "{}", e.id);
        assert_eq!(field::mirror_element(m), e.id);
    }
}

#[test]
fn configuration_1_1_matches_the_published_tables() {
    // Side card 1: (2,2) and (3,3) from the centre, both sides; centre card 1: (0,2) and (2,0).
    let config = FieldConfig::new(1, 1).unwrap();
    let fakes: Vec<(f64, f64)> =
        config.fake_ears().iter().map(|g| (g.position().x, g.position().y)).collect();
    assert_eq!(
        fakes,
        [
            (150.0, 878.0),
            (600.0, 128.0),
            (600.0, 628.0),
            (1500.0, 628.0),
            (2400.0, 128.0),
            (2400.0, 628.0),
            (2850.0, 878.0)
        ]
    );
}

#[test]
fn start_areas_poses_and_bins_are_mirrored() {
    for team in Team::ALL {
        let area = field::start_area(team);
        let pose = field::start_pose(team);
        assert!(area.contains(&pose.translation.vector.into()));
        assert_eq!(area.x_max - area.x_min, 500.0);
        assert_eq!(area.y_max, TABLE_WIDTH, "start areas are in the back corners");
        let bin = field::bin(team);
        assert_eq!((bin.x_max - bin.x_min, bin.y_max - bin.y_min), (500.0, 300.0));
        assert_eq!(bin.y_max, 0.0, "bins hang outside the front edge");
        // Each team's bin is in the front corner diagonally opposite its start area.
        assert!((bin.centre().x - area.centre().x).abs() > 2000.0);
        assert_eq!(field::bin(team.other()), bin.mirror());
        assert_eq!(field::start_pose(team.other()), mirror_pose(&pose));
    }
    assert_eq!(field::start_pose(Team::Blue).translation.vector.x, 250.0);
}

#[test]
fn configurations_parse_and_print() {
    for config in FieldConfig::all() {
        assert_eq!(config.to_string().parse::<FieldConfig>(), Ok(config));
    }
    let c: FieldConfig = " 4:2 ".parse().unwrap();
    assert_eq!((c.side(), c.centre()), (4, 2));
    let err = |s: &str| s.parse::<FieldConfig>().unwrap_err();
    assert_eq!(err("0:1"), FieldConfigError::Side("0".into()));
    assert_eq!(err("10:1"), FieldConfigError::Side("10".into()));
    assert_eq!(err("300:1"), FieldConfigError::Side("300".into()));
    assert_eq!(err("1:5"), FieldConfigError::Centre("5".into()));
    assert_eq!(err("1:0"), FieldConfigError::Centre("0".into()));
    for bad in ["", "4", "4:", ":2", "a:1", "4:2:1", "-1:2", "4,2", "+4:2"] {
        assert_eq!(err(bad), FieldConfigError::Format(bad.into()), "{bad:?}");
    }
    assert_eq!(err("0:1").to_string(), "side card `0` is out of range: it must be 1 to 9");
    assert_eq!(err("1:7").to_string(), "centre card `7` is out of range: it must be 1 to 4");
    assert_eq!(
        err("x").to_string(),
        "field configuration `x` is not SIDE:CENTRE (for example 4:2)"
    );
    assert_eq!(FieldConfig::new(9, 4).map(|c| c.to_string()), Ok("9:4".into()));
    assert!(FieldConfig::new(9, 5).is_err());
}

#[test]
fn configurations_serialise_as_text_and_are_checked_when_read() {
    let config = FieldConfig::new(7, 3).unwrap();
    assert_eq!(serde_json::to_string(&config).unwrap(), "\"7:3\"");
    assert_eq!(serde_json::from_str::<FieldConfig>("\"7:3\"").unwrap(), config);
    assert!(serde_json::from_str::<FieldConfig>("\"0:3\"").is_err());
}

#[test]
fn weights_follow_the_rules() {
    assert_eq!(ElementKind::Tomato.grams(), 150);
    assert_eq!(ElementKind::WhiteCorn.grams(), 250);
    assert_eq!(ElementKind::Orange.grams(), 300);
    assert_eq!(ElementKind::BlackCorn.grams(), 0);
}
