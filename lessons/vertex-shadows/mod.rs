//! # Vertex shadows
//!
//! What the learner should see: shadows that exist only at vertices. Each vertex
//! asks every light whether it can see it (a ray through a BVH, on the CPU, when a
//! light or the geometry changes, not every frame); its colour comes from the
//! lighting model with those answers, and the triangle is filled by Gouraud
//! interpolation. On a coarse receiver the shadow smears across whole cells or
//! vanishes between vertices; refine the grid (the resolution knob) and it
//! sharpens. Two lights, each with its own switch: where one is blocked and the
//! other not, the surface is half lit.

mod inspect;
mod render;

pub use render::*;

use crate::course::inspect::{Inspector, Verdict};
use crate::course::lesson::{Card, Claim, Frame, Lesson, LessonDesc, OverviewEntry, State};
use crate::course::lesson::{Check, Exercise, Part};
use crate::gpu::shaders::Shader;
use crate::i18n::{tr, Lang};
use crate::state::params::Spec;
use crate::state::settings::Settings as _;
use crate::truth::lights::{Light, LIGHT1_ON, LIGHT2, LIGHT2_ON, LIGHT2_POSITION};
use crate::truth::scene::{ReceiverDesc, Role, Scene};
use crate::truth::visibility::Occlusion;
use glam::Vec3;

crate::settings! {
    pub struct Settings {
        cells: u32 = 16, "cells", tr("Receiver cells per side", "Ячеек приёмника по стороне"),
            Size { min: 1, max: 256, texture: false };
        light1_on: bool = true, "light1-on", LIGHT1_ON, Bool;
        light2_on: bool = true, "light2-on", LIGHT2_ON, Bool;
        light2: Vec3 = LIGHT2, "light2", LIGHT2_POSITION, Point;
        wireframe: bool = true, "wireframe",
            tr("Show the receiver's vertices (wireframe)", "Показать вершины приёмника (каркас)"), Bool;
    }
}

pub const SHADER: Shader =
    Shader { file: "vertex-shadows.wgsl", source: include_str!("vertex-shadows.wgsl") };

const CARD: Card = Card {
    thumbnail: "cells=4&wireframe=1&camera=3.3,4,5.4",
    outcome: tr(
        "Say why a shadow computed at the vertices smears across a coarse mesh, and how fine a mesh makes it right.",
        "Объяснить, почему тень, посчитанная в вершинах, размазывается по грубой сетке, и какая сетка её исправляет.",
    ),
    pros: &[
        Claim { text: tr("simple", "простота"), state: "wireframe=1" },
        Claim { text: tr("fast", "скорость"), state: "cells=16" },
        Claim { text: tr("dynamic", "динамичность"), state: "light=-2,5,2" },
    ],
    cons: &[Claim {
        text: tr("the shadow is interpolated across the primitive", "интерполяция тени по примитиву"),
        state: "cells=2&wireframe=1",
    }],
};

/// What a student does here (see `crate::state::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "With the second light off, find a tessellation at which vertex shadows agree at least 98% with the ray tracer.",
            "Выключив второй источник, найдите разбиение, при котором вершинные тени совпадают с трассировкой не меньше чем на 98%.",
        ),
        hint: tr(
            "Not yet: the shadow's edge can be no sharper than a cell. Give the receiver more cells.",
            "Пока нет: край тени не может быть резче ячейки. Дайте приёмнику больше ячеек.",
        ),
        check: Check::Truth(|s, f| !s.settings::<Settings>().light2_on && f.agreement >= 0.98),
        solution: "cells=32&light2-on=0",
        counter: "cells=16&light2-on=0",
    },
    Exercise {
        goal: tr(
            "Predict, then try: at 1 cell (only the receiver's four corners are lit or not), what becomes of the shadows?",
            "Предскажите, затем проверьте: при 1 ячейке (освещены или нет только четыре угла приёмника) что станет с тенями?",
        ),
        hint: tr(
            "Every point of the cell takes its light from the corners; no corner is in shadow, so the shadows are gone.",
            "Каждая точка ячейки берёт свет из углов; ни один угол не в тени, поэтому теней нет.",
        ),
        check: Check::Predict {
            options: &[
                tr("They stay as sharp as now", "Останутся такими же резкими"),
                tr("They disappear from the receiver", "Исчезнут с приёмника"),
                tr("They grow darker", "Станут темнее"),
            ],
            answer: 1,
        },
        solution: "cells=1",
        counter: "cells=16",
    },
    Exercise {
        goal: tr(
            "With one light (the second off), reach at least 98.5% agreement with no more than 64 cells.",
            "С одним источником (второй выключен) добейтесь совпадения не меньше 98,5% при 64 ячейках или меньше.",
        ),
        hint: tr(
            "Turn the second light off (the ray tracer here follows the first), then double the cells until the edge is close enough.",
            "Выключите второй источник (трассировщик здесь следует за первым), затем удваивайте число ячеек, пока край не станет достаточно точным.",
        ),
        check: Check::Truth(|s, f| !s.settings::<Settings>().light2_on && s.settings::<Settings>().cells <= 64 && f.agreement >= 0.985),
        solution: "cells=64&light2-on=0",
        counter: "cells=32&light2-on=0",
    },
    Exercise {
        goal: tr(
            "Find the smear: pin (I) a pixel drawn wrong whose triangle's corners disagree, so its value is a blend strictly between 0.1 and 0.9.",
            "Найдите размытие: закрепите (I) неверно нарисованный пиксель, у треугольника которого вершины не согласны, так что его значение — смесь строго между 0,1 и 0,9.",
        ),
        hint: tr(
            "On a coarse grid the shadow's edge runs through triangles: pin a grey pixel near the edge of a shadow on the floor.",
            "На крупной сетке край тени проходит через треугольники: закрепите серый пиксель у края тени на полу.",
        ),
        check: Check::Pixel(|_, i| {
            i.verdict != Verdict::Agree && i.number("interpolated").is_some_and(|v| v > 0.1 && v < 0.9)
        }),
        solution: "cells=4&light2-on=0&inspect=0.525,0.5",
        counter: "cells=4&light2-on=0&inspect=0.55,0.767",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    part: Part::Lecture,
    inspect: Some(Inspector::Surface(inspect::inspect)),
    resolution: Some("cells"),
    receiver: |state| ReceiverDesc {
        plane: state.common.plane(),
        size: 10.0,
        cells: state.settings::<Settings>().cells,
        ..ReceiverDesc::default()
    },
    shaders: &[SHADER],
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    figures: crate::lesson_figures!["vertex-shadows.svg"],
    card: CARD,
    exercises: EXERCISES,
    overview: Some(OverviewEntry {
        shared: &[(
            Spec::size(
                "vs-cells",
                tr("Vertex shadows: receiver cells", "Вершинные тени: ячеек приёмника"),
                [1, 256, 16],
                false,
            ),
            "cells",
        )],
        tile: |state| {
            let s = Settings { light2_on: false, wireframe: false, ..state.settings() };
            state.set_settings(&s);
        },
        variants: &[],
    }),
    ..LessonDesc::new(
        "vertex-shadows",
        tr("Vertex shadows", "Вершинные тени"),
        || Settings::SPECS,
        |gpu| Box::new(VertexShadows::new(gpu)),
    )
};
