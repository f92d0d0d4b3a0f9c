//! The Eurobot 2010 "Feed the World" field: every dimension, position, weight and rule of the
//! simulated table, in one place. `docs/table.md` explains where each number comes from and
//! what is simplified.
//!
//! # Frame
//!
//! Millimetres, `f64`. The origin is the front-left corner of the playing area (the corner by
//! yellow's bin); x runs along the 3000 mm front edge to the right, y from the front edge (where
//! the bins hang) to the back (the start areas and the raised zone). Headings are radians,
//! counter-clockwise from +x. The field is symmetric about the line x = 1500: [`mirror_point`],
//! [`mirror_heading`] and [`mirror_pose`] map one team's view onto the other's.
//!
//! ```text
//!  y=2100 +--------+------------------------------+--------+
//!         | blue   |    raised zone (oranges)     | yellow |
//!         | start  |______________________________| start  |
//!         |        .                              .        |
//!         |   18 ears of corn and 14 tomatoes on the grid  |
//!         |   x = 150 + 450 i, y = 128 + 250 j             |
//!     y=0 +--------+------------------------------+--------+
//!         | yellow |                              |  blue  |
//!         |  bin   |                              |  bin   |
//!         +--------+ y=-300                       +--------+
//!        x=0     x=500                        x=2500    x=3000
//! ```

use std::fmt;
use std::str::FromStr;

use nalgebra::{Complex, Isometry2, Point2, Translation2, Unit, UnitComplex};
use serde::{Deserialize, Serialize};

/// Length of the playing area along x, in millimetres.
pub const TABLE_LENGTH: f64 = 3000.0;
/// Depth of the playing area along y, in millimetres.
pub const TABLE_WIDTH: f64 = 2100.0;
/// The mirror line: the field is symmetric about x = `MIRROR_X`.
pub const MIRROR_X: f64 = TABLE_LENGTH / 2.0;
/// Thickness of the border walls, in millimetres (the simulation makes its walls thicker,
/// outwards, so that nothing tunnels through them; only the inner faces matter).
pub const WALL_THICKNESS: f64 = 22.0;

/// Duration of one simulation step, in milliseconds (the physics runs at 100 Hz).
pub const STEP_MS: u32 = 10;
/// Duration of a match, in milliseconds.
pub const MATCH_MS: u32 = 90_000;
/// Number of steps in a match: the match clock is `step * STEP_MS`.
pub const MATCH_STEPS: u32 = MATCH_MS / STEP_MS;

/// Side of a start area (square), in millimetres.
pub const START_AREA_SIZE: f64 = 500.0;
/// Width of a collecting bin along the front edge, in millimetres.
pub const BIN_WIDTH: f64 = 500.0;
/// Depth of a collecting bin beyond the front edge, in millimetres.
pub const BIN_DEPTH: f64 = 300.0;

/// The raised zone with the orange trees, against the back border between the start areas.
/// The simulation treats it as flat floor; only its front wall ([`RAISED_ZONE_WALL`]) and the
/// tree branches are obstacles.
pub const RAISED_ZONE: Rect = Rect { x_min: 770.0, y_min: 1600.0, x_max: 2230.0, y_max: 2100.0 };
/// The low wall along the front edge of the raised zone: an obstacle for robots and elements.
pub const RAISED_ZONE_WALL: Rect =
    Rect { x_min: 740.0, y_min: 1578.0, x_max: 2260.0, y_max: 1600.0 };

/// Radius of an ear of corn (a standing cylinder), in millimetres.
pub const CORN_RADIUS: f64 = 25.0;
/// Radius of a tomato (a ball), in millimetres.
pub const TOMATO_RADIUS: f64 = 50.0;
/// Radius of an orange (a ball on a branch), in millimetres.
pub const ORANGE_RADIUS: f64 = 50.0;
/// Radius of an orange-tree branch (a standing cylinder, an obstacle), in millimetres.
pub const BRANCH_RADIUS: f64 = 25.0;
/// Mass of a tomato, in grams: tomatoes are the only loose elements the physics pushes around.
pub const TOMATO_MASS_G: f64 = 150.0;
/// Linear and angular damping of a tomato rolling on the table, per second: a tomato pushed
/// to 0.5 m/s and let go rolls about 250 mm.
pub const TOMATO_DAMPING: f64 = 2.0;

