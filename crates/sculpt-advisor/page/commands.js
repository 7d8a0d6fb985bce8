// Commands of the session: posted, their snapshot drawn, and the latency
// from the gesture to the end of the redraw recorded on the page.

import { timedApi } from './api.js';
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
 * (snapshots.js). The latency's split, in `lastSplit` (JSON): `source` of
 * the snapshot drawn first (`response` or `event`), `send` (gesture to the
 * request's start), `arrive` (gesture to the snapshot's arrival on the
 * page: `send`, the server, the transfer and the page's event loop),
 * `parse`, `wait` (parsed to the redraw's start: the queue of snapshots)
 * and `draw`, in ms, with each panel's part of the draw in `panels`; `server`, the server's own time for the request
 * (its `Server-Timing`), `answer`, from the server's sending of the answer
 * to its headers on the page (one clock: a server on the page's machine),
 * and `body`, the response body's transfer.
 */
export async function command(suffix, body, t0) {
  if (state.busy) {
    setStatus('busy: wait for the last request', 'offline');
    return;
  }
  setBusy(true);
  const sent = performance.now();
  try {
    const { data: snap, timing } = await timedApi('POST', sessionPath(`${suffix}?world=false`), body);
    const answered = performance.now();
    clearMessage();
    await enqueue(snap, 'response', { at: timing.headersAt, parsedAt: timing.parsedAt });
    if (t0 !== undefined) {
      const drawn = state.drawn && state.drawn.revision === snap.revision ? state.drawn : null;
      const drawnAt = drawn ? drawn.at : performance.now();
      const data = document.body.dataset;
      data.lastLatencyMs = (Math.min(drawnAt, performance.now()) - t0).toFixed(1);
      data.lastRequestMs = (answered - sent).toFixed(1);
      data.lastSplit = JSON.stringify(split(t0, sent, drawn, timing));
      data.latencyRevision = String(snap.revision);
    }
  } catch (error) {
    showError(error);
  } finally {
    setBusy(false);
  }
}

/** Where a gesture's latency went (see `command`), in ms to 0.1. */
function split(t0, sent, drawn, timing) {
  const ms = (x) => (Number.isFinite(x) ? Math.round(x * 10) / 10 : null);
  const arrival = drawn && drawn.arrival;
  return {
    source: drawn ? drawn.source : null,
    send: ms(sent - t0),
    arrive: arrival ? ms(arrival.at - t0) : null,
    parse: arrival ? ms(arrival.parsedAt - arrival.at) : null,
    wait: arrival ? ms(drawn.begun - arrival.parsedAt) : null,
    draw: drawn ? ms(drawn.at - drawn.begun) : null,
    panels: drawn ? drawn.panels : null,
    server: timing.serverMs,
    answer: timing.sentAt === null ? null : ms(timing.headersAt - timing.sentAt),
    body: ms(timing.bodyAt - timing.headersAt),
  };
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
