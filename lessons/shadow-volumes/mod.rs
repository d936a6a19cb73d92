//! # Stencil shadow volumes
//!
//! What the learner should see: correct, hard shadows from stencil counting, and
//! the machinery: the volumes themselves (silhouette edges extruded away from the
//! light, to infinity), the stencil count as a colour map, and the cost. Put the
//! camera inside a volume and z-pass counting breaks; z-fail (Bilodeau & Songy 1999,
//! Carmack 2000: "Carmack's reverse"), made robust with capped volumes and an
//! infinite far plane by Everitt & Kilgard (2002), stays right.
//!
//! Steps, as in `en.md` / `ru.md` beside this file:
//! 1. the scene with ambient light only, depth on;
//! 2. the volumes into the stencil buffer, depth test on, depth writes off;
//! 3. the lit scene where the stencil is zero.

// The GPU's extrusion (compute shaders: WebGPU, Vulkan), left out of the WebGL2
// wasm, which has none and extrudes on the CPU.
#[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
mod extrude;
#[cfg(all(target_arch = "wasm32", not(feature = "webgpu")))]
#[path = "no_extrude.rs"]
mod extrude;
mod inspect;
mod render;

pub use render::*;

use crate::course::inspect::{Inspector, Verdict};
use crate::course::lesson::{Card, Claim, Frame, Lesson, LessonDesc, OverviewEntry, State};
use crate::course::lesson::{Check, Exercise, Part, Variant};
use crate::gpu::shaders::Shader;
use crate::i18n::{tr, Lang};
use crate::state::params::Spec;
use crate::state::settings::Settings as _;
use crate::truth::scene::{SPHERE_CENTRE, SPHERE_RADIUS};
use crate::truth::silhouette::{shadow_volume, Adjacency};
use glam::{Mat4, Vec3, Vec4};

/// What a frame's volumes cost, from either path: their triangles, and the
/// screens they cover (the overdraw).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counts {
    pub sides: u32,
    pub caps: u32,
    pub overdraw: f32,
}

/// A sentence in each language, made at run time (a count in it).
pub struct Said {
    pub en: String,
    pub ru: String,
}

impl Said {
    pub fn get(&self, lang: Lang) -> &str {
        match lang {
            Lang::En => &self.en,
            Lang::Ru => &self.ru,
        }
    }
}

/// What the panel and the inspector say of an occluder that is not a closed mesh
/// (a loaded model with holes, seams or flipped faces): why the count breaks there.
pub fn not_closed(name: &str, t: crate::truth::silhouette::Topology) -> Said {
    // A loaded model's mesh is called "model".
    let (en_name, ru_name) = if name == "model" { ("the model", "модели") } else { (name, name) };
    Said {
        en: format!(
            "Not closed: {en_name} has {} open and {} non-manifold edges. The stencil counts a volume's \
             front faces in and its back faces out, which adds up only if every volume is closed; \
             along those edges the volume has no side, so a ray through the gap is counted in and \
             never out (or out and never in). \"Show the wrong pixels\" paints where that breaks the shadow.",
            t.open_edges, t.non_manifold_edges
        ),
        ru: format!(
            "Не замкнут: у {ru_name} {} открытых и {} неманифолдных рёбер. Буфер трафарета прибавляет на лицевых \
             гранях объёма и вычитает на задних, и счёт сходится, только если каждый объём замкнут; \
             вдоль этих рёбер у объёма нет боковой грани, и луч через щель входит, не выходя \
             (или выходит, не входя). «Показать неверные пиксели» закрасит, где это ломает тень.",
            t.open_edges, t.non_manifold_edges
        ),
    }
}

crate::choice! {
    pub enum Method {
        ZFail = ("zfail", tr("z-fail (Carmack's reverse), capped", "z-fail («реверс Кармака»), с крышками")),
        ZPass = ("zpass", tr("z-pass", "z-pass")),
    }
}

crate::choice! {
    /// A camera preset; `Inside` is a command that moves the camera, then reads
    /// `Free` again.
    pub enum View {
        Free = ("free", tr("as set", "как задана")),
        Inside = ("inside", tr("inside the sphere's shadow volume", "внутри теневого объёма сферы")),
    }
}

