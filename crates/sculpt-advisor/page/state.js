// The page's state: the session shown, what is drawn, the gesture in
// progress; and lookups over the learning view.

import { pairKey } from './dom.js';

export const state = {
  id: null,             // the session's id
  snapshot: null,       // the snapshot drawn last (without its world)
  revision: -1,         // its revision
  world: null,          // the WorldView, kept from the first load
  worldRevision: null,  // the revision it was fetched at
  index: null,          // lookups over the world (map.js: indexWorld)
  numbers: null,        // lookups over the learning view, built on demand
  hovered: null,        // the via-point in the inspector
  drag: null,           // the pointer gesture in progress (gestures.js)
  drawn: null,          // {revision, at}: when the last redraw ended
  busy: false,          // a command is in flight
  events: null,         // the EventSource
  queue: Promise.resolve(), // snapshots are applied one after another
};

/** The API path of the session shown, with a suffix. */
export const sessionPath = (suffix = '') => `/api/sessions/${encodeURIComponent(state.id)}${suffix}`;

/** Forgets the session shown (before another is opened). */
export function resetSession(id) {
  Object.assign(state, { id, snapshot: null, revision: -1, world: null, worldRevision: null,
    index: null, numbers: null, hovered: null, drag: null });
}

/** Lookups over the current learning view, built when first needed. */
export function numbers() {
  if (state.numbers) return state.numbers;
  const learning = state.snapshot && state.snapshot.learning;
  const n = { states: new Map(), pairsFrom: new Map(), neutralised: new Map() };
  if (learning) {
    for (const s of learning.states) n.states.set(s.name, s);
    for (const p of learning.pairs) {
      if (!n.pairsFrom.has(p.from)) n.pairsFrom.set(p.from, []);
      n.pairsFrom.get(p.from).push(p);
    }
    for (const x of learning.neutralised) n.neutralised.set(pairKey(x.state, x.action), x);
  }
  state.numbers = n;
  return n;
}
