//! # Soft shadows (beyond the lecture)
//!
//! What the learner should see: the shadow-maps lesson's scene under a light with
//! an area (a disc or a square facing the scene; size 0 is the point light), its
//! shadows drawn five ways from one depth map: hard (one comparison), PCF with a
//! fixed kernel, PCSS, VSM and ESM. Against the ray tracer's share of the light
//! each point sees: a fixed kernel blurs the contact as much as the far edge, PCSS
//! sharpens at contact and widens with distance, its search misses the occluder at
//! few samples (noise and holes), VSM bleeds light where two occluders overlap (the
//! stacked plate) and its bleed reduction trades that for a darker, narrower
//! penumbra, ESM draws the penumbra too light and leaks light at the contact.
//!
//! The render's steps (`render.rs`; the sections of `en.md` / `ru.md` beside this
//! file follow the methods instead: 1. the truth, 2. hard and PCF, 3. PCSS, 4. VSM,
//! 5. ESM):
//! 1. render depth (and depth²) from the light's centre into a map;
//! 2. blur the map (VSM, ESM) across, then down;
//! 3. render from the camera, filtering the map by the method's rule.

mod inspect;
mod render;

pub use render::*;

use crate::course::inspect::Inspector;
use crate::course::lesson::{Card, Check, Exercise, LessonDesc, State};
use crate::gpu::shaders::Shader;
use crate::i18n::tr;
use crate::state::settings::Settings as _;
pub use crate::truth::area::LightShape;

crate::choice! {
    impl LightShape {
        Disc = ("disc", tr("disc", "диск")),
        Square = ("square", tr("square", "квадрат")),
    }
}
use crate::truth::area::{AreaLight, REFERENCE_SAMPLES};
use crate::truth::scene::ReceiverDesc;

crate::choice! {
    /// How the camera pass turns the map into a visibility.
    pub enum Method {
        Hard = ("hard", tr("hard (one comparison)", "жёсткая (одно сравнение)")),
        Pcf = ("pcf", tr("PCF, fixed kernel", "PCF, постоянное ядро")),
        Pcss = ("pcss", tr("PCSS (blocker search)", "PCSS (поиск блокеров)")),
        Vsm = ("vsm", tr("VSM (variance)", "VSM (дисперсия)")),
        Esm = ("esm", tr("ESM (exponential)", "ESM (экспонента)")),
    }
}

crate::settings! {
    pub struct Settings {
        method: Method = Method::Pcss, "method", tr("Method", "Метод"), Choice;
        light_size: f32 = 1.0, "light-size", tr("Light size (world units; 0 = point)", "Размер источника (ед. сцены; 0 = точка)"),
            Float { min: 0.0, max: 3.0 };
        light_shape: LightShape = LightShape::Disc, "light-shape", tr("Light shape", "Форма источника"), Choice;
        map_size: u32 = 1024, "map-size", tr("Shadow map size", "Размер карты теней"),
            Size { min: 128, max: 4096, texture: true };
        bias: f32 = 0.03, "bias", tr("Constant bias (world units)", "Постоянное смещение (ед. сцены)"),
            Float { min: 0.0, max: 1.0 };
        slope: f32 = 1.5, "slope", tr("Slope-scaled bias (texels)", "Смещение по наклону (тексели)"),
            Float { min: 0.0, max: 10.0 };
        pcf_radius: u32 = 3, "pcf-radius", tr("PCF kernel radius (texels)", "Радиус ядра PCF (тексели)"),
            Int { min: 0, max: 12 };
        search_samples: u32 = 16, "search-samples", tr("PCSS blocker-search samples", "PCSS: выборок поиска блокеров"),
            Int { min: 1, max: 64 };
        filter_samples: u32 = 32, "filter-samples", tr("PCSS filter samples", "PCSS: выборок фильтра"),
            Int { min: 1, max: 128 };
        blur: u32 = 4, "blur", tr("VSM/ESM blur radius (texels)", "VSM/ESM: радиус размытия (тексели)"),
            Int { min: 0, max: 32 };
        min_variance: f32 = 0.00002, "min-variance", tr("VSM minimum variance", "VSM: минимальная дисперсия"),
            Float { min: 0.0, max: 0.01 };
        bleed: f32 = 0.0, "bleed", tr("VSM light-bleeding reduction", "VSM: подавление просачивания"),
            Float { min: 0.0, max: 0.95 };
        esm_c: f32 = 80.0, "esm-c", tr("ESM exponent c", "ESM: показатель c"), Float { min: 1.0, max: 300.0 };
        stacked: bool = false, "stacked", tr("Low plate under the sphere's shadow", "Низкая пластина под тенью шара"), Bool;
        heatmap: bool = false, "heatmap", tr("Signed error heatmap", "Карта ошибок со знаком"), Bool;
    }
}

