// DOM and SVG helpers, and the formatting shared by the panels.

const SVG_NS = 'http://www.w3.org/2000/svg';

/** The element of an id. */
export const $ = (id) => document.getElementById(id);

/** Sets attributes; `text` sets the text content; null/false are skipped. */
export function setAttrs(node, attrs) {
  for (const [key, value] of Object.entries(attrs)) {
    if (value === null || value === undefined || value === false) continue;
    if (key === 'text') node.textContent = String(value);
    else node.setAttribute(key, value === true ? '' : String(value));
  }
  return node;
}

/** Appends nodes and strings; null/false are skipped. */
export function appendAll(node, children) {
  for (const child of [].concat(children)) {
    if (child === null || child === undefined || child === false) continue;
    node.append(child instanceof Node ? child : String(child));
  }
  return node;
}

/** An SVG element. */
export const svg = (tag, attrs = {}, children = []) =>
  appendAll(setAttrs(document.createElementNS(SVG_NS, tag), attrs), children);

/** An HTML element. */
export const html = (tag, attrs = {}, children = []) =>
  appendAll(setAttrs(document.createElement(tag), attrs), children);

/** A number for people: three decimals, or two significant digits when tiny. */
export function fmt(x) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return String(x);
  if (x === 0) return '0';
  return Math.abs(x) >= 1e-3 ? x.toFixed(3) : x.toExponential(1);
}

/** The action a^t as an element: a with t as a superscript. */
export const actionEl = (to) => html('span', { class: 'action' }, ['a', html('sup', { text: to })]);

/** The key of a pair in the lookups and in `data-pair`. */
export const pairKey = (from, to) => `${from},${to}`;

/** A route in words. */
const routeWords = (states) => states.join(' → ');

/** A long route shortened in the middle (the whole goes into a title). */
export const routeShort = (states, max = 9) => (states.length <= max ? routeWords(states)
  : `${routeWords(states.slice(0, 4))} → … (${states.length - 7} more) … → ${routeWords(states.slice(-3))}`);

/** The SVG point of a grid cell's centre, [row, col] → [x, y]. */
export const centre = (cell) => [cell[1] + 0.5, cell[0] + 0.5];

/** A polyline through cell centres as a path's `d`. */
export function pathD(cells) {
  if (cells.length < 2) return '';
  return 'M' + cells.map((c) => `${c[1] + 0.5} ${c[0] + 0.5}`).join('L');
}

/** Whether keys typed at this element are text (inputs keep their keys). */
export function typing(target) {
  const tag = target && target.tagName;
  return tag === 'INPUT' || tag === 'TEXTAREA' || tag === 'SELECT';
}