/// x of the first grid column, in millimetres.
pub const GRID_X0: f64 = 150.0;
/// Spacing of the grid columns, in millimetres.
pub const GRID_DX: f64 = 450.0;
/// y of the first grid row, in millimetres.
pub const GRID_Y0: f64 = 128.0;
/// Spacing of the grid rows, in millimetres.
pub const GRID_DY: f64 = 250.0;
/// Number of grid columns (`i` is `0..GRID_COLUMNS`); column 3 is on the mirror line.
pub const GRID_COLUMNS: u8 = 7;
/// Number of grid rows (`j` is `0..GRID_ROWS`), counted from the front edge.
pub const GRID_ROWS: u8 = 6;

/// A team: one robot, one start area, one bin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Team {
    /// Starts in the back-left corner, scores in the front-right bin.
    Blue,
    /// Starts in the back-right corner, scores in the front-left bin.
    Yellow,
}

impl Team {
    /// Both teams, blue first: the order every per-team array and loop uses.
    pub const ALL: [Team; 2] = [Team::Blue, Team::Yellow];

    /// The opposing team.
    pub fn other(self) -> Team {
        match self {
            Team::Blue => Team::Yellow,
            Team::Yellow => Team::Blue,
        }
    }

    /// 0 for blue, 1 for yellow: the index into per-team arrays.
    pub fn index(self) -> usize {
        match self {
            Team::Blue => 0,
            Team::Yellow => 1,
        }
    }

    /// The team's name in lower case, as used in configuration and replays.
    pub fn name(self) -> &'static str {
        match self {
            Team::Blue => "blue",
            Team::Yellow => "yellow",
        }
    }
}

impl fmt::Display for Team {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An axis-aligned rectangle in field millimetres (`min` corner inclusive, `max` inclusive).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Smallest x.
    pub x_min: f64,
    /// Smallest y.
    pub y_min: f64,
    /// Largest x.
    pub x_max: f64,
    /// Largest y.
    pub y_max: f64,
}

impl Rect {
    /// Whether `p` lies inside the rectangle or on its border.
    pub fn contains(&self, p: &Point2<f64>) -> bool {
        p.x >= self.x_min && p.x <= self.x_max && p.y >= self.y_min && p.y <= self.y_max
    }

    /// The centre of the rectangle.
    pub fn centre(&self) -> Point2<f64> {
        Point2::new((self.x_min + self.x_max) / 2.0, (self.y_min + self.y_max) / 2.0)
    }

    /// The rectangle mirrored about x = [`MIRROR_X`].
    pub fn mirror(&self) -> Rect {
        Rect {
            x_min: TABLE_LENGTH - self.x_max,
            y_min: self.y_min,
            x_max: TABLE_LENGTH - self.x_min,
            y_max: self.y_max,
        }
    }
}

/// The team's 500 x 500 mm start area, in a back corner (blue left, yellow right).
pub fn start_area(team: Team) -> Rect {
    let blue = Rect {
        x_min: 0.0,
        y_min: TABLE_WIDTH - START_AREA_SIZE,
        x_max: START_AREA_SIZE,
        y_max: TABLE_WIDTH,
    };
    match team {
        Team::Blue => blue,
        Team::Yellow => blue.mirror(),
    }
}

/// The team's start pose: the centre of its start area, facing the front edge (heading
/// -π/2, built from its cosine and sine so that the two poses are exact mirrors).
pub fn start_pose(team: Team) -> Isometry2<f64> {
    let blue = Isometry2::from_parts(
        Translation2::from(start_area(Team::Blue).centre().coords),
        Unit::new_unchecked(Complex::new(0.0, -1.0)),
    );
    match team {
        Team::Blue => blue,
        Team::Yellow => mirror_pose(&blue),
    }
}

/// The team's collecting bin: 500 x 300 mm, hanging outside the front edge in the front corner
/// diagonally opposite its start area (blue right, yellow left). Its y range is negative.
pub fn bin(team: Team) -> Rect {
    let blue = Rect {
        x_min: TABLE_LENGTH - BIN_WIDTH,
        y_min: -BIN_DEPTH,
        x_max: TABLE_LENGTH,
        y_max: 0.0,
    };
    match team {
        Team::Blue => blue,
        Team::Yellow => blue.mirror(),
    }
}

/// `p` mirrored about x = [`MIRROR_X`]: what the other team sees at the same place.
pub fn mirror_point(p: &Point2<f64>) -> Point2<f64> {
    Point2::new(TABLE_LENGTH - p.x, p.y)
}

/// A heading mirrored about the y axis: `π - θ`, wrapped into (-π, π].
pub fn mirror_heading(theta: f64) -> f64 {
    let m = std::f64::consts::PI - theta;
    libm::atan2(libm::sin(m), libm::cos(m))
}

