//! The bundled strategies on the simulated table: corn2010 scores on every field
//! configuration, and corn2010 against tomato2010 is deterministic and mirror-symmetric.

use profeta_tests::{component, profeta};

/// Plays `blue` against `yellow` on `config`; returns both scores in grams, blue's first,
/// read from the summary `profeta match` prints, and the replay's bytes.
fn play(blue: &str, yellow: &str, config: &str) -> ([u32; 2], Vec<u8>) {
    let dir = std::env::temp_dir().join(format!("profeta-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let replay = dir.join(format!("{blue}-{yellow}-{}.json", config.replace(':', "-")));
    let (b, y) = (component(blue), component(yellow));
    let (b, y, r) = (b.to_str().unwrap(), y.to_str().unwrap(), replay.to_str().unwrap());
    let out = profeta(&["match", "--blue", b, "--yellow", y, "--config", config, "--replay", r]);
    assert_eq!(out.code, 0, "{config}: {}\n{}", out.stdout, out.stderr);
    let grams = |team: &str| -> u32 {
        let line = out.stdout.lines().find(|l| l.trim_start().starts_with(team)).unwrap();
        let g = line.trim_end().strip_suffix(" g").unwrap();
        g.rsplit(' ').next().unwrap().parse().unwrap()
    };
    let bytes = std::fs::read(&replay).unwrap();
    let _ = std::fs::remove_file(&replay);
    ([grams("blue "), grams("yellow ")], bytes)
}

/// corn2010 as blue against idle on the four configurations of side card `side`.
fn corn_scores_on_side_card(side: u8) {
    for centre in 1..=4 {
        let config = format!("{side}:{centre}");
        let ([corn, idle], _) = play("corn2010", "idle", &config);
        assert!(corn > 0, "corn2010 scored nothing on {config}");
        assert_eq!(idle, 0, "idle scored on {config}");
    }
}

#[test]
fn corn2010_scores_with_side_card_1() {
    corn_scores_on_side_card(1);
}
#[test]
fn corn2010_scores_with_side_card_2() {
    corn_scores_on_side_card(2);
}
#[test]
fn corn2010_scores_with_side_card_3() {
    corn_scores_on_side_card(3);
}
#[test]
fn corn2010_scores_with_side_card_4() {
    corn_scores_on_side_card(4);
}
#[test]
fn corn2010_scores_with_side_card_5() {
    corn_scores_on_side_card(5);
}
#[test]
fn corn2010_scores_with_side_card_6() {
    corn_scores_on_side_card(6);
}
#[test]
fn corn2010_scores_with_side_card_7() {
    corn_scores_on_side_card(7);
}
#[test]
fn corn2010_scores_with_side_card_8() {
    corn_scores_on_side_card(8);
}
#[test]
fn corn2010_scores_with_side_card_9() {
    corn_scores_on_side_card(9);
}

#[test]
fn corn2010_against_tomato2010_twice_gives_the_same_replay_bytes() {
    let (first, a) = play("corn2010", "tomato2010", "5:3");
    let (second, b) = play("corn2010", "tomato2010", "5:3");
    assert_eq!(first, second);
    assert!(a == b, "two runs of the same match wrote different replays");
    assert!(first[0] > 0 && first[1] > 0, "both strategies score: {first:?}");
}

#[test]
fn corn2010_against_tomato2010_with_sides_swapped_swaps_the_scores() {
    let ([corn_blue, tomato_yellow], _) = play("corn2010", "tomato2010", "2:4");
    let ([tomato_blue, corn_yellow], _) = play("tomato2010", "corn2010", "2:4");
    assert_eq!((corn_blue, tomato_yellow), (corn_yellow, tomato_blue));
}