crate::settings! {
    pub struct Settings {
        // The technique has no resolution of its own (it is exact per pixel); its
        // cost grows with the silhouette, so what it sizes is the sphere's
        // tessellation.
        segments: u32 = 32, "segments", tr("Sphere segments (volume cost)", "Сегментов сферы (цена объёма)"),
            Size { min: 8, max: 512, texture: false };
        method: Method = Method::ZFail, "method", tr("Method", "Метод"), Choice;
        view: View = View::Free, "view", tr("Camera preset", "Положение камеры"), Choice;
        show_volumes: bool = false, "show-volumes",
            tr("Show volumes and silhouettes", "Показать объёмы и силуэты"), Bool;
        show_stencil: bool = false, "show-stencil", tr("Show the stencil count", "Показать счёт в буфере трафарета"), Bool;
    }
}

pub const SHADER: Shader =
    Shader { file: "shadow-volumes.wgsl", source: include_str!("shadow-volumes.wgsl") };

#[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
const SHADERS: &[Shader] = &[SHADER, extrude::SHADER];
#[cfg(all(target_arch = "wasm32", not(feature = "webgpu")))]
const SHADERS: &[Shader] = &[SHADER];

const CARD: Card = Card {
    thumbnail: "show-stencil=1&show-volumes=1&camera=3.3,4,5.4",
    outcome: tr(
        "Count a pixel in or out of shadow with the stencil, break z-pass by putting the eye in a volume, and mend it with z-fail.",
        "Посчитать в буфере трафарета, в тени ли пиксель, сломать z-pass, поместив глаз в объём, и починить его z-fail.",
    ),
    pros: &[Claim { text: tr("correct", "корректность"), state: "show-volumes=1" }],
    cons: &[
        Claim { text: tr("costly", "затратность"), state: "segments=512&show-volumes=1" },
        Claim {
            text: tr("not invariant to the viewer's position", "неинвариантность относительно положения наблюдателя"),
            state: "view=inside&method=zpass&show-stencil=1",
        },
        Claim { text: tr("hard edges", "резкость теней"), state: "light=1.5,3,1.5" },
    ],
};

