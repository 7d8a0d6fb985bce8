// sculpt advisor: the page of the browser advisor, as ES modules (no build
// step, no framework, nothing fetched from outside; the server embeds every
// module). It draws a session's Snapshot (crates/sculpt-session/src/view.rs)
// as SVG and turns direct manipulation into advice:
//   click a via-point            → POST …/advice {"state": NAME}
//   drag from one to another     → POST …/advice {"pair": [FROM, TO]}
// Modules:
//   main.js           start-up, the event stream, load; wires the panels to commands
//   api.js            fetch and the event stream (SSE)
//   state.js          the page's state, lookups over the learning view
//   dom.js            DOM and SVG helpers, formatting
//   snapshots.js      applying snapshots in revision order
//   commands.js       commands, busy state, the latency record
//   viewport.js       the map's view: known region, zoom, pan
//   map.js            the world and what is learnt, drawn on the map
//   labels.js         names that avoid each other
//   gestures.js       pointer, wheel and keys on the map
//   route-summary.js  the route in words
//   inspector.js      V(s) and each action's numbers
//   timeline.js       steps, undo and redo
//   curves.js         Figures 5 and 6
//   explore.js        exploration and its progress
//   drafts.js         a map without a task
//   header.js         scenario, status, save
//   messages.js       refusals and the status line

import { $ } from './dom.js';
import { api, listen } from './api.js';
import { resetSession, sessionPath, state } from './state.js';
import { enqueue } from './snapshots.js';
import { advise, command } from './commands.js';
import { onViewChange, watchSize } from './viewport.js';
import { drawExploringRoute, viewChanged } from './map.js';
import { bindMap } from './gestures.js';
import { inspect } from './inspector.js';
import { bindTimeline } from './timeline.js';
import { bindExplore, showProgress } from './explore.js';
import { bindDraft, clickCell } from './drafts.js';
import { drawHeader } from './header.js';
import { bindMessages, clearMessage, setStatus, showError } from './messages.js';

async function start() {
  onViewChange(viewChanged);
  watchSize();
  bindMap({ advise, cell: clickCell, inspect });
  bindTimeline({
    undo: (t0) => command('/undo', undefined, t0),
    redo: (t0) => command('/redo', undefined, t0),
  });
  bindExplore((episodes) => command('/explore', { episodes }));
  bindDraft({
    addViaPoint: (name, cell) => command('/via-points', { name, cell }),
    setTask: (start, target) => command('/task', { start, target }),
  });
  bindMessages();
  $('load').addEventListener('change', loadFile);
  const id = new URLSearchParams(location.search).get('session');
  try {
    if (id) {
      state.id = id;
      await openSession(id, await api('GET', sessionPath()));
    } else {
      const created = await api('POST', '/api/sessions', { bundled: 'paper' });
      await openSession(created.id, created.snapshot);
    }
  } catch (error) {
    showError(error);
    setStatus('not connected', 'offline');
  }
}

/** Switches the page to a session (at start-up, or after loading a file). */
async function openSession(id, snapshot) {
  if (state.events) state.events.close();
  resetSession(id);
  const url = new URL(location.href);
  url.searchParams.set('session', id);
  history.replaceState(null, '', url);
  await enqueue(snapshot, 'load');
  subscribe();
}

/** Other tools may drive the same session: redraw on every newer revision. */
function subscribe() {
  state.events = listen(sessionPath('/events'), {
    snapshot: (snap, arrival) => enqueue(snap, 'event', arrival).catch(showError),
    progress: (p) => {
      showProgress(p.done, p.of);
      if (p.route && state.world) drawExploringRoute(p.route);
    },
    open: () => {
      drawHeader(state.snapshot);
      // Changes made before the stream (re)opened are not in it: fetch the
      // state once (only a newer revision is drawn).
      const id = state.id;
      api('GET', sessionPath('?world=false'))
        .then((snap) => { if (state.id === id) return enqueue(snap, 'event'); return undefined; })
        .catch(showError);
    },
    error: () => drawHeader(state.snapshot),
  });
}

/** Load: the file's text is POSTed as RON, and the page switches to the new session. */
async function loadFile() {
  const input = $('load');
  const file = input.files && input.files[0];
  if (!file) return;
  try {
    const created = await api('POST', '/api/sessions', await file.text());
    await openSession(created.id, created.snapshot);
    clearMessage();
  } catch (error) {
    showError(error);
  } finally {
    input.value = '';
  }
}

start();
