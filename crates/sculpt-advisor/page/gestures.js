// Direct manipulation on the map:
//   click a via-point            → recommend it
//   drag from one to another     → recommend that pair
//   drag on empty space          → pan
//   wheel                        → zoom about the pointer
//   + and -, arrows, 0           → zoom, pan, back to the known region
//   click a free cell (a draft)  → a new via-point there
// and hovering: the inspector and the raised label.

import { $, setAttrs, centre, typing } from './dom.js';
import { state } from './state.js';
import { panBy, resetView, toWorld, zoomAt, zoomBy } from './viewport.js';
import { raiseLabel } from './labels.js';

/** How far (CSS pixels) a press may move and still be a click. */
const CLICK_SLOP = 3;
/** One key press or button: zoom by this factor; arrows pan by this part of the view. */
const ZOOM_STEP = 1.25;
const PAN_STEP = 80;

const viaPointOf = (node) => (node instanceof Element ? node.closest('[data-via-point]') : null)?.dataset.viaPoint ?? null;
const viaPointUnder = (event) => viaPointOf(document.elementFromPoint(event.clientX, event.clientY));

let actions = null;

/**
 * Binds the map's gestures: `on.advise(advice, t0)` (a recommendation),
 * `on.cell(point)` (a click on the background, in cells),
 * `on.inspect(name)` (hover or focus).
 */
export function bindMap(on) {
  actions = on;
  const map = $('map');
  map.addEventListener('pointerdown', onPointerDown);
  map.addEventListener('pointermove', onPointerMove);
  map.addEventListener('pointerup', onPointerUp);
  map.addEventListener('pointercancel', endDrag);
  map.addEventListener('pointerover', (e) => {
    const name = viaPointOf(e.target);
    if (name) { on.inspect(name); raiseLabel(name); }
  });
  map.addEventListener('pointerout', (e) => {
    if (viaPointOf(e.target) && !viaPointOf(e.relatedTarget) && !state.drag) raiseLabel(null);
  });
  map.addEventListener('focusin', (e) => {
    const name = viaPointOf(e.target);
    if (name) { on.inspect(name); raiseLabel(name); }
  });
  map.addEventListener('focusout', () => raiseLabel(null));
  map.addEventListener('keydown', (e) => {
    const name = viaPointOf(e.target);
    if (name && (e.key === 'Enter' || e.key === ' ')) {
      e.preventDefault();
      on.advise({ state: name }, performance.now());
    }
  });
  map.addEventListener('wheel', onWheel, { passive: false });
  document.addEventListener('keydown', onViewKey);
  $('zoom-in').addEventListener('click', () => zoomBy(ZOOM_STEP));
  $('zoom-out').addEventListener('click', () => zoomBy(1 / ZOOM_STEP));
  $('reset-view').addEventListener('click', resetView);
}

function onPointerDown(event) {
  if (event.button !== 0 || !state.index) return;
  const from = viaPointOf(event.target);
  state.drag = { from, x: event.clientX, y: event.clientY, lastX: event.clientX, lastY: event.clientY, moved: false };
  event.preventDefault();
  $('map').setPointerCapture(event.pointerId);
  if (from) state.index.circles.get(from).classList.add('drag-source');
}

/**
 * While dragging from a via-point: the rubber band, snapped onto a target
 * under the pointer. While dragging from elsewhere: the view follows.
 */
function onPointerMove(event) {
  const drag = state.drag;
  if (!drag) return;
  if (Math.hypot(event.clientX - drag.x, event.clientY - drag.y) > CLICK_SLOP) drag.moved = true;
  if (!drag.moved) return;
  if (!drag.from) {
    $('map').classList.add('panning');
    panBy(event.clientX - drag.lastX, event.clientY - drag.lastY);
    drag.lastX = event.clientX;
    drag.lastY = event.clientY;
    return;
  }
  const over = viaPointUnder(event);
  const target = over && over !== drag.from ? over : null;
  if (drag.over !== target) {
    if (drag.over) state.index.circles.get(drag.over).classList.remove('drop-target');
    if (target) state.index.circles.get(target).classList.add('drop-target');
    drag.over = target;
  }
  const [x1, y1] = centre(state.index.viaPoints.get(drag.from).cell);
  const p = toWorld(event.clientX, event.clientY);
  const [x2, y2] = target ? centre(state.index.viaPoints.get(target).cell) : [p.x, p.y];
  setAttrs($('band'), { x1, y1, x2, y2, visibility: 'visible', class: target ? 'over' : '' });
}

/** Ends a gesture: a drag onto another via-point is a pair, a click a state. */
function onPointerUp(event) {
  const drag = state.drag;
  const t0 = event.timeStamp > 0 ? event.timeStamp : performance.now();
  endDrag();
  if (!drag) return;
  const to = viaPointUnder(event);
  if (drag.from && to && to !== drag.from) {
    actions.advise({ pair: [drag.from, to] }, t0);
  } else if (drag.from && !drag.moved) {
    actions.advise({ state: drag.from }, t0);
  } else if (!drag.from && !drag.moved) {
    actions.cell(toWorld(event.clientX, event.clientY));
  }
}

function endDrag() {
  const drag = state.drag;
  state.drag = null;
  $('band')?.setAttribute('visibility', 'hidden');
  $('map').classList.remove('panning');
  if (drag && drag.from && state.index) {
    state.index.circles.get(drag.from)?.classList.remove('drag-source');
    if (drag.over) state.index.circles.get(drag.over)?.classList.remove('drop-target');
  }
}

/** The wheel zooms about the pointer (a notch of 100 pixels: about ×1.2). */
function onWheel(event) {
  event.preventDefault();
  const unit = event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1;
  const factor = Math.exp(-event.deltaY * unit * 0.0018);
  zoomAt(event.clientX, event.clientY, Math.min(2, Math.max(0.5, factor)));
}

/**
 * + and - zoom about the centre, the arrows pan, 0 resets: when nothing
 * else has the focus (or the map pane has it); not while typing, nor with Ctrl,
 * Alt or Cmd (the browser's own zoom).
 */
function onViewKey(event) {
  const t = event.target;
  const here = t === document.body || t === document.documentElement || (t instanceof Element && t.closest('.map-pane'));
  if (!here || event.ctrlKey || event.metaKey || event.altKey || typing(t)) return;
  const step = {
    ArrowLeft: [PAN_STEP, 0], ArrowRight: [-PAN_STEP, 0], ArrowUp: [0, PAN_STEP], ArrowDown: [0, -PAN_STEP],
  }[event.key];
  if (step) {
    event.preventDefault();
    panBy(step[0], step[1]);
  } else if (event.key === '+' || event.key === '=') {
    event.preventDefault();
    zoomBy(ZOOM_STEP);
  } else if (event.key === '-' || event.key === '_') {
    event.preventDefault();
    zoomBy(1 / ZOOM_STEP);
  } else if (event.key === '0') {
    event.preventDefault();
    resetView();
  }
}
