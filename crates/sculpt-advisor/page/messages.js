// Messages next to the map (refusals, with the server's message and hint)
// and the status line.

import { $, appendAll, html } from './dom.js';

/** Shows a refusal: the server's code, message and hint. */
export function showError(error) {
  const box = $('message');
  box.className = 'error';
  box.hidden = false;
  box.replaceChildren();
  appendAll(box, [
    html('strong', { text: error.code ? 'Refused' : 'Error' }), ' ',
    error.code ? html('span', { class: 'code', text: `(${error.code})` }) : null,
    html('p', { class: 'text', text: error.message || String(error) }),
    error.hint ? html('p', { class: 'hint', text: `Hint: ${error.hint}` }) : null,
    html('button', { class: 'close', type: 'button', 'aria-label': 'Dismiss', title: 'Dismiss', text: '×' }),
  ]);
}

export function clearMessage() {
  const box = $('message');
  box.hidden = true;
  box.className = '';
  box.replaceChildren();
}

/** The dismiss button. */
export function bindMessages() {
  $('message').addEventListener('click', (e) => { if (e.target.closest('.close')) clearMessage(); });
}

export function setStatus(text, cls) {
  $('status').replaceChildren(html('span', { class: cls, text }));
}
