//! # Light maps
//!
//! What the learner should see: the receiver's lighting baked into a texture,
//! texel by texel, with ray-cast shadows from every light; drawing it is one
//! texture read. Three things to feel: memory (N² × 4 bytes, shown), texel density
//! (lower N: blocky or blurry shadows; "nearest" shows the texels), and that it is
//! static: turn off "re-bake automatically", move the light, and the baked shadow
//! stays where it was until "Re-bake now". A big bake runs progressively over
//! frames with a progress bar (no threads on the web) and restarts on any change.

mod inspect;
mod render;

pub use render::*;

pub mod atlas;
pub mod bake;

use crate::course::inspect::Inspector;
use crate::course::lesson::{Action, Card, Claim, Frame, Lesson, LessonDesc, OverviewEntry, State};
use crate::course::lesson::{Check, Exercise, Part};
use crate::gpu::shaders::Shader;
use crate::i18n::{tr, Lang};
use crate::state::params::{Spec, DEFAULT_LIGHT};
use crate::state::settings::Settings as _;
use crate::truth::lights::{
    light_samples, Light, AREA_RADIUS, LIGHT1_ON, LIGHT2, LIGHT2_ON, LIGHT2_POSITION,
};
use crate::truth::scene::Role;
use crate::truth::visibility::Occlusion;
use bake::{Bake, BakeInput};
use glam::Vec3;

crate::choice! {
    /// How the map is sampled: blended between texels, or each texel shown.
    pub enum Filter {
        Bilinear = ("bilinear", tr("bilinear", "билинейная")),
        Nearest = ("nearest", tr("nearest (show the texels)", "ближайший (видны тексели)")),
    }
}

crate::choice! {
    /// Empty texels between the atlas's charts, filled from the nearest chart.
    pub enum Padding {
        P0 = ("0", tr("0 texels (seams)", "0 текселей (швы)")),
        P1 = ("1", tr("1 texel", "1 тексель")),
        P2 = ("2", tr("2 texels", "2 текселя")),
        P4 = ("4", tr("4 texels", "4 текселя")),
    }
}

impl Padding {
    pub fn texels(self) -> u32 {
        atlas::PADDINGS[self as usize]
    }
}

crate::choice! {
    /// What the surfaces show: their baked light, or how many texels cover them.
    pub enum View {
        Lit = ("lit", tr("baked light", "запечённый свет")),
        Density = ("density", tr("texel density (heatmap)", "плотность текселей (тепловая карта)")),
    }
}

crate::settings! {
    pub struct Settings {
        texels: u32 = 128, "texels", tr("Light-map texels per side", "Текселей карты освещения по стороне"),
            Size { min: 8, max: 1024, texture: true };
        rebake: bool = true, "rebake", tr("Re-bake automatically", "Пересчитывать автоматически"), Bool;
        light1_on: bool = true, "light1-on", LIGHT1_ON, Bool;
        light2_on: bool = false, "light2-on", LIGHT2_ON, Bool;
        light2: Vec3 = LIGHT2, "light2", LIGHT2_POSITION, Point;
        baked_light: Vec3 = DEFAULT_LIGHT, "baked-light", tr("Light 1 as baked", "Источник 1 при расчёте"), Point;
        moved_light: Vec3 = DEFAULT_LIGHT, "moved-light",
            tr("Move the light to (after the bake)", "Переместить источник в (после расчёта)"), Point;
        baked_light2: Vec3 = LIGHT2, "baked-light2", tr("Light 2 as baked", "Источник 2 при расчёте"), Point;
        filter: Filter = Filter::Bilinear, "filter", tr("Filtering", "Фильтрация"), Choice;
        samples: u32 = 1, "samples",
            tr("Area-light samples per texel", "Выборок протяжённого источника на тексель"), Int { min: 1, max: 16 };
        radius: f32 = 0.6, "radius", AREA_RADIUS, Float { min: 0.0, max: 2.0 };
        padding: Padding = Padding::P2, "padding",
            tr("Atlas padding between charts", "Поля между островами атласа"), Choice;
        view: View = View::Lit, "view", tr("Show", "Показать"), Choice;
        atlas: bool = false, "atlas", tr("Show the atlas (inset)", "Показать атлас (врезка)"), Bool;
    }
}

