// The map: the world (grid, maps, features, via-points) and what is learnt
// drawn on it (the route, the previous route, a loop, neutralised pairs).
// The page draws its own SVG from the snapshot's WorldView: it is
// interactive (circles are the targets of gestures, the route is redrawn
// on every revision, the view zooms and pans), which sculpt-plot's static
// figures are not.

import { $, svg, centre, pairKey, pathD } from './dom.js';
import { state } from './state.js';
import { pixel, setViewWorld } from './viewport.js';
import { buildLabels, labelTask, placeLabels } from './labels.js';

/** A via-point's radius on screen, in CSS pixels, when the world leaves room for it. */
const RADIUS_PX = 10;
/** The least radius on screen (marks may then touch). */
const MIN_RADIUS_PX = 2.5;

/** A world is shown (at start-up, or when its revision changed). */
export function setWorld(world, revision, task) {
  const sameSession = state.world !== null;
  state.world = world;
  state.worldRevision = revision;
  state.index = indexWorld(world);
  drawWorld(world, task, sameSession);
}

/** Lookups by name, and the largest radius of marks the world leaves room for (cells). */
function indexWorld(world) {
  const spacing = Math.sqrt((world.rows * world.cols) / Math.max(1, world.via_points.length));
  return {
    viaPoints: new Map(world.via_points.map((v) => [v.name, v])),
    pairs: new Map(world.pairs.map((p) => [pairKey(p.from, p.to), p])),
    circles: new Map(),
    cap: Math.min(0.3 * spacing, 0.36 * nearestSpacing(world.via_points)),
    drawnRadius: 0,
    marked: [],
  };
}

/** The via-points' radius in cells at the current view. */
export function radius() {
  const px = pixel();
  const cap = state.index ? state.index.cap : Infinity;
  return Math.max(Math.min(RADIUS_PX * px, cap), MIN_RADIUS_PX * px);
}

/** The median distance from a via-point to its nearest neighbour (bucketed by map-sized tiles). */
function nearestSpacing(points) {
  if (points.length < 2) return Infinity;
  const tile = 25;
  const buckets = new Map();
  const key = (r, c) => `${Math.floor(r / tile)},${Math.floor(c / tile)}`;
  for (const v of points) {
    const k = key(v.cell[0], v.cell[1]);
    if (!buckets.has(k)) buckets.set(k, []);
    buckets.get(k).push(v.cell);
  }
  const nearest = points.map((v) => {
    let best = Infinity;
    const [tr, tc] = [Math.floor(v.cell[0] / tile), Math.floor(v.cell[1] / tile)];
    for (let dr = -1; dr <= 1; dr += 1) {
      for (let dc = -1; dc <= 1; dc += 1) {
        for (const c of buckets.get(`${tr + dr},${tc + dc}`) || []) {
          const d = Math.hypot(c[0] - v.cell[0], c[1] - v.cell[1]);
          if (d > 0 && d < best) best = d;
        }
      }
    }
    return best;
  }).sort((a, b) => a - b);
  return nearest[Math.floor(nearest.length / 2)];
}

/** Rebuilds the whole SVG: layers from the bottom up; then the view and the labels. */
function drawWorld(world, task, sameSession) {
  const map = $('map');
  map.replaceChildren(
    markerDefs(),
    svg('rect', { class: 'free', x: 0, y: 0, width: world.cols, height: world.rows }),
    svg('path', { class: 'obstacles', d: obstaclePath(world.grid), 'shape-rendering': 'crispEdges' }),
    svg('g', { id: 'map-borders' }, world.maps.map(mapBorder)),
    svg('path', { id: 'previous-route', class: 'route-line', d: '' }, [svg('title', { text: 'the previous route' })]),
    svg('path', { id: 'route', class: 'route-line', d: '', 'marker-end': 'url(#arrow)' }),
    svg('path', { id: 'route-loop', class: 'route-line', d: '', 'marker-end': 'url(#arrow-loop)' }),
    svg('g', { id: 'neutralised-layer' }),
    svg('g', { id: 'features' }, world.features.map(featureMark)),
    viaPointLayer(world),
    svg('line', { id: 'band', visibility: 'hidden' }),
  );
  setViewWorld(world, sameSession);
  resizeMarks();
  buildLabels(world, task, radius);
}

