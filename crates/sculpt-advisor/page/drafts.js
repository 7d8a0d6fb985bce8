// A session opened on a map, before its task: click free cells to add
// via-points, then choose the start and the target.

import { $, html } from './dom.js';
import { state } from './state.js';
import { showError } from './messages.js';

let actions = null;

export function drawDraft(snap) {
  const draft = !snap.task;
  $('draft-panel').hidden = !draft;
  $('map').classList.toggle('draft-cell', draft);
  if (draft) fillSelectors(state.world.via_points.map((v) => v.name));
}

function fillSelectors(names) {
  for (const [id, pick] of [['start-select', 0], ['target-select', names.length - 1]]) {
    const select = $(id);
    const kept = select.value;
    select.replaceChildren(...names.map((n) => html('option', { value: n, text: n })));
    select.value = names.includes(kept) ? kept : names[Math.max(0, pick)] || '';
  }
  $('set-task').disabled = names.length < 2;
}

/** A click on the map's background, in a draft: a new via-point on a free cell. */
export function clickCell(point) {
  if (!state.snapshot || state.snapshot.task || !state.world) return;
  const cell = [Math.floor(point.y), Math.floor(point.x)];
  const row = state.world.grid[cell[0]];
  if (!row || cell[1] < 0 || cell[1] >= row.length) return;
  if (row[cell[1]] === '#') {
    showError({ code: 'obstacle', message: `cell (${cell[0]}, ${cell[1]}) is an obstacle`, hint: 'click a free (white) cell' });
    return;
  }
  const name = window.prompt(`Name of the new via-point at (${cell[0]}, ${cell[1]})`, nextName());
  if (name) actions.addViaPoint(name.trim(), cell);
}

function nextName() {
  let k = 1;
  while (state.index.viaPoints.has(`v${k}`)) k += 1;
  return `v${k}`;
}

/** Binds the draft's actions: `on.addViaPoint(name, cell)`, `on.setTask(start, target)`. */
export function bindDraft(on) {
  actions = on;
  $('set-task').addEventListener('click', () => on.setTask($('start-select').value, $('target-select').value));
}
