//! # Projected (planar) shadows
//!
//! What the learner should see: each occluder flattened onto the receiver plane
//! along the rays from the light, drawn dark and blended. Shrink the receiver and
//! the shadow hangs in the air past its edge; turn off "blend once" and the parts
//! where the flattened occluder overlaps itself come out darker. The stencil buffer
//! fixes both. An area light (N jittered samples) softens the shadow, the lecture's
//! "+"; without the fix, k overlapping layers keep (1 − α)^k of the light for any
//! number of samples: softening neither worsens nor cures the double blending.
//!
//! Steps, as in `en.md` / `ru.md` beside this file:
//! 1. draw the scene lit, marking the receiver's pixels in the stencil buffer;
//! 2. for each light sample, project every occluder triangle onto the plane
//!    (`crate::truth::projection`), and draw it dark where the stencil test allows.

mod inspect;
mod render;

pub use render::*;

use crate::course::inspect::Inspector;
use crate::course::lesson::{Card, Claim, Frame, Lesson, LessonDesc, OverviewEntry};
use crate::course::lesson::{Check, Exercise, Part};
use crate::gpu::shaders::Shader;
use crate::i18n::{tr, Lang};
use crate::state::params::Spec;
use crate::state::settings::Settings as _;
use crate::truth::lights::{light_samples, AREA_RADIUS};
use crate::truth::projection::{clip_to_shadow_slab, project, Formula};

crate::choice! {
    impl Formula {
        General = ("general", tr("3: plane through C with normal N", "3: плоскость через C с нормалью N")),
        Origin = ("origin", tr("2: plane through the origin (corrected)", "2: плоскость через начало координат (исправленная)")),
        Xz = ("xz", tr("1: the plane XZ", "1: плоскость XZ")),
        Matrix = ("matrix", tr("Blinn's 4×4 matrix", "матрица 4×4 Блинна")),
        Slide = ("slide", tr("2 as printed on the slide (wrong)", "2 как на слайде (ошибочная)")),
    }
}
use crate::truth::scene::{ReceiverDesc, Role, Scene};
use glam::Vec3;

crate::settings! {
    pub struct Settings {
        samples: u32 = 1, "samples", tr("Area-light samples N", "Выборки протяжённого источника N"),
            Size { min: 1, max: 64, texture: false };
        formula: Formula = Formula::General, "formula", tr("Formula", "Формула"), Choice;
        size: f32 = 10.0, "size", tr("Receiver size", "Размер приёмника"), Float { min: 1.0, max: 20.0 };
        opacity: f32 = 0.6, "opacity", tr("Shadow opacity", "Непрозрачность тени"), Float { min: 0.0, max: 1.0 };
        clip: bool = true, "clip",
            tr("Fix: clip to the receiver (stencil)", "Исправление: только на приёмнике (буфер трафарета)"), Bool;
        blend_once: bool = true, "blend-once",
            tr("Fix: blend each pixel once (stencil)", "Исправление: смешивать пиксель один раз (буфер трафарета)"), Bool;
        radius: f32 = 0.6, "radius", AREA_RADIUS, Float { min: 0.0, max: 2.0 };
    }
}

pub const SHADER: Shader =
    Shader { file: "projected-shadows.wgsl", source: include_str!("projected-shadows.wgsl") };

const CARD: Card = Card {
    thumbnail: "size=5&clip=0&light=1,4,1&camera=3.3,4,5.4",
    outcome: tr(
        "Flatten an object onto a plane with one matrix, soften its shadow, and fix hanging shadows and double blending with the stencil.",
        "Сплющить объект на плоскость одной матрицей, смягчить тень и исправить висячие тени и двойное смешение буфером трафарета.",
    ),
    pros: &[
        Claim { text: tr("simple", "простота"), state: "formula=matrix" },
        Claim { text: tr("shadows can be softened", "возможность смягчения теней"), state: "samples=16" },
    ],
    cons: &[
        Claim { text: tr("hanging shadows", "висячие тени"), state: "size=5&clip=0&light=1,4,1" },
        Claim { text: tr("double blending", "двойное смешение"), state: "blend-once=0&samples=8" },
    ],
};