/** After a zoom or a pan: marks keep their size on screen, labels are placed again. */
export function viewChanged() {
  if (!state.index || !$('via-point-circles')) return;
  resizeMarks();
  placeLabels();
}

function resizeMarks() {
  const r = radius();
  if (Math.abs(r - state.index.drawnRadius) < 1e-9) return;
  state.index.drawnRadius = r;
  const value = String(r);
  for (const circle of state.index.circles.values()) circle.setAttribute('r', value);
  for (const mark of $('features').children) sizeFeature(mark, r);
  if (state.snapshot && state.snapshot.learning) drawNeutralised(state.snapshot.learning.neutralised);
}

function markerDefs() {
  const arrow = (id, cls) => svg('marker', { id, class: cls, viewBox: '0 0 10 10', refX: 6, refY: 5,
    markerWidth: 3.2, markerHeight: 3.2, orient: 'auto-start-reverse' }, [svg('path', { d: 'M0 0L10 5L0 10z' })]);
  return svg('defs', {}, [arrow('arrow', 'arrow'), arrow('arrow-loop', 'arrow-loop')]);
}

/** Obstacles as one path of merged horizontal runs (fast even at 1000×1000). */
function obstaclePath(grid) {
  const parts = [];
  grid.forEach((row, r) => {
    let c = 0;
    while (c < row.length) {
      if (row[c] !== '#') { c += 1; continue; }
      const c0 = c;
      while (c < row.length && row[c] === '#') c += 1;
      parts.push(`M${c0} ${r}h${c - c0}v1h${c0 - c}z`);
    }
  });
  return parts.join('');
}

const mapBorder = (m) => svg('rect', { class: 'map-border', x: m.origin[1], y: m.origin[0],
  width: m.size[1], height: m.size[0] }, [svg('title', { text: `map ${m.index}` })]);

function featureMark(f) {
  const [x, y] = centre(f.cell);
  return svg('g', { class: 'feature-mark', 'data-feature': f.name, 'data-x': x, 'data-y': y }, [
    svg('title', { text: `feature ${f.name}` }),
    svg('rect', { class: 'feature', transform: `rotate(45 ${x} ${y})` }),
  ]);
}

function sizeFeature(mark, r) {
  const x = Number(mark.dataset.x), y = Number(mark.dataset.y), s = r * 0.8;
  const rect = mark.querySelector('rect');
  for (const [k, v] of [['x', x - s / 2], ['y', y - s / 2], ['width', s], ['height', s]]) rect.setAttribute(k, String(v));
}

/** Circles (the targets of pointer gestures), then their names on top. */
function viaPointLayer(world) {
  const { circles } = state.index;
  const dots = svg('g', { id: 'via-point-circles' });
  for (const v of world.via_points) {
    const [x, y] = centre(v.cell);
    const circle = svg('circle', {
      class: v.linkage ? 'via-point linkage' : 'via-point', cx: x, cy: y, r: 1,
      'data-via-point': v.name, tabindex: 0, role: 'button', 'aria-label': `via-point ${v.name}`,
    }, [svg('title', { text: `${v.name}${v.linkage ? ' (linkage)' : ''}: click to recommend it, drag to another via-point to recommend that pair` })]);
    circles.set(v.name, circle);
    dots.append(circle);
  }
  return svg('g', { id: 'via-points' }, [dots, svg('g', { id: 'via-point-labels' })]);
}

