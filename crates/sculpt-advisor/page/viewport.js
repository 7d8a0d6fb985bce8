// The map's view: which part of the world the SVG shows, zoomed and panned.
//
// The view is a centre and a scale (`px`: cells per CSS pixel); the SVG's
// viewBox is always the element's own aspect, so the viewBox is exactly
// what is visible. It starts on the known region: the bounding box of the
// free cells, the via-points and the features, with a margin (a ROS map is
// mostly unknown space around a small arena). Marks and labels are sized in
// screen pixels (`--px` on #map), so zooming enlarges the world, not them.

import { $ } from './dom.js';

/** The closest zoom: cells per CSS pixel. */
const MIN_PX = 1 / 48;
/** How much further out than the whole world the view may go. */
const OUT_MARGIN = 1.15;

const view = {
  cx: 0, cy: 0, px: 1,   // the centre (cells) and the scale (cells per CSS pixel)
  home: null,            // the known region {x, y, w, h}, where the view starts
  world: null,           // {rows, cols}
  moved: false,          // the person has zoomed or panned since the view was set
  width: 1, height: 1,   // the element's size in CSS pixels
};
const listeners = [];

/** Calls `fn()` after every change of the view (zoom, pan, reset, resize). */
export function onViewChange(fn) {
  listeners.push(fn);
}

/** Cells per CSS pixel at the current view. */
export const pixel = () => view.px;

/** The viewBox as {x, y, w, h}. */
export function viewBox() {
  const w = view.width * view.px;
  const h = view.height * view.px;
  return { x: view.cx - w / 2, y: view.cy - h / 2, w, h };
}

/**
 * The known region of a world: the bounding box of its free cells,
 * via-points and features, with a margin of 6% of its larger side (at
 * least 3 cells) that reaches at most 1.5% past the world's edges, and at
 * least 16 cells a side; the whole world if nothing is free.
 */
export function knownRegion(world) {
  let top = Infinity, bottom = -Infinity, left = Infinity, right = -Infinity;
  world.grid.forEach((row, r) => {
    const first = row.indexOf('.');
    if (first < 0) return;
    top = Math.min(top, r);
    bottom = Math.max(bottom, r);
    left = Math.min(left, first);
    right = Math.max(right, row.lastIndexOf('.'));
  });
  for (const p of [...world.via_points, ...world.features]) {
    top = Math.min(top, p.cell[0]);
    bottom = Math.max(bottom, p.cell[0]);
    left = Math.min(left, p.cell[1]);
    right = Math.max(right, p.cell[1]);
  }
  if (!Number.isFinite(top)) return { x: 0, y: 0, w: world.cols, h: world.rows };
  const margin = Math.max(3, 0.06 * Math.max(right + 1 - left, bottom + 1 - top));
  const edge = Math.max(1, 0.015 * Math.max(world.rows, world.cols));
  let x = Math.max(-edge, left - margin), y = Math.max(-edge, top - margin);
  let w = Math.min(world.cols + edge, right + 1 + margin) - x;
  let h = Math.min(world.rows + edge, bottom + 1 + margin) - y;
  const least = Math.min(16, Math.max(world.rows, world.cols));
  if (w < least) { x -= (least - w) / 2; w = least; }
  if (h < least) { y -= (least - h) / 2; h = least; }
  return { x, y, w, h };
}

/**
 * A world is shown: the view goes to its known region, unless it is the
 * same world's size and the person has moved the view (a draft's world
 * changes with every via-point added: the view stays).
 */
export function setViewWorld(world, sameSession) {
  const keep = sameSession && view.moved && view.world
    && view.world.rows === world.rows && view.world.cols === world.cols;
  view.world = { rows: world.rows, cols: world.cols };
  view.home = knownRegion(world);
  if (!keep) home();
  apply();
}

/** Back to the known region. */
export function resetView() {
  if (!view.world) return;
  home();
  apply();
}

function home() {
  measure();
  const h = view.home;
  view.cx = h.x + h.w / 2;
  view.cy = h.y + h.h / 2;
  view.px = Math.max(h.w / view.width, h.h / view.height);
  view.moved = false;
}

function measure() {
  const rect = $('map').getBoundingClientRect();
  view.width = Math.max(1, rect.width);
  view.height = Math.max(1, rect.height);
}

/** The farthest zoom: the whole world in view, with a margin. */
const maxPx = () => OUT_MARGIN * Math.max(view.world.cols / view.width, view.world.rows / view.height,
  view.home.w / view.width, view.home.h / view.height);

/** Keeps the scale within its limits and the centre over the world. */
function clamp() {
  view.px = Math.min(maxPx(), Math.max(MIN_PX, view.px));
  view.cx = Math.min(view.world.cols, Math.max(0, view.cx));
  view.cy = Math.min(view.world.rows, Math.max(0, view.cy));
}

function apply() {
  if (!view.world) return;
  clamp();
  const map = $('map');
  const b = viewBox();
  map.setAttribute('viewBox', `${b.x} ${b.y} ${b.w} ${b.h}`);
  map.style.setProperty('--px', String(view.px));
  map.dataset.zoom = (maxPx() / OUT_MARGIN / view.px).toFixed(3);
  for (const fn of listeners) fn();
}

/** The world point (cells, x along columns) under a client point. */
export function toWorld(clientX, clientY) {
  const rect = $('map').getBoundingClientRect();
  const b = viewBox();
  return { x: b.x + (clientX - rect.left) * view.px, y: b.y + (clientY - rect.top) * view.px };
}

/** Zooms by `factor` (above 1: closer) keeping the world point under the client point still. */
export function zoomAt(clientX, clientY, factor) {
  if (!view.world) return;
  const p = toWorld(clientX, clientY);
  const before = view.px;
  view.px = Math.min(maxPx(), Math.max(MIN_PX, view.px / factor));
  const f = before / view.px;
  view.cx = p.x + (view.cx - p.x) / f;
  view.cy = p.y + (view.cy - p.y) / f;
  view.moved = true;
  apply();
}

/** Zooms about the centre of the view. */
export function zoomBy(factor) {
  const rect = $('map').getBoundingClientRect();
  zoomAt(rect.left + rect.width / 2, rect.top + rect.height / 2, factor);
}

/** Moves the world with the pointer: `dx`, `dy` in CSS pixels. */
export function panBy(dx, dy) {
  if (!view.world) return;
  view.cx -= dx * view.px;
  view.cy -= dy * view.px;
  view.moved = true;
  apply();
}

/** The view follows the element's size; an unmoved view stays on the known region. */
export function watchSize() {
  const observer = new ResizeObserver(() => {
    const { width, height } = view;
    measure();
    if (!view.world || (Math.abs(width - view.width) < 0.5 && Math.abs(height - view.height) < 0.5)) return;
    if (!view.moved) home();
    apply();
  });
  observer.observe($('map'));
}
