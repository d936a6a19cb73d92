// Hooks for the browser tests and scripts: what a test asks the lesson page for
// beyond what a user can click (page script: shadowlab-page.js).
//
// The Exercises tab's Check and a question's answer, as the buttons do (for tests
// and scripts): the verdicts are in the canvas's data-exercises.
export function installTestHooks(page) {
  window.shadowlabCheck = (n) => !!page.handle && page.handle.check_exercise(n);
  window.shadowlabAnswer = (n, k) => !!page.handle && page.handle.answer_exercise(n, k);
  // The pixel inspector and the state, as the embed API's messages do (for lesson
  // pages, which take no messages): the explanation is in the canvas's data-inspection.
  window.shadowlabInspect = (x, y) => !!page.handle && page.handle.inspect(x, y);
  window.shadowlabSet = (query) => (page.handle ? page.handle.set_state(query) : ['not running']);

  // For the soak test: the wasm's linear memory and (in Chromium) the JS heap, in bytes.
  window.shadowlabMemory = () => ({
    wasm: page.wasmMemory ? page.wasmMemory.buffer.byteLength : null,
    heap: performance.memory ? performance.memory.usedJSHeapSize : null,
  });
  // For tests: lose the device as a driver reset would (WebGPU: destroy the device;
  // WebGL2: WEBGL_lose_context, restored 100 ms later).
  window.shadowlabLoseDevice = () => {
    if (page.canvas.dataset.backend === 'webgl2') {
      const lose = page.canvas.getContext('webgl2')?.getExtension('WEBGL_lose_context');
      if (lose) {
        lose.loseContext();
        setTimeout(() => lose.restoreContext(), 100);
      }
    } else if (page.handle) {
      page.handle.lose_device();
    }
  };
}