/// What a student does here (see `crate::state::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "Make the shadow hang in the air: a receiver no larger than 5 and no stencil, so that shadow is drawn where there is no receiver.",
            "Заставьте тень висеть в воздухе: приёмник не больше 5 и без буфера трафарета, чтобы тень рисовалась там, где приёмника нет.",
        ),
        hint: tr(
            "Shrink the receiver (Receiver size) and turn off “Clip to the receiver”.",
            "Уменьшите приёмник («Размер приёмника») и выключите отсечение по приёмнику.",
        ),
        check: Check::Truth(|s, f| s.settings::<Settings>().size <= 5.0 && f.coverage_mismatch > 0.02),
        solution: "size=4&clip=0",
        counter: "size=4&clip=1",
    },
    Exercise {
        goal: tr(
            "On the same small receiver (no larger than 5), fix it: at least 97% agreement with the ray tracer.",
            "На том же маленьком приёмнике (не больше 5) исправьте это: совпадение с трассировкой не меньше 97%.",
        ),
        hint: tr(
            "The stencil of the receiver keeps the shadow on it: turn on “Fix: clip to the receiver” (and “Fix: blend each pixel once”).",
            "Метка приёмника в буфере трафарета не выпускает тень за пределы приёмника: включите «Исправление: только на приёмнике» (и «Исправление: смешивать пиксель один раз»).",
        ),
        check: Check::Truth(|s, f| s.settings::<Settings>().size <= 5.0 && f.agreement >= 0.97 && f.coverage_mismatch <= 0.02),
        solution: "size=4&clip=1&blend-once=1",
        counter: "size=4&clip=0",
    },
    Exercise {
        goal: tr(
            "Predict, then try: with “Fix: blend each pixel once” off, where does the shadow get darker?",
            "Предскажите, затем проверьте: если выключить «Исправление: смешивать пиксель один раз», где тень станет темнее?",
        ),
        hint: tr(
            "Where the flattened occluder covers a pixel twice, the shadow is blended twice: (1 − α)² instead of 1 − α.",
            "Там, где сплющенный объект накрывает пиксель дважды, тень смешивается дважды: (1 − α)² вместо 1 − α.",
        ),
        check: Check::Predict {
            options: &[
                tr("Everywhere alike", "Везде одинаково"),
                tr("Where the flattened shapes overlap", "Там, где сплющенные фигуры перекрываются"),
                tr("Nowhere: blending the same shadow twice changes nothing", "Нигде: повторное смешение ничего не меняет"),
            ],
            answer: 1,
        },
        solution: "blend-once=0&opacity=0.6",
        counter: "blend-once=1",
    },
    Exercise {
        goal: tr(
            "Find the double blend: with \"blend once\" off, pin (I) a pixel where the flattened triangles of one light sample darken it twice.",
            "Найдите двойное смешение: выключите «смешивать один раз» и закрепите (I) пиксель, который плоские треугольники одной выборки света затемняют дважды.",
        ),
        hint: tr(
            "Two flattened triangles of one object overlap where its outline folds over itself: look inside the torus's shadow.",
            "Два плоских треугольника одного объекта перекрываются там, где его контур накладывается сам на себя: ищите внутри тени тора.",
        ),
        check: Check::Pixel(|_, i| {
            i.explanation.as_ref().is_some_and(|e| e.numbers("sample").any(|blended| blended >= 2.0))
        }),
        solution: "blend-once=0&inspect=0.6,0.5",
        counter: "blend-once=1&inspect=0.6,0.5",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    part: Part::Lecture,
    inspect: Some(Inspector::Surface(inspect::inspect)),
    resolution: Some("samples"),
    receiver: |state| ReceiverDesc {
        plane: state.common.plane(),
        size: state.settings::<Settings>().size,
        cells: 1,
        ..ReceiverDesc::default()
    },
    shaders: &[SHADER],
    // Stencil tags cleared between passes over its own picture: into a target only.
    on_screen: false,
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    figures: crate::lesson_figures!["projected-shadows.svg", "projected-hanging.svg"],
    card: CARD,
    exercises: EXERCISES,
    overview: Some(OverviewEntry {
        shared: &[(
            Spec::size(
                "ps-samples",
                tr("Projected shadows: light samples", "Проекционные тени: выборок света"),
                [1, 64, 1],
                false,
            ),
            "samples",
        )],
        tile: |_| {},
        variants: &[],
    }),
    ..LessonDesc::new(
        "projected-shadows",
        tr("Projected shadows", "Проекционные тени"),
        || Settings::SPECS,
        |gpu| Box::new(ProjectedShadows::new(gpu)),
    )
};