/// What a student does here (see `crate::state::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "Put the camera inside a shadow volume and make z-pass fail: agreement below 90%.",
            "Поместите камеру внутрь теневого объёма и заставьте z-pass ошибиться: совпадение ниже 90%.",
        ),
        hint: tr(
            "Choose the view inside the sphere's shadow volume and the z-pass method.",
            "Выберите вид изнутри теневого объёма сферы и метод z-pass.",
        ),
        check: Check::Truth(|s, f| s.settings::<Settings>().method == Method::ZPass && f.agreement < 0.9),
        solution: "view=inside&method=zpass",
        counter: "view=inside&method=zfail",
    },
    Exercise {
        goal: tr(
            "Camera still inside: make the shadows right again without moving it (at least 98%).",
            "Камера всё ещё внутри: сделайте тени снова верными, не двигая её (не меньше 98%).",
        ),
        hint: tr(
            "Count from the far side: z-fail (Carmack's reverse) with capped volumes does not care where the eye is.",
            "Считайте с дальней стороны: z-fail («реверс Кармака») с крышками не зависит от положения глаза.",
        ),
        check: Check::Truth(|s, f| s.settings::<Settings>().method == Method::ZFail && f.agreement >= 0.98),
        solution: "view=inside&method=zfail",
        counter: "view=inside&method=zpass",
    },
    Exercise {
        goal: tr(
            "Predict, then try: from 8 to 512 segments per ring, does the sphere's shadow get softer?",
            "Предскажите, затем проверьте: от 8 до 512 сегментов на кольцо — станет ли тень сферы мягче?",
        ),
        hint: tr(
            "Its outline gets rounder (more silhouette edges), but it stays just as hard: a volume has no penumbra; every new edge costs triangles, not fill.",
            "Контур становится круглее (больше рёбер силуэта), но тень остаётся такой же резкой: у объёма нет полутени; каждое новое ребро стоит треугольников, а не заполнения.",
        ),
        check: Check::Predict {
            options: &[
                tr("Yes, softer", "Да, мягче"),
                tr("No: a rounder outline, just as hard", "Нет: круглее контур, но так же резко"),
                tr("It disappears", "Она исчезнет"),
            ],
            answer: 1,
        },
        solution: "segments=8",
        counter: "segments=512",
    },
    Exercise {
        goal: tr(
            "Count by hand: pin (I) a lit pixel whose eye ray enters a shadow volume and leaves it again before reaching the surface (at least two crossings in front of the point, a z-pass count of 0).",
            "Посчитайте сами: закрепите (I) освещённый пиксель, луч глаза к которому входит в теневой объём и выходит из него до поверхности (не меньше двух пересечений перед точкой, счёт z-pass 0).",
        ),
        hint: tr(
            "Turn on the volumes and look for the floor seen through the column of shadow between an object and the floor, beside its shadow.",
            "Включите показ объёмов и найдите пол, видный сквозь столб тени между объектом и полом, рядом с его тенью.",
        ),
        check: Check::Pixel(|_, i| {
            i.verdict == Verdict::Agree
                && i.truth.is_some_and(|t| t.lit)
                && i.number("before").is_some_and(|n| n >= 2.0)
                && i.number("zpass") == Some(0.0)
        }),
        solution: "method=zpass&show-volumes=1&inspect=0.45,0.5",
        counter: "method=zpass&show-volumes=1&inspect=0.55,0.767",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    part: Part::Lecture,
    inspect: Some(Inspector::Surface(inspect::inspect)),
    demo_only: &["segments", "view"],
    resolution: Some("segments"),
    receiver: |state| crate::truth::scene::ReceiverDesc {
        plane: state.common.plane(),
        sphere_segments: state.settings::<Settings>().segments,
        ..Default::default()
    },
    normalize: apply_view,
    bench_res: &[32, 512],
    shaders: SHADERS,
    // Stencil counts and a mask-only pass over its own picture: into a target only.
    on_screen: false,
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    figures: crate::lesson_figures!["shadow-volumes.svg", "shadow-volumes-counting.svg"],
    card: CARD,
    exercises: EXERCISES,
    overview: Some(OverviewEntry {
        shared: &[(
            Spec::size(
                "sv-segments",
                tr("Shadow volumes: sphere segments", "Теневые объёмы: сегментов сферы"),
                [8, 512, 32],
                false,
            ),
            "segments",
        )],
        tile: |_| {},
        // The plot draws both countings: z-pass fails once the eye is inside a volume.
        variants: &[
            Variant { name: "z-pass", set: &[("method", Method::ZPass.as_value())] },
            Variant { name: "z-fail", set: &[("method", Method::ZFail.as_value())] },
        ],
    }),
    ..LessonDesc::new(
        "shadow-volumes",
        tr("Shadow volumes", "Теневые объёмы"),
        || Settings::SPECS,
        |gpu| Box::new(ShadowVolumes::new(gpu)),
    )
};

/// The camera just under the sphere, inside its shadow volume, looking across the
/// scene (so both the volume's inside and the lit world beyond are in view).
pub fn inside_view(light: Vec3) -> Option<crate::truth::camera::OrbitCamera> {
    let down = (SPHERE_CENTRE - light).try_normalize()?;
    let eye = SPHERE_CENTRE + down * (SPHERE_RADIUS + 0.35);
    crate::truth::camera::OrbitCamera::from_eye(eye, Vec3::new(-1.5, 0.3, 1.0))
}

/// `view=inside` is a command: it moves the camera, then reads "free" again (so the
/// learner can orbit from there, and the state's camera says where it is).
fn apply_view(_before: &State, state: &mut State) {
    let s: Settings = state.settings();
    if s.view == View::Inside {
        if let Some(camera) = inside_view(state.common.light) {
            state.common.camera = camera;
        }
        state.set_settings(&Settings { view: View::Free, ..s });
    }
}
