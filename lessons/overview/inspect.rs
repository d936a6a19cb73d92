//! The overview at one pixel: which tile the pick falls in, and the same spot of
//! every tile explained by its own technique's inspector (each tile is that
//! lesson's state as a tile, [`LessonDesc::tile_state`], at the tile's size), so
//! one pick says what each technique decided for the same world point, beside the
//! ray tracer's answer. The explanation in full is the picked tile's; on the
//! reference tile, it is the truth's alone.

use super::Grid;
use crate::course::inspect::{
    inspect_with, Area, Explanation, Inspection, Pick, Rays, Step, Verdict, ViewVerdict,
};
use crate::course::lesson::{LessonDesc, State};
use crate::course::lessons::techniques;
use crate::i18n::Lang;
use crate::truth::scene::{ReceiverDesc, Scene};
use std::cell::RefCell;
use std::rc::Rc;

/// A tile's scene and its rays, kept for the receivers seen last: a pin is
/// explained again each time the state rests, and the light or the camera does not
/// change the triangles.
fn scene_of(receiver: ReceiverDesc) -> Rc<(Scene, Rays)> {
    type Kept = Vec<(ReceiverDesc, Rc<(Scene, Rays)>)>;
    thread_local! {
        static KEPT: RefCell<Kept> = const { RefCell::new(Vec::new()) };
    }
    KEPT.with_borrow_mut(|kept| {
        if let Some((_, found)) = kept.iter().find(|(r, _)| *r == receiver) {
            return found.clone();
        }
        let scene = Scene::demo(receiver.clone());
        let rays = Rays::new(&scene);
        let built = Rc::new((scene, rays));
        // One receiver per technique, and room for a change of one of them.
        if kept.len() >= 8 {
            drop(kept.remove(0));
        }
        kept.push((receiver, built.clone()));
        built
    })
}

/// The tile under `pick` of a `size` overview, and every tile's inspection of the
/// same spot.
pub fn inspect(state: &State, pick: Pick, size: (u32, u32)) -> Inspection {
    let descs: Vec<&'static LessonDesc> = techniques().collect();
    let tiles = descs.len() as u32 + 1;
    let (grid, tile) = Grid::for_view(tiles, size.0, size.1);
    let pixel = pick.pixel(size);
    let (col, row) = (pixel.0 / tile.0, pixel.1 / tile.1);
    let k = row * grid.cols + col;
    let nothing = Inspection {
        pixel,
        area: Area::all(size),
        views: Vec::new(),
        surface: None,
        truth: None,
        explanation: None,
        verdict: Verdict::NoSurface,
    };
    // Past the last column or row, or a cell of the grid with no tile: background.
    if col >= grid.cols || k >= tiles {
        return nothing;
    }
    let local = (pixel.0 - col * tile.0, pixel.1 - row * tile.1);
    let Some(spot) = Pick::at_pixel(local, tile) else { return nothing };
    let area_of = |k: u32| Area {
        x: (k % grid.cols) * tile.0,
        y: (k / grid.cols) * tile.1,
        width: tile.0,
        height: tile.1,
    };
    let mut views = Vec::new();
    let mut steps = Vec::new();
    let mut picked: Option<Inspection> = None;
    let mut any: Option<Inspection> = None;
    for (i, desc) in descs.iter().enumerate() {
        let Some(tile_state) = desc.tile_state(state, state.max_texture) else { continue };
        let scene = scene_of(desc.receiver_of(&tile_state));
        let inspection = inspect_with(&tile_state, &scene.0, &scene.1, spot, tile);
        let visibility = inspection.explanation.as_ref().map(|e| e.visibility);
        views.push(ViewVerdict { area: area_of(i as u32), id: desc.id, verdict: inspection.verdict });
        let title = |lang| desc.title.get(lang);
        let value = visibility.map_or("none".to_string(), |v| format!("{v:.4}"));
        steps.push(Step {
            number: visibility,
            ..Step::new(
                desc.id,
                format!("{value}:{}", inspection.verdict.key()),
                format!("{}: visibility {value}, {}", title(Lang::En), inspection.verdict.words(Lang::En)),
                format!("{}: видимость {value}, {}", title(Lang::Ru), inspection.verdict.words(Lang::Ru)),
            )
        });
        if i as u32 == k {
            picked = Some(inspection);
        } else if any.is_none() {
            any = Some(inspection);
        }
    }
    let reference = descs.len() as u32;
    let Some(mut main) = picked.or_else(|| any.filter(|_| k == reference)) else { return nothing };
    if main.surface.is_none() {
        return Inspection { pixel, ..nothing };
    }
    let on_reference = k == reference;
    // On the reference tile the ray tracer is the technique: its value is the truth's.
    let lit = main.truth.is_some_and(|t| t.lit);
    views.push(ViewVerdict { area: area_of(reference), id: "reference", verdict: Verdict::Agree });
    let mut explanation = if on_reference {
        main.verdict = Verdict::Agree;
        Explanation { visibility: if lit { 1.0 } else { 0.0 }, ..Default::default() }
    } else {
        main.explanation.take().unwrap_or_default()
    };
    let (tiles_en, tiles_ru) = ("The same spot in every tile:", "Та же точка на каждой плитке:");
    let mut own = vec![Step::new("tiles", views.len() - 1, tiles_en, tiles_ru)];
    own.extend(steps);
    own.append(&mut explanation.steps);
    explanation.steps = own;
    main.explanation = Some(explanation);
    main.pixel = pixel;
    main.area = area_of(k);
    main.views = views;
    main
}