impl Settings {
    /// Whether `state` is this lesson's with its heatmap on (the app paints the
    /// probe's signed error over the view).
    pub fn heatmap_of(state: &State) -> bool {
        state.id() == DESC.id && state.settings::<Settings>().heatmap
    }
}

pub const SHADER: Shader = Shader { file: "soft-shadows.wgsl", source: include_str!("soft-shadows.wgsl") };

/// The light of a state as the reference sees it: the disc or square at the
/// light's position, facing the scene's centre (the map's axis), of the state's size.
pub fn area_light(state: &State, scene: &crate::truth::scene::Scene) -> AreaLight {
    let s: Settings = state.settings();
    let light = state.common.light;
    let points: Vec<glam::Vec3> = scene.meshes.iter().flat_map(|m| m.positions.iter().copied()).collect();
    AreaLight {
        shape: s.light_shape,
        position: light,
        facing: crate::truth::area::facing_points(light, &points),
        size: s.light_size,
    }
}

/// The blur's radius as drawn: at most a quarter of the map (a wider box would
/// average most of the map together; the status says when it is cut).
pub fn blur_radius(s: &Settings) -> u32 {
    s.blur.min(s.map_size / 4)
}

/// The reference's sample count for this lesson (see [`REFERENCE_SAMPLES`]).
pub const TRUTH_SAMPLES: u32 = REFERENCE_SAMPLES;

const CARD: Card = Card {
    thumbnail: "method=pcss&light-size=1.5&camera=2.6,3.2,4.2",
    outcome: tr(
        "Give the light an area, then soften the map's shadow four ways and measure each against the ray-traced penumbra.",
        "Дать источнику площадь, затем смягчить тень от карты четырьмя способами и сравнить каждый с трассированной полутенью.",
    ),
    // No pros and cons: those are the lecture's table's, for its techniques.
    pros: &[],
    cons: &[],
};