pub const SHADER: Shader = Shader { file: "light-maps.wgsl", source: include_str!("light-maps.wgsl") };

const CARD: Card = Card {
    thumbnail: "texels=16&filter=nearest&camera=3.3,4,5.4",
    outcome: tr(
        "Bake the light of every texel of a surface ahead of time, and say what that costs in memory and what it cannot follow.",
        "Заранее рассчитать свет каждого текселя поверхности и сказать, сколько это стоит памяти и за чем оно не успевает.",
    ),
    pros: &[Claim { text: tr("fast at render time", "скорость на этапе рендеринга"), state: "texels=512" }],
    cons: &[
        Claim { text: tr("memory", "память"), state: "texels=1024" },
        Claim { text: tr("static", "статичность"), state: "rebake=0&light=-3,6,2" },
    ],
};

/// What a student does here (see `crate::state::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "Move the light without re-baking and see the baked shadows stay behind: agreement below 90%.",
            "Сдвиньте свет без перезапекания и посмотрите, как запечённые тени остаются на месте: совпадение ниже 90%.",
        ),
        hint: tr(
            "Turn re-baking off, then move the light (drag its dot or use the arrows).",
            "Выключите перезапекание, затем сдвиньте свет (тяните его точку или стрелками).",
        ),
        check: Check::Truth(|s, f| !s.settings::<Settings>().rebake && f.agreement < 0.9),
        solution: "rebake=0&moved-light=-3,6,2",
        counter: "rebake=1",
    },
    Exercise {
        goal: tr(
            "Re-baking on, find a small light map that still agrees at least 98.5%: no more than 32 texels a side.",
            "С перезапеканием найдите маленькую карту освещения, которая ещё совпадает не меньше чем на 98,5%: не больше 32 текселей по стороне.",
        ),
        hint: tr(
            "Halve the light map's size until the shadow's edge blurs too much, then go back one step.",
            "Уменьшайте карту вдвое, пока край тени не размоется слишком сильно, затем вернитесь на шаг.",
        ),
        check: Check::Truth(|s, f| s.settings::<Settings>().rebake && s.settings::<Settings>().texels <= 32 && f.agreement >= 0.985),
        solution: "rebake=1&texels=32",
        counter: "rebake=1&texels=16",
    },
    Exercise {
        goal: tr(
            "Predict, then try: double the light map's size (128² to 256²). How much more memory does it take?",
            "Предскажите, затем проверьте: увеличьте сторону карты вдвое (со 128² до 256²). Во сколько раз больше памяти она займёт?",
        ),
        hint: tr(
            "N² texels of 4 bytes: twice the side is four times the texels (64 KiB to 256 KiB).",
            "N² текселей по 4 байта: вдвое большая сторона — вчетверо больше текселей (с 64 КиБ до 256 КиБ).",
        ),
        check: Check::Predict {
            options: &[tr("2×", "в 2 раза"), tr("4×", "в 4 раза"), tr("8×", "в 8 раз")],
            answer: 1,
        },
        solution: "texels=256",
        counter: "texels=128",
    },
    Exercise {
        goal: tr(
            "Find the penumbra in the bake: with an area light of several samples, pin (I) a pixel of the floor whose texel sees some of the light's samples but not all.",
            "Найдите полутень в расчёте: с протяжённым источником из нескольких выборок закрепите (I) пиксель пола, тексель которого видит часть выборок источника, но не все.",
        ),
        hint: tr(
            "Raise the samples per texel, let it re-bake, and pin a pixel at the soft edge of a shadow on the floor; the inspector says k of m.",
            "Увеличьте число выборок на тексель, дождитесь пересчёта и закрепите пиксель на мягком краю тени на полу; инспектор покажет k из m.",
        ),
        check: Check::Pixel(|_, i| {
            i.explanation.as_ref().is_some_and(|e| e.numbers("texel").any(|seen| seen > 0.0 && seen < 1.0))
        }),
        solution: "samples=16&radius=1&inspect=0.5,0.633",
        counter: "samples=16&radius=1&inspect=0.55,0.767",
    },
    Exercise {
        goal: tr(
            "Close to the torus, padding 0 cuts dark seams into the objects' baked light. Find the least padding that removes them: the view then agrees at least 99%.",
            "Вблизи тора поля 0 прорезают тёмные швы в запечённом свете объектов. Найдите наименьшие поля, которые их убирают: вид тогда совпадает не меньше чем на 99%.",
        ),
        hint: tr(
            "Bilinear filtering at a chart's edge also reads the texels just outside it. Show the atlas (inset): padding copies each chart's edge outwards (red).",
            "Билинейная фильтрация на краю острова читает и тексели сразу за ним. Покажите атлас (врезка): поля копируют край каждого острова наружу (красным).",
        ),
        check: Check::Truth(|s, f| {
            let s = s.settings::<Settings>();
            // The least padding that cures bilinear seams with one mip level is one
            // texel; the truth confirms the view is free of them. (Padding 0 can pass
            // the bar in a far view, where the seams are a few pixels: not the answer.)
            s.padding.texels() == 1 && s.filter == Filter::Bilinear && f.agreement >= 0.99
        }),
        solution: "camera=1.5,3.5,3&padding=1",
        counter: "camera=1.5,3.5,3&padding=0",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    part: Part::Lecture,
    inspect: Some(Inspector::Surface(inspect::inspect)),
    resolution: Some("texels"),
    normalize: follow_lights,
    actions: &[Action { label: tr("Re-bake now", "Пересчитать сейчас"), apply: rebake }],
    bench_res: &[128, 256, 512, 1024],
    shaders: &[SHADER],
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    figures: crate::lesson_figures!["light-maps-texels.svg"],
    card: CARD,
    exercises: EXERCISES,
    overview: Some(OverviewEntry {
        shared: &[
            (
                Spec::size(
                    "lm-texels",
                    tr("Light maps: texels per side", "Карты освещения: текселей по стороне"),
                    [8, 1024, 128],
                    true,
                ),
                "texels",
            ),
            (
                Spec::flag(
                    "lm-rebake",
                    tr("Light maps: re-bake automatically", "Карты освещения: пересчитывать автоматически"),
                    false,
                ),
                "rebake",
            ),
            (
                Spec::point(
                    "lm-baked-light",
                    tr("Light maps: light as baked", "Карты освещения: источник при расчёте"),
                    DEFAULT_LIGHT,
                ),
                "baked-light",
            ),
        ],
        tile: |state| {
            let s = Settings { light2_on: false, ..state.settings() };
            state.set_settings(&s);
        },
        variants: &[],
    }),
    ..LessonDesc::new(
        "light-maps",
        tr("Light maps", "Карты освещения"),
        || Settings::SPECS,
        |gpu| Box::new(LightMaps::new(gpu)),
    )
};

