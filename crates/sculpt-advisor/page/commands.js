// Commands of the session: posted, their snapshot drawn, and the latency
// from the gesture to the end of the redraw recorded on the page.

import { api } from './api.js';
import { sessionPath, state } from './state.js';
import { enqueue } from './snapshots.js';
import { clearMessage, setStatus, showError } from './messages.js';
import { drawTimelineButtons } from './timeline.js';

/**
 * Posts a command of the session (`?world=false`: the world is kept), draws
 * the snapshot it answers, and records the time from the gesture `t0` to the
 * end of the redraw in `document.body.dataset.lastLatencyMs` (the redraw of
 * that revision, which the event stream may have brought first), the
 * request's in `lastRequestMs`; `lastDrawMs` is the last redraw's own time
 * (snapshots.js).
 */
export async function command(suffix, body, t0) {
  if (state.busy) {
    setStatus('busy: wait for the last request', 'offline');
    return;
  }
  setBusy(true);
  const sent = performance.now();
  try {
    const snap = await api('POST', sessionPath(`${suffix}?world=false`), body);
    const answered = performance.now();
    clearMessage();
    await enqueue(snap, 'response');
    if (t0 !== undefined) {
      const drawnAt = state.drawn && state.drawn.revision === snap.revision ? state.drawn.at : performance.now();
      const data = document.body.dataset;
      data.lastLatencyMs = (Math.min(drawnAt, performance.now()) - t0).toFixed(1);
      data.lastRequestMs = (answered - sent).toFixed(1);
      data.latencyRevision = String(snap.revision);
    }
  } catch (error) {
    showError(error);
  } finally {
    setBusy(false);
  }
}

/** A recommendation (`{"state": S}` or `{"pair": [FROM, TO]}`); refused on the page in a draft. */
export function advise(advice, t0) {
  if (!state.snapshot) return undefined;
  if (!state.snapshot.task) {
    showError({ code: 'no_task', message: 'there is no task yet: choose a start and a target first',
      hint: 'use the selectors of “Lay out the world”' });
    return undefined;
  }
  return command('/advice', advice, t0);
}

function setBusy(busy) {
  state.busy = busy;
  document.body.classList.toggle('busy', busy);
  document.body.dataset.busy = String(busy);
  if (state.snapshot) drawTimelineButtons(state.snapshot.timeline);
}