/// A pose mirrored about x = [`MIRROR_X`]: mirrored position, heading `π - θ` (computed on the
/// rotation's cosine and sine, so it is exact).
pub fn mirror_pose(pose: &Isometry2<f64>) -> Isometry2<f64> {
    let p = mirror_point(&Point2::from(pose.translation.vector));
    let r = pose.rotation.complex();
    Isometry2::from_parts(
        Translation2::from(p.coords),
        UnitComplex::new_unchecked(Complex::new(-r.re, r.im)),
    )
}

/// One point of the element grid: column `i` (0..7, left to right), row `j` (0..6, front to
/// back), at x = 150 + 450 i, y = 128 + 250 j.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct GridPoint {
    /// Column, 0 to 6; column 3 is on the mirror line.
    pub i: u8,
    /// Row, 0 to 5, counted from the front edge.
    pub j: u8,
}

impl GridPoint {
    /// The grid point at column `i`, row `j`.
    pub const fn new(i: u8, j: u8) -> GridPoint {
        GridPoint { i, j }
    }

    /// Its position in field millimetres.
    pub fn position(self) -> Point2<f64> {
        Point2::new(GRID_X0 + GRID_DX * f64::from(self.i), GRID_Y0 + GRID_DY * f64::from(self.j))
    }

    /// The grid point mirrored about the centre column.
    pub const fn mirror(self) -> GridPoint {
        GridPoint { i: GRID_COLUMNS - 1 - self.i, j: self.j }
    }
}

const fn g(i: u8, j: u8) -> GridPoint {
    GridPoint::new(i, j)
}

/// The 18 grid points that carry an ear of corn, in (i, j) order: the order of corn ids.
/// Column 3 carries rows 0 and 2; columns 2 and 4 rows 1 and 3; columns 1 and 5 rows 0, 2, 4;
/// columns 0 and 6 rows 1, 3, 5.
pub const CORN_POINTS: [GridPoint; 18] = [
    g(0, 1),
    g(0, 3),
    g(0, 5),
    g(1, 0),
    g(1, 2),
    g(1, 4),
    g(2, 1),
    g(2, 3),
    g(3, 0),
    g(3, 2),
    g(4, 1),
    g(4, 3),
    g(5, 0),
    g(5, 2),
    g(5, 4),
    g(6, 1),
    g(6, 3),
    g(6, 5),
];

/// The 14 grid points that carry a tomato, in (i, j) order: the order of tomato ids. They fill
/// the checkerboard squares the corn leaves free: column 3 rows 1 and 3; columns 2 and 4 rows 0
/// and 2; columns 1 and 5 rows 1 and 3; columns 0 and 6 rows 2 and 4.
pub const TOMATO_POINTS: [GridPoint; 14] = [
    g(0, 2),
    g(0, 4),
    g(1, 1),
    g(1, 3),
    g(2, 0),
    g(2, 2),
    g(3, 1),
    g(3, 3),
    g(4, 0),
    g(4, 2),
    g(5, 1),
    g(5, 3),
    g(6, 2),
    g(6, 4),
];

/// The fake ears chosen by each side card (index `side - 1`): two grid points in the right
/// half, each also fake at its mirror point, so four fake ears per side card.
pub const SIDE_CARD_FAKES: [[GridPoint; 2]; 9] = [
    [g(5, 2), g(6, 3)],
    [g(5, 2), g(6, 5)],
    [g(5, 2), g(6, 1)],
    [g(5, 4), g(6, 1)],
    [g(5, 4), g(6, 5)],
    [g(5, 4), g(6, 3)],
    [g(4, 3), g(6, 3)],
    [g(4, 3), g(6, 5)],
    [g(4, 3), g(6, 1)],
];

/// The fake ears chosen by each centre card (index `centre - 1`): one grid point on the mirror
/// line and one in the right half that is also fake at its mirror point, so three fake ears
/// per centre card.
pub const CENTRE_CARD_FAKES: [[GridPoint; 2]; 4] =
    [[g(3, 2), g(5, 0)], [g(3, 2), g(4, 1)], [g(3, 0), g(5, 0)], [g(3, 0), g(4, 1)]];

/// Number of fake (black) ears in every configuration.
pub const FAKE_EARS: usize = 7;

