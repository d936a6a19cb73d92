//! # Shadow maps
//!
//! What the learner should see: the scene lit by one point light, the shadow drawn
//! from a depth map rendered from the light. Lower the map size and the shadow's
//! edges turn into stairs; set both biases to zero and lit surfaces break out in
//! acne; raise the bias and the box's shadow lets go of its base (peter-panning).
//! PCF softens the stairs. The inset shows the depth map, the wireframe the
//! light's frustum.
//!
//! The steps match the headings of `en.md` / `ru.md` beside this file:
//! 1. render the scene from the light into a depth texture (the shadow map);
//! 2. render from the camera, projecting the map onto the objects and comparing.

mod inspect;
mod render;

pub use render::*;

pub use crate::truth::light_frustum::{LightFrustum, MAX_FOV_DEGREES};

use crate::course::inspect::{Inspector, Verdict};
use crate::course::lesson::{Card, Claim, Frame, Lesson, LessonDesc, OverviewEntry, Variant};
use crate::course::lesson::{Check, Exercise, Part};
use crate::gpu::shaders::Shader;
use crate::i18n::{tr, Lang};
use crate::state::params::Spec;
use crate::state::settings::Settings as _;
use glam::Vec3;

crate::choice! {
    /// How the camera pass reads the map: through the nearest or the linear
    /// comparison sampler, and with PCF built into the pipeline or not
    /// ([`PCF_OVERRIDE`]).
    pub enum Filter {
        None = ("none", tr("none (one sample)", "нет (одна выборка)")),
        Hardware = ("hardware", tr("hardware 2×2 comparison", "аппаратное сравнение 2×2")),
        Pcf = ("pcf", tr("PCF N×N", "PCF N×N")),
    }
}

crate::settings! {
    pub struct Settings {
        map_size: u32 = 1024, "map-size", tr("Shadow map size", "Размер карты теней"),
            Size { min: 16, max: 8192, texture: true };
        bias: f32 = 0.02, "bias", tr("Constant bias (world units)", "Постоянное смещение (ед. сцены)"),
            Float { min: 0.0, max: 3.0 };
        slope: f32 = 1.5, "slope", tr("Slope-scaled bias (texels)", "Смещение по наклону (тексели)"),
            Float { min: 0.0, max: 10.0 };
        filter: Filter = Filter::Hardware, "filter", tr("Filtering", "Фильтрация"), Choice;
        pcf: u32 = 3, "pcf", tr("PCF kernel N", "Ядро PCF N"), Int { min: 1, max: 9 };
        inset: bool = true, "inset", tr("Show the depth map", "Показать карту глубины"), Bool;
        frustum: bool = false, "frustum", tr("Show the light's frustum", "Показать пирамиду света"), Bool;
    }
}

pub const SHADER: Shader = Shader { file: "shadow-maps.wgsl", source: include_str!("shadow-maps.wgsl") };

/// The shader's pipeline-overridable constant that turns PCF on: the camera pass has
/// one pipeline with it, one without, so no fragment carries the other filter's code.
pub const PCF_OVERRIDE: &str = "PCF";

const CARD: Card = Card {
    thumbnail: "map-size=64&filter=none&inset=0&camera=2.6,3.2,4.2",
    outcome: tr(
        "Render depth from the light and compare, then produce and cure staircases, acne and peter-panning.",
        "Отрисовать глубину от источника и сравнить, затем получить и вылечить ступеньки, акне и питер-пэнинг.",
    ),
    pros: &[
        Claim { text: tr("fast", "скорость"), state: "" },
        Claim { text: tr("adjustable precision", "регулируемая точность"), state: "map-size=2048" },
        Claim { text: tr("hardware support", "аппаратная поддержка"), state: "filter=hardware" },
    ],
    cons: &[
        Claim { text: tr("texture size is limited", "размер текстуры ограничен"), state: "map-size=8192" },
        Claim { text: tr("staircase aliasing", "ступенчатость"), state: "map-size=64&filter=none" },
    ],
};

