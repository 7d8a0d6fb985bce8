// The inspector: the via-point hovered last, V(s) and, per action, Q, P,
// the task reward, the bias, the user reward and its bounds; a
// recommendation held at its bound gets the server's sentence under it.

import { $, actionEl, fmt, html, pairKey } from './dom.js';
import { numbers, state } from './state.js';

/** Shows a via-point in the inspector (hover, focus). */
export function inspect(name) {
  if (state.hovered === name) return;
  if (state.hovered) state.index?.circles.get(state.hovered)?.classList.remove('hovered');
  state.hovered = name;
  state.index?.circles.get(name)?.classList.add('hovered');
  drawInspector();
}

export function drawInspector() {
  const body = $('inspector-body');
  const name = state.hovered;
  const v = name && state.index ? state.index.viaPoints.get(name) : null;
  if (!v) {
    body.replaceChildren(html('p', { class: 'hint', text: 'Hover over a via-point to see V(s) and the numbers of each of its actions.' }));
    return;
  }
  const learnt = numbers().states.get(name);
  body.replaceChildren(inspectorHead(v, learnt));
  if (!state.snapshot.learning) {
    body.append(html('p', { class: 'hint', text: 'No task yet: nothing is learnt.' }));
    return;
  }
  const pairs = numbers().pairsFrom.get(name) || [];
  if (learnt && learnt.goal) body.append(html('p', { class: 'hint', text: 'A goal: the task ends here, so V(s) = 0.' }));
  if (!pairs.length) body.append(html('p', { class: 'hint', text: 'No action is applicable here.' }));
  else body.append(actionTable(pairs, learnt));
}

function inspectorHead(v, learnt) {
  const task = state.snapshot.task;
  const badges = [];
  if (task && task.start === v.name) badges.push(html('span', { class: 'badge start', text: 'start' }));
  if (learnt && learnt.goal) badges.push(html('span', { class: 'badge target', text: 'goal' }));
  if (v.linkage) badges.push(html('span', { class: 'badge linkage', text: `linkage, maps ${v.maps.join(' & ')}` }));
  else badges.push(html('span', { class: 'badge', text: `map ${v.maps.join(', ')}` }));
  return html('div', { class: 'inspector-head' }, [
    html('span', { class: 'name', text: v.name }),
    html('span', { class: 'value' }, learnt ? ['V(s) = ', html('strong', { text: fmt(learnt.v) })] : []),
    learnt && learnt.greedy ? html('span', {}, ['greedy ', actionEl(learnt.greedy)]) : null,
    ...badges,
  ]);
}

/** One row per action: target, Q, P, task reward, bias, user reward, L, U. */
function actionTable(pairs, learnt) {
  const heads = [['action', 'the action a^t (its target t)'], ['Q', 'Q(s, a)'], ['P', 'success probability'],
    ['r_τ', 'task reward'], ['bias', 'recommendations minus discouragements'], ['r_v', 'smoothed user reward'],
    ['L', 'lower bound of r_v'], ['U', 'upper bound of r_v']];
  const rows = [];
  for (const p of pairs) {
    const greedy = learnt && learnt.greedy === p.to;
    const signed = (x) => html('td', { class: x > 0 ? 'positive' : x < 0 ? 'negative' : null, text: fmt(x) });
    rows.push(html('tr', { class: greedy ? 'greedy' : null, 'data-pair': pairKey(p.from, p.to) }, [
      html('td', {}, [actionEl(p.to)]),
      html('td', { text: fmt(p.q) }), html('td', { text: fmt(p.p) }), html('td', { text: fmt(p.task_reward) }),
      html('td', { class: p.bias > 0 ? 'positive' : p.bias < 0 ? 'negative' : null, text: String(p.bias) }),
      signed(p.user_reward), html('td', { text: fmt(p.lower) }), html('td', { text: fmt(p.upper) }),
    ]));
    const held = numbers().neutralised.get(pairKey(p.from, p.to));
    if (held) rows.push(neutralisedRow(held));
  }
  return html('table', { class: 'actions' }, [
    html('thead', {}, [html('tr', {}, heads.map(([h, title]) => html('th', { title, text: h })))]),
    html('tbody', {}, rows),
  ]);
}

/**
 * The row under a recommended pair held at its bound: the server's sentence
 * (the typed cause rendered once, in Rust) and the greedy action that stays,
 * as a link.
 */
function neutralisedRow(held) {
  const greedy = held.greedy ? [' Greedy: ', actionEl(held.greedy), '.'] : [];
  return html('tr', { class: 'neutralised-row' }, [html('td', { colspan: 8 }, [
    html('strong', { text: '⊘ ' }), `${held.text}.`, ...greedy,
  ])]);
}