/// "Re-bake now": the baked lights become the current ones.
fn rebake(state: &mut State) {
    let s: Settings = state.settings();
    state.set_settings(&Settings { baked_light: state.common.light, baked_light2: s.light2, ..s });
}

/// With "re-bake automatically" on, the baked lights follow the lights.
/// `moved-light` (`--set rebake=off --set moved-light=X,Y,Z`) moves the light
/// *after* the bake: the bake keeps the old position, the light takes the new one.
/// Otherwise it just mirrors the light.
fn follow_lights(before: &State, state: &mut State) {
    let mut s: Settings = state.settings();
    let moved_before = before.settings::<Settings>().moved_light;
    if s.moved_light != moved_before && s.moved_light != state.common.light {
        s.baked_light = state.common.light;
        state.common.light = s.moved_light;
    }
    if s.rebake {
        s.baked_light = state.common.light;
        s.baked_light2 = s.light2;
    }
    s.moved_light = state.common.light;
    state.set_settings(&s);
}

/// What the bake of a state uses: the *baked* light positions.
pub fn bake_input(state: &State, receiver: crate::truth::scene::ReceiverDesc) -> BakeInput {
    let s: Settings = state.settings();
    let (n, radius) = (s.samples.max(1), s.radius);
    let plane = receiver.plane;
    let light = |on: bool, p: Vec3| if on { light_samples(p, &plane, n, radius) } else { Vec::new() };
    BakeInput {
        receiver,
        lights: vec![light(s.light1_on, s.baked_light), light(s.light2_on, s.baked_light2)],
        size: s.texels,
        padding: s.padding.texels(),
        max_side: state.max_texture,
    }
}