/// What a student does here (see `crate::state::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "Produce shadow acne: more than 10% of the compared pixels drawn in shadow where the ray tracer sees light.",
            "Получите «акне»: больше 10% сравниваемых пикселей нарисованы в тени там, где трассировщик видит свет.",
        ),
        hint: tr(
            "The surface is compared with its own depth in the map: take both biases to 0.",
            "Поверхность сравнивается со своей же глубиной в карте: уберите оба смещения в 0.",
        ),
        check: Check::Truth(|_, f| f.false_shadow > 0.10),
        solution: "bias=0&slope=0",
        counter: "bias=0.02&slope=1.5",
    },
    Exercise {
        goal: tr(
            "Remove the acne with the constant bias alone (slope 0): at least 99% agreement with a bias of at most 0.1.",
            "Уберите «акне» одним постоянным смещением (наклон 0): совпадение не меньше 99% при смещении не больше 0,1.",
        ),
        hint: tr(
            "Raise the constant bias from 0 in small steps and stop as soon as the acne is gone.",
            "Поднимайте постоянное смещение от 0 маленькими шагами и остановитесь, как только «акне» исчезнет.",
        ),
        check: Check::Truth(|s, f| {
            let s = s.settings::<Settings>();
            s.slope == 0.0 && s.bias <= 0.1 && f.agreement >= 0.99
        }),
        solution: "bias=0.1&slope=0",
        counter: "bias=0.005&slope=0",
    },
    Exercise {
        goal: tr(
            "Too much bias: detach the shadows from their occluders (peter-panning), more than 1% of the compared pixels drawn lit where the ray tracer sees shadow.",
            "Слишком большое смещение: оторвите тени от заслоняющих объектов (питер-пэнинг): больше 1% сравниваемых пикселей нарисованы освещёнными там, где трассировщик видит тень.",
        ),
        hint: tr(
            "Push the constant bias up until light leaks under the box and the torus.",
            "Увеличивайте постоянное смещение, пока свет не пройдёт под кубом и тором.",
        ),
        check: Check::Truth(|_, f| f.missed_shadow > 0.01),
        solution: "bias=2&slope=0",
        counter: "bias=0.02&slope=1.5",
    },
    Exercise {
        goal: tr(
            "Predict, then try: with a 64² map and no filtering, will the shadow grow, shrink, or keep its size with stair-step edges?",
            "Предскажите, затем проверьте: при карте 64² без фильтрации тень вырастет, уменьшится или останется того же размера со ступенчатым краем?",
        ),
        hint: tr(
            "Each map texel covers a patch of the receiver: the shadow keeps its size and its edge becomes a staircase of texels.",
            "Каждый тексель карты накрывает участок приёмника: тень сохраняет размер, а её край становится ступенчатым, по ступеньке на тексель.",
        ),
        check: Check::Predict {
            options: &[
                tr("It grows", "Вырастет"),
                tr("It shrinks", "Уменьшится"),
                tr("The same size, stair-step edges", "Того же размера, со ступенчатым краем"),
            ],
            answer: 2,
        },
        solution: "map-size=64&filter=none",
        counter: "map-size=1024",
    },
    Exercise {
        goal: tr(
            "Catch acne in the act: with a 64² map, no filtering and no bias, pin (I) a pixel of the floor drawn in false shadow whose map texel stores a depth in front of the fragment's by less than 0.01 (the floor itself, not an occluder above it).",
            "Поймайте «акне»: при карте 64² без фильтрации и без смещения закрепите (I) пиксель пола в ложной тени, у которого тексель карты хранит глубину ближе глубины фрагмента меньше чем на 0,01 (сам пол, а не объект над ним).",
        ),
        hint: tr(
            "Set the map to 64, both biases to 0 and filtering to none, then pin a pixel of a dark stripe on the floor; the inspector lists the stored depth and the fragment's.",
            "Поставьте карту 64, оба смещения в 0 и отключите фильтрацию, затем закрепите пиксель тёмной полосы на полу; инспектор покажет глубину в карте и глубину фрагмента.",
        ),
        check: Check::Pixel(|_, i| {
            let gap = i.number("fragment_depth").zip(i.number("stored_depth")).map(|(f, s)| f - s);
            i.verdict == Verdict::FalseShadow && gap.is_some_and(|d| d > 0.0 && d < 0.01)
        }),
        solution: "map-size=64&bias=0&slope=0&filter=none&inspect=0.55,0.767",
        counter: "map-size=64&bias=0.02&slope=1.5&filter=none&inspect=0.55,0.767",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    part: Part::Lecture,
    inspect: Some(Inspector::Surface(inspect::inspect)),
    resolution: Some("map-size"),
    shaders: &[SHADER],
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    figures: crate::lesson_figures!["shadow-maps.svg", "shadow-maps-acne.svg"],
    card: CARD,
    exercises: EXERCISES,
    overview: Some(OverviewEntry {
        shared: &[(
            Spec::size(
                "sm-map-size",
                tr("Shadow maps: map size", "Карты теней: размер карты"),
                [16, 8192, 1024],
                true,
            ),
            "map-size",
        )],
        tile: |state| {
            let s = Settings { inset: false, frustum: false, ..state.settings() };
            state.set_settings(&s);
        },
        // The plot draws each filter: they change the answer at every map size.
        variants: &[
            Variant { name: "none", set: &[("filter", Filter::None.as_value())] },
            Variant { name: "2x2", set: &[("filter", Filter::Hardware.as_value())] },
            Variant { name: "pcf", set: &[("filter", Filter::Pcf.as_value())] },
        ],
    }),
    ..LessonDesc::new(
        "shadow-maps",
        tr("Shadow maps", "Карты теней"),
        || Settings::SPECS,
        |gpu| Box::new(ShadowMaps::new(gpu)),
    )
};