/** Marks the start, the target and the goals on the via-point circles. */
export function drawTask(snap) {
  const { circles } = state.index;
  for (const circle of state.index.marked) circle.classList.remove('start', 'target', 'goal', 'on-route');
  const marks = [];
  const mark = (name, cls) => {
    const circle = circles.get(name);
    if (circle) { circle.classList.add(cls); marks.push(circle); }
  };
  if (snap.task) {
    mark(snap.task.start, 'start');
    if (snap.task.target.kind === 'via_point') mark(snap.task.target.name, 'target');
  }
  if (snap.learning) {
    for (const goal of snap.learning.goals) mark(goal, 'goal');
    for (const name of snap.learning.route.states) mark(name, 'on-route');
  }
  state.index.marked = marks;
  labelTask(state.world, snap.task);
}

/** The route, the previous route and the neutralised pairs of a snapshot. */
export function drawLearning(snap) {
  const learning = snap.learning;
  const route = $('route');
  const previous = $('previous-route');
  if (!learning) {
    for (const el of [route, previous, $('route-loop')]) el.setAttribute('d', '');
    route.dataset.states = '';
    route.dataset.revision = String(snap.revision);
    $('neutralised-layer').replaceChildren();
    return;
  }
  const paths = routePaths(learning.route);
  route.setAttribute('d', paths.route);
  $('route-loop').setAttribute('d', paths.loop);
  route.dataset.states = learning.route.states.join(',');
  route.dataset.end = learning.route.end.kind;
  route.dataset.revision = String(snap.revision);
  const before = learning.previous_route;
  previous.setAttribute('d', before ? routePaths(before).route : '');
  previous.dataset.states = before ? before.states.join(',') : '';
  drawNeutralised(learning.neutralised);
}

/** The cells along consecutive states: the controllers' paths, concatenated. */
function cellsAlong(states) {
  const cells = [];
  for (let i = 0; i + 1 < states.length; i += 1) {
    const pair = state.index.pairs.get(pairKey(states[i], states[i + 1]));
    const segment = pair ? pair.cells : [states[i], states[i + 1]].map((n) => state.index.viaPoints.get(n).cell);
    cells.push(...(cells.length ? segment.slice(1) : segment));
  }
  return cells;
}

/** The route's path, and its loop (from the state it returns to) drawn apart. */
function routePaths(route) {
  const states = route.states.slice();
  let loop = [];
  if (route.end.kind === 'loop') {
    if (states[states.length - 1] !== route.end.at) states.push(route.end.at);
    loop = states.slice(states.indexOf(route.end.at));
  }
  return { route: pathD(cellsAlong(states)), loop: pathD(cellsAlong(loop)) };
}

/** The route after a chunk of exploration, before the step's snapshot. */
export function drawExploringRoute(route) {
  const paths = routePaths(route);
  const drawn = $('route');
  drawn.setAttribute('d', paths.route);
  $('route-loop').setAttribute('d', paths.loop);
  drawn.dataset.exploring = route.states.join(',');
}

/** Recommended pairs held at the bound: a dashed start of their path and a ⊘. */
function drawNeutralised(list) {
  const layer = $('neutralised-layer');
  layer.replaceChildren();
  const r = radius() * 0.75;
  for (const n of list) {
    const pair = state.index.pairs.get(pairKey(n.state, n.action));
    const cells = pair ? pair.cells : [n.state, n.action].map((name) => state.index.viaPoints.get(name).cell);
    const part = cells.length > 2 ? cells.slice(0, Math.max(2, Math.ceil(cells.length * 0.45))) : cells;
    const end = part[part.length - 1];
    const [x, y] = pair && cells.length > 2 ? centre(end)
      : [(centre(part[0])[0] + centre(end)[0]) / 2, (centre(part[0])[1] + centre(end)[1]) / 2];
    const d = r * 0.7;
    layer.append(svg('g', { class: 'neutralised', 'data-pair': pairKey(n.state, n.action) }, [
      svg('title', { text: `(${n.state}, a^${n.action}) ${n.text}` }),
      svg('path', { class: 'neutralised-line', d: pathD(part) }),
      svg('g', { class: 'neutralised-mark' }, [
        svg('circle', { cx: x, cy: y, r }),
        svg('line', { x1: x - d, y1: y + d, x2: x + d, y2: y - d }),
      ]),
    ]));
  }
}
