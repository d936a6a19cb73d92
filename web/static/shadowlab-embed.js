// The lesson page's embed API (page script: shadowlab-page.js, which starts it on
// the embed page).
//
// The embed API: a parent window (a slide deck, a lecturer's own page) drives the
// lesson with messages, validated as data (nothing in them is evaluated):
//   {type: 'shadowlab:set', state: 'light=1,5,1&res=64'}   the URL's keys and clamping
//   {type: 'shadowlab:reset'}                               back to the lesson's defaults
//   {type: 'shadowlab:lesson', lesson: 'shadow-volumes'}    another lesson, same page
//   {type: 'shadowlab:inspect', x: 0.4, y: 0.7}             pin that pixel (fractions of the view)
// and hears {type: 'shadowlab:ready', lesson} after the first frame,
// {type: 'shadowlab:state', lesson, state} after every change (the query string
// "Copy link" writes), {type: 'shadowlab:problems', lesson, problems} for refused or
// adjusted pairs, {type: 'shadowlab:inspection', lesson, inspection} with the pinned
// pixel's explanation (`shadowlab inspect`'s keys: visibility, truth, verdict, …;
// repeated keys as arrays) whenever it is computed, {type: 'shadowlab:error', error}
// for a malformed message, and
// {type: 'shadowlab:escape'} when Esc is pressed in the lesson (keys back to the deck).
const MAX_STATE = 4096;
const inFrame = window.parent !== window;

function toParent(message) {
  if (inFrame) window.parent.postMessage(message, '*');
}

function embedMessage(page, data) {
  if (data === null || typeof data !== 'object' || Array.isArray(data) || typeof data.type !== 'string') return null;
  if (!data.type.startsWith('shadowlab:')) return null;
  const error = (text) => ({ type: 'shadowlab:error', error: text });
  const { handle, canvas } = page;
  if (!handle) return error('the lesson is not running yet; wait for shadowlab:ready');
  switch (data.type) {
    case 'shadowlab:set': {
      if (typeof data.state !== 'string') return error('shadowlab:set needs a string `state` (key=value&…)');
      if (data.state.length > MAX_STATE) return error(`shadowlab:set: the state has ${data.state.length} characters; at most ${MAX_STATE}`);
      const problems = handle.set_state(data.state);
      return problems.length ? { type: 'shadowlab:problems', lesson: page.lesson, problems } : null;
    }
    case 'shadowlab:reset':
      handle.reset();
      return null;
    case 'shadowlab:lesson': {
      if (typeof data.lesson !== 'string' || data.lesson.length > 64) return error('shadowlab:lesson needs a lesson id (a string)');
      try {
        handle.set_lesson(data.lesson);
      } catch (e) {
        return error(String(e && e.message ? e.message : e));
      }
      page.lesson = data.lesson;
      canvas.dataset.lesson = page.lesson;
      canvas.setAttribute('aria-label', page.liveLabel());
      return null;
    }
    case 'shadowlab:inspect': {
      const fraction = (v) => typeof v === 'number' && Number.isFinite(v) && v >= 0 && v <= 1;
      if (!fraction(data.x) || !fraction(data.y)) return error('shadowlab:inspect needs x and y, fractions of the view (0..1)');
      if (!handle.inspect(data.x, data.y)) return error(`shadowlab:inspect: the ${page.lesson} view has no pixel inspector`);
      return null;
    }
    default:
      return error(`unknown message type ${JSON.stringify(data.type.slice(0, 40))}`);
  }
}

/// `data-inspection`'s `key=value` lines as an object; a repeated key's values in an array.
export function inspectionOf(text) {
  const out = {};
  for (const line of text.split('\n')) {
    const at = line.indexOf('=');
    if (at < 0) continue;
    const [key, value] = [line.slice(0, at), line.slice(at + 1)];
    if (key in out) out[key] = [].concat(out[key], value);
    else out[key] = value;
  }
  return out;
}

export function startEmbedApi(page) {
  const { canvas } = page;
  window.addEventListener('message', (event) => {
    if (event.source !== window.parent) return;
    let reply;
    try {
      reply = embedMessage(page, event.data);
    } catch (e) {
      reply = { type: 'shadowlab:error', error: String(e) };
    }
    if (reply) toParent(reply);
  });
  // Ready after each start's first frame; the state whenever it changes.
  let posted = null;
  new MutationObserver(() => {
    const state = canvas.dataset.state;
    if (state === undefined || canvas.dataset.frame === undefined) return;
    if (posted === null) toParent({ type: 'shadowlab:ready', lesson: page.lesson });
    if (state !== posted) toParent({ type: 'shadowlab:state', lesson: page.lesson, state });
    posted = state;
  }).observe(canvas, { attributes: true, attributeFilter: ['data-state', 'data-frame'] });
  window.shadowlabRestarted = () => { posted = null; };
  // The pinned pixel's explanation, as an object, whenever it is computed.
  new MutationObserver(() => {
    const text = canvas.dataset.inspection;
    if (text) toParent({ type: 'shadowlab:inspection', lesson: page.lesson, inspection: inspectionOf(text) });
  }).observe(canvas, { attributes: true, attributeFilter: ['data-inspection'] });
  window.addEventListener('keydown', (event) => {
    if (event.key === 'Escape') toParent({ type: 'shadowlab:escape' });
  }, true);
}
