//! What a perception update costs per sighting as a reading grows from 1,000 to 16,000
//! sightings (a robot over the link may send that many), next to the 1,000-sighting reading
//! measured in the same run: a ratio near 1 at every size is linear time.
//! `cargo bench -p profeta-tests --bench perception`.
//!
//! Timing uses the wall clock: this measures the host, it decides nothing a robot does.

use std::time::{Duration, Instant};

use nalgebra::{Isometry2, Point2, Vector2};
use profeta_engine::Agent;
use profeta_host::arena::frame::OwnFrame;
use profeta_host::arena::perception::{ON_THE_TABLE, Perception, Reading};
use profeta_sim::{ElementId, ElementKind, Seen, Sensors, Team};

/// `n` sightings of the table's elements, all moved by `shift` mm, so that every one changes.
fn sensors(n: usize, shift: f64) -> Sensors {
    let count = profeta_sim::field::ELEMENT_COUNT;
    let seen = (0..n)
        .map(|i| Seen {
            element: ElementId((i % count) as u8),
            kind: ElementKind::WhiteCorn,
            position: Point2::new((i % 3000) as f64 + shift, (i / 3000) as f64),
        })
        .collect();
    Sensors {
        time_ms: 0,
        time_left_ms: 90_000,
        pose: Isometry2::new(Vector2::new(250.0, 1850.0), 0.0),
        seen,
        opponent: None,
        contact: false,
        blocked: false,
        tank: Vec::new(),
    }
}

/// The median time of one update, the readings alternating so that each one changes all.
fn per_update(n: usize) -> Duration {
    let mut agent = Agent::new(&profeta_syntax::Agent::default()).expect("an empty agent");
    let mut perception = Perception::default();
    let readings = [sensors(n, 0.0), sensors(n, 1.0)];
    let mut times: Vec<Duration> = (0..11)
        .map(|i| {
            let reading = Reading { sensors: &readings[i % 2], score: 0, signals: ON_THE_TABLE };
            let start = Instant::now();
            perception.perceive(&mut agent, &reading, OwnFrame::of(Team::Blue));
            let time = start.elapsed();
            agent.take_trace();
            time
        })
        .collect();
    times.sort();
    times[times.len() / 2]
}

fn main() {
    let base = per_update(1_000);
    let per = |d: Duration, n: usize| d.as_secs_f64() * 1e9 / n as f64;
    println!(
        "{:>10} {:>14} {:>16} {:>10}",
        "sightings", "update (ms)", "per sighting (ns)", "ratio"
    );
    for n in [1_000, 2_000, 4_000, 8_000, 16_000] {
        let time = if n == 1_000 { base } else { per_update(n) };
        let ratio = per(time, n) / per(base, 1_000);
        println!("{n:>10} {:>14.2} {:>16.0} {ratio:>9.2}x", time.as_secs_f64() * 1e3, per(time, n));
    }
}
