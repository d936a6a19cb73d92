// What the browser tests read from a lesson page, shared by them.

/// Wait until the live canvas of `frame` (a page or an iframe) has drawn a frame.
export async function firstFrame(frame, timeout = 120_000) {
  await frame.waitForFunction(() => Number(document.getElementById('lesson-canvas')?.dataset.frame) >= 1, null, { timeout });
}

/// `light=1,2,3&map-size=64` (the canvas's data-state) as an object.
export function stateOf(query) {
  return Object.fromEntries(query.split('&').map((kv) => kv.split('=')));
}

/// The settings that size each lesson's work (`LessonDesc::resolution`), most
/// specific first: light maps have `samples` beside `texels`, the overview carries
/// every technique's under a prefix and its own `res` is the shadow-maps tile's.
const RESOLUTION_KEYS = ['sm-map-size', 'map-size', 'texels', 'segments', 'cells', 'samples'];

/// The key of a state's resolution (what its URL key `res` sets).
export function resolutionKey(state) {
  return RESOLUTION_KEYS.find((k) => k in state);
}

/// The camera every lesson starts with (`view=inside` moves it away).
const DEFAULT_CAMERA = '5.5,6,9';

/// Whether the lesson's state `have` holds every pair of the query `want`: numbers
/// compared as numbers, the plane's normal at unit length (the lesson normalises it).
/// `view=inside` is a command: it moves the camera into a shadow volume (after any
/// `camera=` given with it) and reads "free" again, so it holds when the camera has
/// left the default, and a `camera=` beside it is not compared.
/// `res` (a link's or a deck's key for any lesson's resolution) is compared with
/// the setting the state names instead (`resolutionKey`).
export function holds(have, want) {
  const state = stateOf(have), wanted = stateOf(want);
  const inside = wanted.view === 'inside';
  return Object.entries(wanted).every(([k, v]) => {
    if (inside && k === 'view') return state.camera !== DEFAULT_CAMERA;
    if (inside && k === 'camera') return true;
    // A pinned pixel is not state: it shows in data-inspection, not data-state.
    if (k === 'inspect') return true;
    const got = state[k === 'res' ? resolutionKey(state) : k];
    if (got === undefined) return false;
    let a = got.split(',').map(Number), b = v.split(',').map(Number);
    if (k === 'normal') [a, b] = [a, b].map((n) => n.map((x) => x / Math.hypot(...n)));
    if (a.every(Number.isFinite) && b.every(Number.isFinite) && a.length === b.length) return a.every((x, i) => Math.abs(x - b[i]) < 1e-3);
    return got === v;
  });
}
