// What the browser tests read from a lesson page, shared by them.

/// Wait until the live canvas of `frame` (a page or an iframe) has drawn a frame.
export async function firstFrame(frame, timeout = 120_000) {
  await frame.waitForFunction(() => Number(document.getElementById('lesson-canvas')?.dataset.frame) >= 1, null, { timeout });
}

/// `light=1,2,3&res=64` (the canvas's data-state) as an object.
export function stateOf(query) {
  return Object.fromEntries(query.split('&').map((kv) => kv.split('=')));
}