/// The 12 oranges, three per tree on the raised zone, in field millimetres: left trees first
/// (front tree, then back tree), then the right trees; per tree the branches 250, 200 and
/// 150 mm tall. Each orange sits on a branch of radius [`BRANCH_RADIUS`] at the same x, y.
pub const ORANGE_POSITIONS: [(f64, f64); 12] = [
    (1385.0, 1730.0),
    (1330.0, 1805.0),
    (1305.0, 1680.0),
    (1385.0, 1955.0),
    (1330.0, 2030.0),
    (1305.0, 1905.0),
    (1615.0, 1730.0),
    (1670.0, 1805.0),
    (1695.0, 1680.0),
    (1615.0, 1955.0),
    (1670.0, 2030.0),
    (1695.0, 1905.0),
];

/// What a field element is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    /// A real ear of corn: planted upright, can be picked, 250 g.
    WhiteCorn,
    /// A fake ear of corn: fixed to the table, an obstacle, cannot be picked, scores nothing.
    BlackCorn,
    /// A tomato: a loose ball the robots push around and can pick, 150 g.
    Tomato,
    /// An orange on a tree of the raised zone, 300 g; not reachable in this simulation.
    Orange,
}

impl ElementKind {
    /// What the element scores, in grams, when it ends in a bin.
    pub fn grams(self) -> u32 {
        match self {
            ElementKind::WhiteCorn => 250,
            ElementKind::BlackCorn => 0,
            ElementKind::Tomato => 150,
            ElementKind::Orange => 300,
        }
    }

    /// Its radius in millimetres.
    pub fn radius(self) -> f64 {
        match self {
            ElementKind::WhiteCorn | ElementKind::BlackCorn => CORN_RADIUS,
            ElementKind::Tomato => TOMATO_RADIUS,
            ElementKind::Orange => ORANGE_RADIUS,
        }
    }

    /// Its name in snake case (`white_corn`, `black_corn`, `tomato`, `orange`).
    pub fn name(self) -> &'static str {
        match self {
            ElementKind::WhiteCorn => "white_corn",
            ElementKind::BlackCorn => "black_corn",
            ElementKind::Tomato => "tomato",
            ElementKind::Orange => "orange",
        }
    }
}

impl fmt::Display for ElementKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Identifies one field element, the same in every configuration: ears of corn are 0..18 (in
/// [`CORN_POINTS`] order, whatever their colour), tomatoes 18..32 ([`TOMATO_POINTS`] order),
/// oranges 32..44 ([`ORANGE_POSITIONS`] order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ElementId(pub u8);

/// Number of field elements: 18 ears, 14 tomatoes, 12 oranges.
pub const ELEMENT_COUNT: usize = CORN_POINTS.len() + TOMATO_POINTS.len() + ORANGE_POSITIONS.len();

/// Every element's name, by id: written out, since perception and the replay name elements
/// at every step.
const ELEMENT_NAMES: [&str; ELEMENT_COUNT] = [
    "c0", "c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8", "c9", "c10", "c11", "c12", "c13", "c14",
    "c15", "c16", "c17", "t0", "t1", "t2", "t3", "t4", "t5", "t6", "t7", "t8", "t9", "t10", "t11",
    "t12", "t13", "o0", "o1", "o2", "o3", "o4", "o5", "o6", "o7", "o8", "o9", "o10", "o11",
];

impl ElementId {
    /// A short stable name: `c0`..`c17` for ears, `t0`..`t13` for tomatoes, `o0`..`o11` for
    /// oranges (what a strategy's beliefs can use).
    pub fn name(self) -> &'static str {
        ELEMENT_NAMES[usize::from(self.0)]
    }
}

impl fmt::Display for ElementId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One element as the field configuration lays it out before the match.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ElementSpec {
    /// Its id.
    pub id: ElementId,
    /// What it is.
    pub kind: ElementKind,
    /// Where it stands, in field millimetres.
    pub position: Point2<f64>,
}

/// All 44 elements of a configuration, in id order.
pub fn elements(config: FieldConfig) -> Vec<ElementSpec> {
    let fakes = config.fake_ears();
    let corn = CORN_POINTS.iter().map(|p| {
        let kind = if fakes.contains(p) { ElementKind::BlackCorn } else { ElementKind::WhiteCorn };
        (kind, p.position())
    });
    let tomatoes = TOMATO_POINTS.iter().map(|p| (ElementKind::Tomato, p.position()));
    let oranges = ORANGE_POSITIONS.iter().map(|&(x, y)| (ElementKind::Orange, Point2::new(x, y)));
    corn.chain(tomatoes)
        .chain(oranges)
        .enumerate()
        .map(|(n, (kind, position))| ElementSpec {
            id: ElementId(u8::try_from(n).expect("44 elements")),
            kind,
            position,
        })
        .collect()
}

