// The bar above the page: the scenario, the revision and whether the event
// stream is live, and the Save link.

import { $, html } from './dom.js';
import { live } from './api.js';
import { sessionPath, state } from './state.js';

export function drawHeader(snap) {
  if (!snap) return;
  $('scenario-name').textContent = snap.scenario.name;
  $('scenario-description').textContent = snap.scenario.description;
  $('scenario-description').title = snap.scenario.description;
  document.title = `${snap.scenario.name} · sculpt advisor`;
  const save = $('save');
  save.href = sessionPath('/scenario');
  save.download = `${snap.scenario.name}.ron`;
  const on = live(state.events);
  $('status').replaceChildren(html('span', { text: `revision ${snap.revision} · ` }),
    html('span', { class: on ? 'live' : 'offline', text: on ? '● live' : '○ reconnecting' }));
}
