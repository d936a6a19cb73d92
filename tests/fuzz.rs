//! Fuzzing what a user can type: 10 000 random command lines through `cli::parse`
//! and 10 000 random key=value sets through every lesson's state, each rejection a
//! message, nothing panicking; a sample of the states that were accepted is then
//! rendered (32×18, on lavapipe) inside an error scope, which must stay empty. The
//! seed is printed; `SHADOWLAB_FUZZ_SEED=N cargo test --test fuzz` replays a run.

mod common;

use shadowlab::course::lessons::LESSONS;
use shadowlab::{Stage, State};

/// xorshift64*: enough randomness for this, and no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

fn seed() -> u64 {
    let seed = std::env::var("SHADOWLAB_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or_else(|| {
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(1, |d| d.as_nanos() as u64)
    });
    eprintln!("fuzz seed {seed} (replay: SHADOWLAB_FUZZ_SEED={seed})");
    seed.max(1)
}

/// Values a user (or a cat on the keyboard) might give.
const VALUES: &[&str] = &[
    "",
    " ",
    "0",
    "1",
    "-1",
    "2",
    "16",
    "64",
    "1024",
    "8192",
    "99999",
    "4294967296",
    "99999999999999999999999",
    "-99999999999",
    "0.5",
    "1e308",
    "-1e308",
    "1e-308",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "1,2",
    "1,2,3",
    "1,2,3,4",
    "0,0,0",
    "0,1,0",
    "0,-1,0",
    "2.5,7,3",
    "nan,1,2",
    "1e308,1e308,1e308",
    ",,",
    "1,,2",
    "true",
    "false",
    "yes",
    "none",
    "pcf",
    "hardware",
    "zpass",
    "zfail",
    "inside",
    "free",
    "bilinear",
    "nearest",
    "matrix",
    "slide",
    "é",
    "тень",
    "😀",
    "\u{0}",
    "\u{202e}",
    "a=b",
    "=",
    "&",
    "%",
    "%zz",
    "../../etc/passwd",
    "1x1",
    "0x0",
    "640x360",
    "x",
    "10000000x10000000",
    "1X1",
];

#[test]
fn random_command_lines_parse_or_say_why() {
    let mut rng = Rng(seed());
    let subcommands = [
        "render",
        "bench",
        "lessons",
        "shader",
        "thumbnails",
        "stills",
        "exercise",
        "compare",
        "app",
        "help",
        "junk",
        "--help",
    ];
    let flags = [
        "--lesson",
        "--out",
        "--size",
        "--set",
        "--light",
        "--res",
        "--frames",
        "--mask",
        "--scene",
        "--shader",
        "--plane-normal",
        "--camera",
        "--with-prelude",
        "--check",
        "--answer",
        "--states",
        "--lang",
        "-h",
        "--help",
        "--junk",
        "-",
        "--",
    ];
    let ids: Vec<&str> = LESSONS.iter().map(|d| d.id).collect();
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..10_000 {
        let mut args: Vec<String> = Vec::new();
        if rng.below(10) > 0 {
            args.push(rng.pick(&subcommands).to_string());
        }
        for _ in 0..rng.below(8) {
            args.push(rng.pick(&flags).to_string());
            if rng.below(6) > 0 {
                args.push(if rng.below(3) == 0 { rng.pick(&ids) } else { rng.pick(VALUES) }.to_string());
            }
        }
        match shadowlab::edges::cli::parse(&args) {
            Ok(_) => accepted += 1,
            Err(e) => {
                refused += 1;
                assert!(!e.to_string().trim().is_empty(), "{args:?}: a refusal without a message");
            }
        }
    }
    eprintln!("command lines: {accepted} accepted, {refused} refused with a message");
    assert!(accepted > 100 && refused > 100, "the generator reaches both sides");
}

#[test]
fn random_settings_are_applied_or_refused_and_what_is_accepted_renders() {
    let mut rng = Rng(seed());
    let gpu = common::gpu();
    let target = shadowlab::gpu::Target::new(&gpu, 32, 18).unwrap();
    let (mut accepted, mut refused, mut rendered) = (0, 0, 0);
    for round in 0..10_000 {
        let desc = LESSONS[rng.below(LESSONS.len())];
        // The lesson's own keys (from its `lessons` line), the common ones, and junk.
        // The lesson's own keys with their defaults (its `lessons` line), then junk keys.
        let line = desc.describe();
        let known: Vec<(&str, &str)> =
            line.split_whitespace().skip(1).filter_map(|kv| kv.split_once('=')).collect();
        let junk = ["junk", "", "LIGHT", "res ", "bench", "light2 ", "normal\u{0}"];
        let mut state = State::new(desc, gpu.max_texture_size());
        let plausible = ["1", "0", "2", "8", "2,4,1", "0.5", "pcf", "zpass"];
        let pairs: Vec<(&str, &str)> = (0..1 + rng.below(3))
            .map(|_| match rng.below(4) {
                // A known key with its default, a plausible value or anything; a junk key.
                0 => known[rng.below(known.len())],
                1 => (known[rng.below(known.len())].0, rng.pick(&plausible)),
                2 => (known[rng.below(known.len())].0, rng.pick(VALUES)),
                _ => (rng.pick(&junk), rng.pick(VALUES)),
            })
            .collect();
        let before = state.clone();
        match state.apply_all(pairs.iter().copied()) {
            Ok(_) => accepted += 1,
            Err(e) => {
                refused += 1;
                assert!(
                    !e.to_string().trim().is_empty(),
                    "{}: {pairs:?}: a refusal without a message",
                    desc.id
                );
                assert_eq!(state, before, "{}: {pairs:?}: a refused set changed the state", desc.id);
            }
        }
        // One at a time too: each is applied or refused on its own.
        for (k, v) in &pairs {
            if let Err(e) = state.apply(k, v) {
                assert!(!e.to_string().trim().is_empty());
            }
        }
        if round % 200 == 0 {
            let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
            let mut stage = Stage::with_state(&gpu, state.clone());
            stage.render(&gpu, &target);
            if let Some(e) = pollster::block_on(scope.pop()) {
                panic!("{}: {:?} rendered with a GPU error: {e}", desc.id, state.to_pairs());
            }
            rendered += 1;
        }
    }
    eprintln!(
        "settings: {accepted} sets accepted, {refused} refused with a message, {rendered} rendered at 32×18"
    );
    assert!(accepted > 500 && refused > 500, "the generator reaches both sides");
}
