//! Every lesson's exercises against the truth: each truth exercise's solution state
//! meets it and its counter-example does not, measured as the page and
//! `shadowlab exercise` measure (the ray tracer at `CHECK_SIZE`); each question's
//! states apply, its answer is one of its options, and the CLI's verdicts are the
//! ones computed here.

mod common;

use common::gpu;
use shadowlab::course::lesson::{query_pairs, State};
use shadowlab::state::exercise::Check;
use shadowlab::LESSONS;

fn state(desc: &'static shadowlab::LessonDesc, query: &str, max: u32) -> State {
    let mut state = State::new(desc, max);
    state.apply_all(query_pairs(query)).unwrap_or_else(|e| panic!("{}: `{query}`: {e}", desc.id));
    state
}

#[test]
fn every_exercise_is_met_by_its_solution_and_not_by_its_counter_example() {
    let gpu = gpu();
    let mut failures = Vec::new();
    let mut checked = 0;
    for desc in LESSONS {
        if desc.id != "overview" {
            assert!(desc.exercises.len() >= 3, "{} has {} exercises", desc.id, desc.exercises.len());
        }
        for (i, ex) in desc.exercises.iter().enumerate() {
            let n = i + 1;
            match ex.check {
                Check::Predict { options, answer } => {
                    assert!(answer < options.len() && options.len() >= 2, "{} {n}", desc.id);
                    state(desc, ex.solution, gpu.max_texture_size());
                    state(desc, ex.counter, gpu.max_texture_size());
                }
                Check::Truth(_) => {
                    for (query, want) in [(ex.solution, true), (ex.counter, false)] {
                        let s = state(desc, query, gpu.max_texture_size());
                        let figures = shadowlab::edges::cli::exercise_figures(&gpu, s.clone()).unwrap();
                        let met = ex.met(&s, &figures);
                        eprintln!("{} exercise {n} `{query}`: met={met} {figures:?}", desc.id);
                        if met != want {
                            failures.push(format!(
                                "{} exercise {n}: `{query}` should {}be met ({figures:?})",
                                desc.id,
                                if want { "" } else { "not " }
                            ));
                        }
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked >= 20, "{checked} verdicts");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
