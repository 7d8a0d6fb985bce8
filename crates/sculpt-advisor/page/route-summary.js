// The line above the map: the route in words and how it ends.

import { $, html, routeShort, routeWords } from './dom.js';

export function drawRouteSummary(snap) {
  const box = $('route-summary');
  const learning = snap.learning;
  if (!learning) {
    box.replaceChildren(html('span', { class: 'states', text: 'No task yet' }),
      html('span', { class: 'meta', text: 'add via-points, then choose a start and a target' }));
    return;
  }
  const end = learning.route.end;
  const endText = end.kind === 'goal' ? 'reaches the target'
    : end.kind === 'loop' ? `loops: it comes back to ${end.at}` : 'stops at a dead end';
  box.replaceChildren(
    html('span', { text: 'Route' }),
    html('span', { class: 'states', title: routeWords(learning.route.states), text: routeShort(learning.route.states) }),
    html('span', { class: `end ${end.kind}`, text: endText }),
    html('span', { class: 'meta', text: `${learning.sweeps} sweeps${learning.converged ? ', converged' : ', not converged'}` +
      (learning.executions ? `, ${learning.executions} executions` : '') }),
  );
}
