// The line above the map: the route in words and how it ends.

import { $, html, routeShort } from './dom.js';

export function drawRouteSummary(snap) {
  const box = $('route-summary');
  const learning = snap.learning;
  if (!learning) {
    box.replaceChildren(html('span', { class: 'states', text: 'No task yet' }),
      html('span', { class: 'meta', text: 'add via-points, then choose a start and a target' }));
    return;
  }
  const route = learning.route;
  box.replaceChildren(
    html('span', { text: 'Route' }),
    html('span', { class: 'states', title: route.text, text: routeShort(route.states) }),
    html('span', { class: `end ${route.end.kind}`, text: route.end_text }),
    html('span', { class: 'meta', text: `${learning.sweeps} sweeps${learning.converged ? ', converged' : ', not converged'}` +
      (learning.executions ? `, ${learning.executions} executions` : '') }),
  );
}
