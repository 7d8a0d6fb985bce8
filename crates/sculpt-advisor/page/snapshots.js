// Applying snapshots: one after another, in revision order (responses and
// events may arrive in any order), refetching the world when its revision
// changed, then every panel redrawn.

import { api } from './api.js';
import { sessionPath, state } from './state.js';
import { drawLearning, drawTask, setWorld } from './map.js';
import { drawHeader } from './header.js';
import { drawRouteSummary } from './route-summary.js';
import { drawInspector } from './inspector.js';
import { drawTimeline } from './timeline.js';
import { drawCurves } from './curves.js';
import { drawExplore } from './explore.js';
import { drawDraft } from './drafts.js';

/**
 * Applies a snapshot after those already queued; resolves once drawn.
 * `arrival` (`{at, parsedAt}`, page timestamps) is when it came and was
 * parsed, kept with the redraw in `state.drawn` for the latency's split.
 */
export function enqueue(snapshot, source, arrival) {
  // A snapshot of the session shown when it was queued: one still queued
  // from a session the page has left is dropped.
  const id = state.id;
  const run = state.queue.then(() => (state.id === id ? applySnapshot(snapshot, source, arrival) : false));
  state.queue = run.catch(() => {});
  return run;
}

/** Draws a snapshot newer than the one shown; refetches the world when it changed. */
async function applySnapshot(snapshot, source, arrival) {
  if (snapshot.revision <= state.revision) return false;
  let snap = snapshot;
  if (snap.world_revision !== state.worldRevision) {
    if (!snap.world) {
      const full = await api('GET', sessionPath());
      snap = full.revision >= snap.revision ? full : { ...snap, world: full.world };
      if (snap.revision <= state.revision) return false;
    }
    setWorld(snap.world, snap.world_revision, snap.task);
  }
  state.revision = snap.revision;
  state.snapshot = { ...snap, world: null };
  state.numbers = null;
  const begun = performance.now();
  const panels = drawSnapshot(state.snapshot);
  state.drawn = { revision: snap.revision, at: performance.now(), begun, source, arrival: arrival || null, panels };
  document.body.dataset.lastDrawMs = (state.drawn.at - begun).toFixed(1);
  document.body.dataset.revision = String(snap.revision);
  document.body.dataset.source = source;
  return true;
}

/** Redraws every panel; returns each one's time in ms (to 0.1). */
function drawSnapshot(snap) {
  const panels = {};
  const timed = (name, draw) => {
    const t = performance.now();
    draw();
    panels[name] = Math.round((performance.now() - t) * 10) / 10;
  };
  timed('header', () => drawHeader(snap));
  timed('task', () => drawTask(snap));
  timed('map', () => drawLearning(snap));
  timed('route', () => drawRouteSummary(snap));
  timed('inspector', () => drawInspector());
  timed('timeline', () => drawTimeline(snap.timeline));
  timed('curves', () => drawCurves(snap.learning));
  timed('explore', () => drawExplore(snap));
  timed('draft', () => drawDraft(snap));
  return panels;
}
