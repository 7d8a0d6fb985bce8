// The exploration bar: shown when P is learnt; "Explore N episodes" and
// the progress fed by the session's events.

import { $ } from './dom.js';
import { showError } from './messages.js';

export function drawExplore(snap) {
  $('explore-panel').hidden = !(snap.task && snap.task.probabilities_learnt);
}

export function showProgress(done, of) {
  const bar = $('progress');
  bar.max = Math.max(1, of);
  bar.value = done;
  bar.title = `${done} of ${of} episodes`;
}

/** Binds the button to `run(episodes)` (a promise: the button is disabled meanwhile). */
export function bindExplore(run) {
  $('explore').addEventListener('click', async () => {
    const episodes = Number($('episodes').value);
    if (!Number.isInteger(episodes) || episodes < 1) {
      showError({ code: 'bad_request', message: `episodes = ${$('episodes').value}: expected a whole number ≥ 1` });
      return;
    }
    showProgress(0, episodes);
    $('explore').disabled = true;
    try {
      await run(episodes);
    } finally {
      $('explore').disabled = false;
    }
  });
}