/// What a student does here (see `crate::state::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "Predict, then try: a fixed 7×7 PCF kernel, a 2-unit light. Is the shadow sharp where the box touches the floor, as in the truth?",
            "Предскажите, затем проверьте: постоянное ядро PCF 7×7, источник размера 2. Резкая ли тень там, где куб касается пола, как в истине?",
        ),
        hint: tr(
            "A fixed kernel blurs by the same number of texels everywhere: it knows nothing of the distance to the occluder.",
            "Постоянное ядро размывает на одно и то же число текселей везде: о расстоянии до заслоняющего объекта оно ничего не знает.",
        ),
        check: Check::Predict {
            options: &[
                tr("As sharp as the truth", "Так же резкая, как в истине"),
                tr("Blurred as much as far away", "Размыта так же, как вдали"),
            ],
            answer: 1,
        },
        solution: "method=pcf&pcf-radius=3&light-size=2",
        counter: "method=pcss&light-size=2",
    },
    Exercise {
        goal: tr(
            "Bleed light: with the stacked plate and VSM, draw more than 0.5% of the compared pixels lit where the ray tracer sees shadow.",
            "Получите просачивание света: с пластиной и VSM нарисуйте освещёнными больше 0,5% сравниваемых пикселей там, где трассировщик видит тень.",
        ),
        hint: tr(
            "Turn on the plate, choose VSM, widen the blur: two depths in one kernel.",
            "Включите пластину, выберите VSM, расширьте размытие: две глубины в одном ядре.",
        ),
        check: Check::Truth(|s, f| s.settings::<Settings>().method == Method::Vsm && f.missed_shadow > 0.005),
        solution: "method=vsm&stacked=1&blur=12&light-size=0.3",
        counter: "method=pcss&stacked=1&light-size=0.3",
    },
    Exercise {
        goal: tr(
            "Stop the bleeding: keep VSM, the stacked plate and a blur radius of at least 12 texels, and draw at most 0.1% of the compared pixels lit where the ray tracer sees shadow.",
            "Остановите просачивание: оставьте VSM, пластину и радиус размытия не меньше 12 текселей и нарисуйте освещёнными не больше 0,1% сравниваемых пикселей там, где трассировщик видит тень.",
        ),
        hint: tr(
            "Raise the light-bleeding reduction: it cuts off the bound's tail, at the price of a darker, narrower penumbra.",
            "Поднимите подавление просачивания: оно срезает хвост границы ценой более тёмной и узкой полутени.",
        ),
        check: Check::Truth(|s, f| {
            let s = s.settings::<Settings>();
            s.method == Method::Vsm && s.stacked && s.blur >= 12 && f.missed_shadow <= 0.001
        }),
        solution: "method=vsm&stacked=1&blur=12&light-size=0.3&bleed=0.7",
        counter: "method=vsm&stacked=1&blur=12&light-size=0.3&bleed=0",
    },
    Exercise {
        goal: tr(
            "Read PCSS's estimate: under a 2-unit light, pin (I) a floor pixel in the sphere's shadow whose estimated penumbra is wider than 0.5 world units.",
            "Прочитайте оценку PCSS: под источником размера 2 закрепите (I) пиксель пола в тени шара, у которого оценённая полутень шире 0,5 единицы сцены.",
        ),
        hint: tr(
            "PCSS, light size 2: pin a floor pixel inside the sphere's soft shadow and read the penumbra line.",
            "PCSS, размер источника 2: закрепите пиксель пола внутри мягкой тени шара и прочитайте строку о полутени.",
        ),
        check: Check::Pixel(|s, i| {
            s.settings::<Settings>().method == Method::Pcss
                && i.surface.is_some_and(|s| s.1 == "receiver")
                && i.number("penumbra").is_some_and(|w| w > 0.5)
        }),
        solution: "method=pcss&light-size=2&inspect=0.6,0.475",
        counter: "method=pcss&light-size=0.5&inspect=0.6,0.475",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    resolution: Some("map-size"),
    area_light: Some(area_light),
    view_only: &["heatmap"],
    heatmap: Some(Settings::heatmap_of),
    // `bash .ci/bench`: each method at map 2048 (at 1280×720 there), GPU time per pass.
    bench_res: &[2048],
    bench_states: &["method=hard", "method=pcf", "method=pcss", "method=vsm", "method=esm"],
    inspect: Some(Inspector::Surface(inspect::inspect)),
    demo_only: &["stacked"],
    receiver: |state| ReceiverDesc {
        plane: state.common.plane(),
        stacked: state.settings::<Settings>().stacked,
        ..ReceiverDesc::default()
    },
    shaders: &[SHADER],
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    card: CARD,
    exercises: EXERCISES,
    ..LessonDesc::new(
        "soft-shadows",
        tr("Soft shadows", "Мягкие тени"),
        || Settings::SPECS,
        |gpu| Box::new(SoftShadows::new(gpu)),
    )
};
