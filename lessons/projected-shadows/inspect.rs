//! Projected shadows at one pixel: the flattened occluders (the lesson's own
//! `shadow_geometry`, each light sample's triangles lifted off the plane) that the
//! eye ray meets in front of the visible point, how many of them the stencil lets
//! blend (one per sample with "blend once", every one without; only on the
//! receiver with "clip"), and the mask's arithmetic: 1 where the surface faces the
//! light, less 1/N per blended layer, in 8-bit steps as the blend stores it.

use super::{light_samples, shadow_geometry, Settings};
use crate::course::inspect::{Explanation, Mark, Probe, Step};
use crate::truth::raycast::intersect_triangle;
use crate::truth::scene::Role;
use glam::Vec3;

pub fn inspect(probe: &Probe<'_>) -> Explanation {
    let s: Settings = probe.state.settings();
    let light = probe.state.common.light;
    let plane = probe.scene.receiver.plane;
    let lights = light_samples(light, &plane, s.samples, s.radius);
    let geometry = shadow_geometry(probe.scene, s.formula, &lights);
    let eye = probe.eye();
    let point = probe.surface.point;
    let dir = point - eye;
    let on_receiver = probe.mesh().role == Role::Receiver;
    let faces = probe.surface.normal.dot(light - point) > 0.0;
    let mut e = Explanation::default();
    e.steps.push(Step::new(
        "formula",
        format!("{:?}", s.formula).to_lowercase(),
        format!(
            "Formula: {:?}; {} light sample(s), each a layer of 1/{}",
            s.formula,
            lights.len(),
            geometry.samples.len().max(1)
        ),
        format!(
            "Формула: {:?}; выборок света: {}, каждая — слой 1/{}",
            s.formula,
            lights.len(),
            geometry.samples.len().max(1)
        ),
    ));
    e.steps.push(Step::new(
        "base",
        faces as u8,
        if faces {
            "Pass 1: the surface faces the light, visibility 1"
        } else {
            "Pass 1: the surface faces away from the light, visibility 0"
        },
        if faces {
            "Проход 1: поверхность обращена к источнику, видимость 1"
        } else {
            "Проход 1: поверхность отвёрнута от источника, видимость 0"
        },
    ));
    let n = geometry.samples.len().max(1);
    let mut layers = 0;
    for (k, range) in geometry.samples.iter().enumerate() {
        // The sample's flattened triangles the eye ray meets before the visible point
        // (the depth test: LessEqual, with no writes).
        let covering: Vec<Vec3> = geometry.vertices[range.start as usize..range.end as usize]
            .chunks_exact(3)
            .filter_map(|t| {
                let tri = [Vec3::from(t[0]), Vec3::from(t[1]), Vec3::from(t[2])];
                let hit = intersect_triangle(eye, dir, &tri, 0.0)?;
                (hit <= 1.0 + 1e-6).then_some(eye + dir * hit)
            })
            .collect();
        // The stencil: "clip" lets only the receiver's pixels through; "blend once"
        // lets each sample through once.
        let allowed = if s.clip && !on_receiver { 0 } else { covering.len() };
        let blended = if s.blend_once { allowed.min(1) } else { allowed };
        layers += blended;
        if !covering.is_empty() {
            let at = covering[0];
            e.marks.push(Mark { from: at, to: lights[k], colour: [255, 160, 60] });
            e.steps.push(Step {
                number: Some(blended as f32),
                ..Step::new(
                "sample",
                format!("{k}:{}:{blended}", covering.len()),
                format!("  sample {k}: {} flattened triangle(s) cover the pixel at ({:.2}, {:.2}, {:.2}); {blended} blend{}", covering.len(), at.x, at.y, at.z, if s.clip && !on_receiver { " (not the receiver: clipped)" } else { "" }),
                format!("  выборка {k}: плоских треугольников над пикселем: {} в ({:.2}, {:.2}, {:.2}); смешано: {blended}{}", covering.len(), at.x, at.y, at.z, if s.clip && !on_receiver { " (не приёмник: отсечено)" } else { "" }),
            )
            });
        }
    }
    // The blend subtracts 1/N from the stored 8-bit value, layer by layer.
    let mut v = if faces { 255.0f32 } else { 0.0 };
    for _ in 0..layers {
        v = (v - 255.0 / n as f32).round().max(0.0);
    }
    e.visibility = v / 255.0;
    e.steps.push(Step::count(
        "layers",
        layers as i32,
        format!("{layers} layer(s) blended: visibility {} − {layers}/{n} = {:.3}", faces as u8, e.visibility),
        format!("Смешано слоёв: {layers}: видимость {} − {layers}/{n} = {:.3}", faces as u8, e.visibility),
    ));
    let outside = on_receiver && {
        let (u, w) = plane.tangents();
        let p = point - plane.point;
        let half = probe.scene.receiver.size * 0.5;
        p.dot(u).abs() > half || p.dot(w).abs() > half
    };
    if (e.visibility >= 0.5) != probe.truth.lit {
        let double = !s.blend_once && layers > 1;
        e.cause = Some(if double {
            (
                format!("Double blending: {layers} overlapping flattened triangles each darkened the pixel; \"blend once\" keeps one layer per sample."),
                format!("Двойное смешение: {layers} перекрывающихся плоских треугольника затемнили пиксель; «смешивать один раз» оставляет один слой на выборку."),
            )
        } else if !on_receiver && layers > 0 {
            (
                "The flattened shadow lands on something that is not the receiver: without \"clip\" it is drawn wherever it falls.".into(),
                "Плоская тень ложится не на приёмник: без «отсечения» она рисуется везде, куда попадёт.".into(),
            )
        } else if !on_receiver {
            (
                "Projected shadows fall on the receiver plane only: an occluder's shadow on another object is not drawn.".into(),
                "Проекционные тени ложатся только на плоскость-приёмник: тень одного объекта на другом не рисуется.".into(),
            )
        } else if outside {
            ("This point is past the receiver's edge.".into(), "Эта точка за краем приёмника.".into())
        } else {
            (
                "Part of the shadow is a blend of light samples: the area light's penumbra, where the technique's average and the point light's truth differ.".into(),
                "Часть тени — смесь выборок света: полутень протяжённого источника, где среднее метода и истина точечного источника расходятся.".into(),
            )
        });
    }
    e
}
