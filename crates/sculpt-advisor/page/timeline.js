// The timeline: every step with the route after it, the undone ones, and
// Undo and Redo (buttons, Ctrl/Cmd+Z, Ctrl+Shift+Z or Ctrl+Y).

import { $, actionEl, html, routeShort, typing } from './dom.js';
import { state } from './state.js';

export function drawTimelineButtons(timeline) {
  $('undo').disabled = state.busy || !timeline.can_undo;
  $('redo').disabled = state.busy || timeline.redo.length === 0;
}

export function drawTimeline(timeline) {
  drawTimelineButtons(timeline);
  const items = timeline.steps.map((step, i) => stepItem(step, i === timeline.steps.length - 1 ? 'current' : null));
  if (!items.length) items.push(html('li', { class: 'undone-head', text: 'No steps yet: choose a start and a target first.' }));
  if (timeline.redo.length) {
    items.push(html('li', { class: 'undone-head', text: 'Undone (Redo gives them again):' }));
    for (const step of timeline.redo) items.push(stepItem(step, 'undone'));
  }
  // The list's scroller shows its end (advisor.css): the latest steps.
  $('timeline-steps').replaceChildren(...items);
}

function stepItem(step, cls) {
  return html('li', { class: cls }, [
    html('span', { class: 'label', text: step.label }),
    html('span', { class: 'words' }, describeAction(step.action)),
    // A loop's end is worth saying in the list; the sentence is the server's.
    step.route ? html('span', { class: 'route', title: step.route.text, text: `→ ${routeShort(step.route.states)}` +
      (step.route.end.kind === 'loop' ? ` (${step.route.end_text})` : '') }) : null,
  ]);
}

/** A step in words (text and elements), from its typed action. */
function describeAction(action) {
  switch (action.kind) {
    case 'start': return ['learning from the start'];
    case 'advice': return describeAdvice(action.advice);
    case 'explore': return [`explored ${action.episodes} episodes`];
    case 'scenario': return describeLoaded(action.steps);
    default: return [action.kind];
  }
}

/** Steps replayed from a loaded scenario, from their typed kinds. */
function describeLoaded(steps) {
  const advised = steps.filter((s) => s.kind === 'advise');
  const explored = steps.filter((s) => s.kind === 'explore').reduce((n, s) => n + s.episodes, 0);
  const parts = ['from the scenario: '];
  advised.forEach((s, i) => parts.push(...(i ? ['; '] : []), ...describeAdvice(s.recommendation)));
  if (explored) parts.push(`${advised.length ? '; ' : ''}explored ${explored} episodes`);
  if (!advised.length && !explored) parts.push('converged');
  return parts;
}

function describeAdvice(advice) {
  if (advice.kind === 'pair') return ['recommended ', actionEl(advice.action), ` at ${advice.state}`];
  return [advice.from ? `recommended via-point ${advice.state} (path from ${advice.from})`
    : `recommended via-point ${advice.state}`];
}

/** Binds the buttons and the keys to `on.undo(t0)` and `on.redo(t0)` (t0: the event's time). */
export function bindTimeline(on) {
  const undo = (t0) => { if (!$('undo').disabled) on.undo(t0); };
  const redo = (t0) => { if (!$('redo').disabled) on.redo(t0); };
  $('undo').addEventListener('click', (e) => undo(e.timeStamp));
  $('redo').addEventListener('click', (e) => redo(e.timeStamp));
  // Ctrl+Z / Cmd+Z undoes; Ctrl+Shift+Z / Cmd+Shift+Z / Ctrl+Y redoes.
  document.addEventListener('keydown', (event) => {
    if (!(event.ctrlKey || event.metaKey) || event.altKey || typing(event.target)) return;
    const key = event.key.toLowerCase();
    if (key === 'z' && !event.shiftKey) { event.preventDefault(); undo(event.timeStamp); }
    else if ((key === 'z' && event.shiftKey) || key === 'y') { event.preventDefault(); redo(event.timeStamp); }
  });
}
