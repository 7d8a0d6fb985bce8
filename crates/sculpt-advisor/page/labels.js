// Names on the map that avoid each other.
//
// Labels are sized in screen pixels. Each is placed greedily, in a fixed
// order (the start, the target, named via-points, features, linkage
// via-points; the world's order within each), at the first of eight
// positions around its mark (E, NE, SE, W, NW, SW, N, S) whose box overlaps
// no label already placed: preferably one that also overlaps no other mark
// and lies inside the view, else one inside the view, else any. With none,
// the label is hidden (`.label-hidden`) until its via-point is hovered or
// focused, when it is shown raised on top of the others (`.raised`).
// Placement runs again after every zoom and pan.

import { $, svg, centre } from './dom.js';
import { pixel, viewBox } from './viewport.js';

/** Worlds with more via-points than this label only the start, the target and the hovered one. */
export const LABEL_ALL_UP_TO = 200;
/** The gap between a mark and its label, and the least space between two labels, in CSS pixels. */
const GAP_PX = 3;
const PAD_PX = 1.5;

const labels = {
  items: [],          // {name, kind, el, x, y, w, h, bx, by} (sizes in CSS pixels)
  byName: new Map(),  // via-point name → item
  marks: [],          // {x, y} of every via-point, for the boxes to avoid
  radius: () => 0,    // the marks' radius in cells, at the current view
  all: true,          // every via-point is labelled
  task: '',           // the start and target the order was made for
  raised: null,       // the item shown raised
  world: new Map(),   // the world's via-points by name (labels made on hover)
};

/**
 * Builds the labels of a world (drawn into `#via-point-labels`), measures
 * them and places them. `radius()` gives the marks' radius in cells.
 */
export function buildLabels(world, task, radius) {
  labels.radius = radius;
  labels.all = world.via_points.length <= LABEL_ALL_UP_TO;
  labels.marks = world.via_points.map((v) => centre(v.cell));
  labels.task = taskKey(task);
  labels.raised = null;
  const layer = $('via-point-labels');
  layer.replaceChildren();
  const byName = new Map(world.via_points.map((v) => [v.name, v]));
  labels.world = byName;
  const ordered = [];
  const seen = new Set();
  const add = (v, kind) => {
    if (!v || seen.has(`${kind}:${v.name}`)) return;
    seen.add(`${kind}:${v.name}`);
    ordered.push({ v, kind });
  };
  for (const name of taskNames(task)) add(byName.get(name), 'via-point');
  if (labels.all) {
    for (const v of world.via_points) if (!v.linkage) add(v, 'via-point');
    for (const f of world.features) add(f, 'feature');
    for (const v of world.via_points) if (v.linkage) add(v, 'via-point');
  }
  labels.items = ordered.map(({ v, kind }) => makeItem(v, kind));
  labels.byName = new Map(labels.items.filter((i) => i.kind === 'via-point').map((i) => [i.name, i]));
  layer.append(...labels.items.map((i) => i.el));
  measureItems(labels.items);
  placeLabels();
}

/** After a snapshot: the order follows the task (a crowded world labels its start and target). */
export function labelTask(world, task) {
  if (taskKey(task) === labels.task) return;
  buildLabels(world, task, labels.radius);
}

const taskKey = (task) => taskNames(task).join('\n');
const taskNames = (task) => (task ? [task.start, task.target.kind === 'via_point' ? task.target.name : null]
  .filter(Boolean) : []);

function makeItem(v, kind) {
  const [x, y] = centre(v.cell);
  const linkage = kind === 'via-point' && v.linkage;
  const el = svg('text', {
    class: kind === 'feature' ? 'label feature-label' : linkage ? 'label linkage' : 'label',
    'data-label-for': kind === 'via-point' ? v.name : null,
    'data-feature-label': kind === 'feature' ? v.name : null,
    x, y, text: v.name,
  });
  return { name: v.name, kind, el, x, y, w: 0, h: 0, bx: 0, by: 0 };
}

/** The labels' sizes in CSS pixels (one layout for all of them). */
function measureItems(items) {
  const px = pixel();
  const boxes = items.map((i) => i.el.getBBox());
  items.forEach((i, k) => {
    const b = boxes[k];
    Object.assign(i, { w: b.width / px, h: b.height / px, bx: (b.x - i.x) / px, by: (b.y - i.y) / px });
  });
}