/// The id of the element that stands at the mirror image of `id`'s place.
pub fn mirror_element(id: ElementId) -> ElementId {
    let n = usize::from(id.0);
    let corn = CORN_POINTS.len();
    let tomatoes = corn + TOMATO_POINTS.len();
    let index = |points: &[GridPoint], p: GridPoint| {
        points.iter().position(|q| *q == p.mirror()).expect("the grid is symmetric")
    };
    let mirrored = if n < corn {
        index(&CORN_POINTS, CORN_POINTS[n])
    } else if n < tomatoes {
        corn + index(&TOMATO_POINTS, TOMATO_POINTS[n - corn])
    } else {
        // Oranges: the right trees are the left ones, six entries further.
        let k = n - tomatoes;
        tomatoes + (k + 6) % 12
    };
    ElementId(u8::try_from(mirrored).expect("44 elements"))
}

/// The field configuration drawn before a match: a side card (1-9) and a centre card (1-4)
/// that together choose the 7 fake ears. Written `SIDE:CENTRE`, for example `4:2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct FieldConfig {
    side: u8,
    centre: u8,
}

/// Why a field configuration was rejected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FieldConfigError {
    /// The text is not two numbers separated by a colon.
    #[error("field configuration `{0}` is not SIDE:CENTRE (for example 4:2)")]
    Format(String),
    /// The side card is not 1 to 9.
    #[error("side card `{0}` is out of range: it must be 1 to 9")]
    Side(String),
    /// The centre card is not 1 to 4.
    #[error("centre card `{0}` is out of range: it must be 1 to 4")]
    Centre(String),
}

impl FieldConfig {
    /// Number of configurations: 9 side cards times 4 centre cards.
    pub const COUNT: usize = 36;

    /// The configuration of side card `side` (1-9) and centre card `centre` (1-4).
    pub fn new(side: u8, centre: u8) -> Result<FieldConfig, FieldConfigError> {
        if !(1..=9).contains(&side) {
            return Err(FieldConfigError::Side(side.to_string()));
        }
        if !(1..=4).contains(&centre) {
            return Err(FieldConfigError::Centre(centre.to_string()));
        }
        Ok(FieldConfig { side, centre })
    }

    /// The side card, 1 to 9.
    pub fn side(self) -> u8 {
        self.side
    }

    /// The centre card, 1 to 4.
    pub fn centre(self) -> u8 {
        self.centre
    }

    /// All 36 configurations, side card first: 1:1, 1:2, .. 1:4, 2:1, .. 9:4.
    pub fn all() -> impl Iterator<Item = FieldConfig> {
        (1..=9u8).flat_map(|side| (1..=4u8).map(move |centre| FieldConfig { side, centre }))
    }

    /// The 7 grid points whose ears are fake (black), in (i, j) order.
    pub fn fake_ears(self) -> [GridPoint; FAKE_EARS] {
        let [s1, s2] = SIDE_CARD_FAKES[usize::from(self.side - 1)];
        let [c1, c2] = CENTRE_CARD_FAKES[usize::from(self.centre - 1)];
        let mut fakes = [s1, s1.mirror(), s2, s2.mirror(), c1, c2, c2.mirror()];
        fakes.sort();
        fakes
    }
}

impl fmt::Display for FieldConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.side, self.centre)
    }
}

impl FromStr for FieldConfig {
    type Err = FieldConfigError;

    fn from_str(s: &str) -> Result<FieldConfig, FieldConfigError> {
        let format = || FieldConfigError::Format(s.to_string());
        let (side, centre) = s.trim().split_once(':').ok_or_else(format)?;
        let (side, centre) = (side.trim(), centre.trim());
        let number = |t: &str| {
            if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
                Err(format())
            } else {
                Ok(t.parse::<u8>().ok())
            }
        };
        let side_card = number(side)?.filter(|n| (1..=9).contains(n));
        let centre_card = number(centre)?.filter(|n| (1..=4).contains(n));
        match (side_card, centre_card) {
            (None, _) => Err(FieldConfigError::Side(side.to_string())),
            (_, None) => Err(FieldConfigError::Centre(centre.to_string())),
            (Some(side), Some(centre)) => Ok(FieldConfig { side, centre }),
        }
    }
}

impl TryFrom<String> for FieldConfig {
    type Error = FieldConfigError;

    fn try_from(s: String) -> Result<FieldConfig, FieldConfigError> {
        s.parse()
    }
}

impl From<FieldConfig> for String {
    fn from(config: FieldConfig) -> String {
        config.to_string()
    }
}
