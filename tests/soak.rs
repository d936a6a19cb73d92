//! Soak, on lavapipe: 400 lesson switches and 400 resolution changes through
//! `Stage`, each rendered. Afterwards wgpu's live-object counts (buffers, views, bind
//! groups, shader modules, buffer and texture memory) are back where they were after
//! a warm-up, and the process's resident memory grew by less than 10%: a lecturer's
//! 90-minute session leaks nothing per change.
//!
//! The warm-up is long (100 of each lesson): the first hundred builds of a lesson
//! grow the process by 15–40 MB (lavapipe's shader compiler and the allocator
//! settling), after which 1 200 more move it by under 1 MB. The counters are exact,
//! so a leak of one GPU object per change fails after any number of changes; 400 of
//! each keep the run near a minute (1 000 took 160 s of CI). wgpu-hal's `textures`
//! and `render_pipelines` counters are printed but not compared: on Vulkan they do
//! not count creations (they go negative), a counter bug, not a leak.

mod common;

use shadowlab::course::lessons::LESSONS;
use shadowlab::gpu::Target;
use shadowlab::Stage;

/// The counters compared, and (printed only) the two that are broken on Vulkan.
fn counts(gpu: &shadowlab::gpu::Gpu) -> (Vec<(&'static str, isize)>, (isize, isize)) {
    let c = gpu.device.get_internal_counters().hal;
    let compared = vec![
        ("buffers", c.buffers.read()),
        ("texture views", c.texture_views.read()),
        ("bind groups", c.bind_groups.read()),
        ("shader modules", c.shader_modules.read()),
        ("samplers", c.samplers.read()),
        ("query sets", c.query_sets.read()),
        ("buffer memory", c.buffer_memory.read()),
        ("texture memory", c.texture_memory.read()),
    ];
    (compared, (c.textures.read(), c.render_pipelines.read()))
}

/// Resident set size in KiB (Linux: /proc/self/statm, in pages).
fn resident_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    statm.split_whitespace().nth(1).and_then(|p| p.parse::<u64>().ok()).unwrap_or(0) * 4
}

/// Wait for the GPU, and take the pass timer's read-back in flight (a buffer that
/// lives from one frame to the next) so that counts compare like with like.
fn settle(gpu: &shadowlab::gpu::Gpu, target: &Target) {
    for _ in 0..2 {
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        if let Some(timer) = &target.timer {
            timer.poll();
        }
    }
}

#[test]
fn switching_lessons_and_resolutions_leaks_nothing() {
    let gpu = common::gpu();
    let target = Target::new(&gpu, 64, 36).unwrap();
    let cycle = |n: usize| {
        for i in 0..n {
            let desc = LESSONS[i % LESSONS.len()];
            let mut stage = Stage::new(&gpu, desc);
            stage.render(&gpu, &target);
            if i % 50 == 0 {
                settle(&gpu, &target);
            }
        }
        settle(&gpu, &target);
    };
    let resolutions = |stage: &mut Stage, n: usize| {
        let (min, default, max) = range(stage.desc()).expect("a resolution");
        for i in 0..n {
            // Up and down the resolution's range (to 256: the soak is about what each
            // change leaves behind, not about peaks), powers of two and odd sizes.
            let res = [min, default, max.min(256), min + 3, default / 2 + 1][i % 5];
            stage.state.apply("res", &res.max(min).to_string()).unwrap();
            stage.render(&gpu, &target);
            if i % 50 == 0 {
                settle(&gpu, &target);
            }
        }
        settle(&gpu, &target);
    };
    // Warm-up: 100 builds of every lesson, and every lesson through every resolution
    // the soak uses (resident memory is a high-water mark: the soak must not reach a
    // new peak by design).
    cycle(LESSONS.len() * 100);
    for desc in LESSONS.iter().filter(|d| range(d).is_some_and(|(min, _, max)| max > min)) {
        resolutions(&mut Stage::new(&gpu, desc), 10);
    }
    settle(&gpu, &target);
    let (before, memory_before) = (counts(&gpu), resident_kib());

    const CHANGES: usize = 400;
    cycle(CHANGES);
    eprintln!("resident memory after {CHANGES} switches: {} KiB", resident_kib());
    for desc in LESSONS.iter().filter(|d| range(d).is_some_and(|(min, _, max)| max > min)) {
        let mut stage = Stage::new(&gpu, desc);
        resolutions(&mut stage, CHANGES / LESSONS.len() + 1);
        eprintln!("resident memory after {}'s resolutions: {} KiB", desc.id, resident_kib());
    }
    settle(&gpu, &target);
    let (after, memory_after) = (counts(&gpu), resident_kib());
    eprintln!("live GPU objects before → after: {:?} → {:?}", before.0, after.0);
    eprintln!("(not compared: hal textures, render pipelines {:?} → {:?})", before.1, after.1);
    eprintln!("resident memory {memory_before} KiB → {memory_after} KiB");
    assert_eq!(after.0, before.0, "GPU objects left behind");
    assert!(
        memory_after * 10 < memory_before * 11,
        "resident memory grew from {memory_before} to {memory_after} KiB"
    );
}

/// The lesson's resolution: (min, default, max).
fn range(desc: &shadowlab::course::lesson::LessonDesc) -> Option<(i32, i32, i32)> {
    let spec = desc.resolution_spec()?;
    match (spec.kind, spec.default) {
        (
            shadowlab::state::params::Kind::Size { min, max, .. },
            shadowlab::state::params::Value::Int(default),
        ) => Some((min, default, max)),
        _ => None,
    }
}

/// Fifty models loaded one after another into a lesson (each read from its file
/// bytes again, the bunny and the open bowl in turn), each rendered: the GPU's
/// live objects are where they were after the first, and every model but the one
/// loaded last is freed (no state, scene or cache keeps a replaced model).
#[test]
fn loading_one_model_after_another_leaks_nothing() {
    use shadowlab::truth::model::{gltf, samples};
    use std::sync::{Arc, Weak};
    let gpu = common::gpu();
    let target = Target::new(&gpu, 64, 36).unwrap();
    let bowl = samples::bowl(24, 6).unwrap();
    let bowl = gltf::glb(&[gltf::Primitive {
        positions: bowl.positions,
        indices: Some(bowl.indices),
        mode: 4,
        matrix: glam::Mat4::IDENTITY,
    }]);
    let files = [samples::BUNNY_GLB.to_vec(), bowl];
    for lesson in ["shadow-volumes", "light-maps", "vertex-shadows"] {
        let mut stage = Stage::new(&gpu, shadowlab::course::lessons::find(lesson).unwrap());
        let load = |i: usize, stage: &mut Stage| {
            let model = Arc::new(gltf::load("m.glb", &files[i % 2]).unwrap());
            let weak = Arc::downgrade(&model);
            stage.state.set_model(Some(model)).unwrap();
            stage.render(&gpu, &target);
            weak
        };
        // Two of each first: the lesson's buffers and caches at their size.
        for i in 0..4 {
            load(i, &mut stage);
        }
        settle(&gpu, &target);
        let before = counts(&gpu);
        let loaded: Vec<Weak<_>> = (0..50).map(|i| load(i, &mut stage)).collect();
        settle(&gpu, &target);
        let after = counts(&gpu);
        eprintln!("{lesson}: live GPU objects before → after 50 models: {:?} → {:?}", before.0, after.0);
        assert_eq!(after.0, before.0, "{lesson}: GPU objects left behind by replaced models");
        let alive = loaded.iter().filter(|w| w.strong_count() > 0).count();
        assert_eq!(alive, 1, "{lesson}: {alive} of 50 models still held; only the last should be");
    }
}