/** Boxes {l, t, r, b} of the eight candidate positions, in cells. */
function candidates(item, r, px) {
  const { x, y } = item;
  const w = item.w * px, h = item.h * px, g = GAP_PX * px;
  const d = r * 0.72 + g * 0.5;
  const at = (l, t) => ({ l, t, r: l + w, b: t + h });
  return [
    at(x + r + g, y - h / 2),      // E
    at(x + d, y - d - h),          // NE
    at(x + d, y + d),              // SE
    at(x - r - g - w, y - h / 2),  // W
    at(x - d - w, y - d - h),      // NW
    at(x - d - w, y + d),          // SW
    at(x - w / 2, y - r - g - h),  // N
    at(x - w / 2, y + r + g),      // S
  ];
}

const overlaps = (a, b, pad) => a.l < b.r + pad && b.l < a.r + pad && a.t < b.b + pad && b.t < a.b + pad;

/** Places every label at the current view (greedy, deterministic). */
export function placeLabels() {
  const px = pixel();
  const r = labels.radius();
  const pad = PAD_PX * px;
  const placed = [];
  const v = viewBox();
  const view = { l: v.x + pad, t: v.y + pad, r: v.x + v.w - pad, b: v.y + v.h - pad };
  const markBoxes = labels.marks.map(([x, y]) => ({ x, y, box: { l: x - r, t: y - r, r: x + r, b: y + r } }));
  // Marks near a label only: a grid of buckets of the largest label's size.
  const cell = Math.max(r * 4, ...labels.items.map((i) => (i.w + i.h) * px), 1);
  const buckets = new Map();
  const key = (gx, gy) => `${gx},${gy}`;
  for (const m of markBoxes) {
    const k = key(Math.floor(m.x / cell), Math.floor(m.y / cell));
    if (!buckets.has(k)) buckets.set(k, []);
    buckets.get(k).push(m);
  }
  const marksNear = (item) => {
    const gx = Math.floor(item.x / cell), gy = Math.floor(item.y / cell);
    const near = [];
    for (let i = -2; i <= 2; i += 1) for (let j = -2; j <= 2; j += 1) near.push(...(buckets.get(key(gx + i, gy + j)) || []));
    return near.filter((m) => m.x !== item.x || m.y !== item.y).map((m) => m.box);
  };
  for (const item of labels.items) {
    const options = candidates(item, item.kind === 'feature' ? r * 0.6 : r, px);
    const marks = marksNear(item);
    const free = options.filter((b) => !placed.some((p) => overlaps(b, p, pad)));
    const inside = free.filter((b) => b.l >= view.l && b.r <= view.r && b.t >= view.t && b.b <= view.b);
    const box = inside.find((b) => !marks.some((m) => overlaps(b, m, 0))) ?? inside[0] ?? free[0] ?? null;
    item.box = box || options[0];
    setPosition(item, item.box, px);
    item.hidden = !box;
    if (box) placed.push(box);
    item.el.classList.toggle('label-hidden', item.hidden && labels.raised !== item);
  }
}

function setPosition(item, box, px) {
  item.el.setAttribute('x', String(box.l - item.bx * px));
  item.el.setAttribute('y', String(box.t - item.by * px));
}

/**
 * Shows a via-point's label raised on top (hovered or focused); in a
 * crowded world one made for it. `null` lowers the raised one.
 */
export function raiseLabel(name) {
  const current = labels.raised;
  if (current && current.name === name) return;
  if (current) {
    current.el.classList.remove('raised');
    current.el.classList.toggle('label-hidden', Boolean(current.hidden));
    if (current.temporary) current.el.remove();
    labels.raised = null;
  }
  if (!name) return;
  let item = labels.byName.get(name);
  const layer = $('via-point-labels');
  if (!item) {
    const v = labels.world.get(name);
    if (!v) return;
    item = makeItem(v, 'via-point');
    item.temporary = true;
    layer.append(item.el);
    measureItems([item]);
    item.box = candidates(item, labels.radius(), pixel())[0];
    setPosition(item, item.box, pixel());
  }
  layer.append(item.el);
  item.el.classList.remove('label-hidden');
  item.el.classList.add('raised');
  labels.raised = item;
}
