// sculpt advisor: the page of the browser advisor.
//
// Plain JavaScript, no framework, no build step, nothing fetched from
// outside. It draws a session's Snapshot (crates/sculpt-session/src/view.rs)
// as SVG and turns direct manipulation into advice:
//   click a via-point            → POST …/advice {"state": NAME}
//   drag from one to another     → POST …/advice {"pair": [FROM, TO]}
// Sections:
//   1. Utilities: DOM and SVG elements, formatting, the API client
//   2. State and start-up
//   3. Applying snapshots (in revision order, refetching the world)
//   4. Drawing the world: grid, maps, features, via-points
//   5. Drawing what is learnt: route, previous route, loop, neutralised pairs
//   6. Advice by direct manipulation, and the latency record
//   7. The inspector
//   8. The timeline, undo and redo
//   9. The curves (Figures 5 and 6)
//  10. Exploration and live events (SSE)
//  11. Drafts: adding via-points, choosing the task
//  12. Messages, status, save and load
(() => {
  'use strict';

  // ---------------------------------------------------------------------
  // 1. Utilities
  // ---------------------------------------------------------------------

  const SVG_NS = 'http://www.w3.org/2000/svg';
  const $ = (id) => document.getElementById(id);

  /** Sets attributes; `text` sets the text content; null/false are skipped. */
  function setAttrs(node, attrs) {
    for (const [key, value] of Object.entries(attrs)) {
      if (value === null || value === undefined || value === false) continue;
      if (key === 'text') node.textContent = String(value);
      else node.setAttribute(key, value === true ? '' : String(value));
    }
    return node;
  }

  function appendAll(node, children) {
    for (const child of [].concat(children)) {
      if (child === null || child === undefined || child === false) continue;
      node.append(child instanceof Node ? child : String(child));
    }
    return node;
  }

  const svg = (tag, attrs = {}, children = []) =>
    appendAll(setAttrs(document.createElementNS(SVG_NS, tag), attrs), children);
  const html = (tag, attrs = {}, children = []) =>
    appendAll(setAttrs(document.createElement(tag), attrs), children);

  /** A number for people: three decimals, or two significant digits when tiny. */
  function fmt(x) {
    if (typeof x !== 'number' || !Number.isFinite(x)) return String(x);
    if (x === 0) return '0';
    return Math.abs(x) >= 1e-3 ? x.toFixed(3) : x.toExponential(1);
  }

  /** The action a^t as an element: a with t as a superscript. */
  const actionEl = (to) => html('span', { class: 'action' }, ['a', html('sup', { text: to })]);
  const pairKey = (from, to) => `${from},${to}`;
  const routeWords = (states) => states.join(' → ');
  /** A long route shortened in the middle (the whole goes into a title). */
  const routeShort = (states, max = 9) => (states.length <= max ? routeWords(states)
    : `${routeWords(states.slice(0, 4))} → … (${states.length - 7} more) … → ${routeWords(states.slice(-3))}`);
  /** The SVG point of a grid cell's centre, [row, col] → [x, y]. */
  const centre = (cell) => [cell[1] + 0.5, cell[0] + 0.5];

  /** A polyline through cell centres as a path's `d`. */
  function pathD(cells) {
    if (cells.length < 2) return '';
    return 'M' + cells.map((c) => `${c[1] + 0.5} ${c[0] + 0.5}`).join('L');
  }

  /** A refusal of the server: `{"error": {code, message, hint}}`. */
  class ApiError extends Error {
    constructor(status, body) {
      const error = (body && body.error) || {};
      super(error.message || `the server answered ${status}`);
      this.status = status;
      this.code = error.code || `http_${status}`;
      this.hint = error.hint || null;
    }
  }

  /** One request. A string body is sent as text (RON), anything else as JSON. */
  async function api(method, path, body) {
    const init = { method, headers: {} };
    if (typeof body === 'string') {
      init.body = body;
      init.headers['Content-Type'] = 'text/plain; charset=utf-8';
    } else if (body !== undefined) {
      init.body = JSON.stringify(body);
      init.headers['Content-Type'] = 'application/json';
    }
    let response;
    try {
      response = await fetch(path, init);
    } catch (_) {
      throw new ApiError(0, { error: { code: 'network', message: 'the advisor server cannot be reached',
        hint: 'is sculpt-advisor still running?' } });
    }
    const text = await response.text();
    let data = null;
    try { data = text ? JSON.parse(text) : null; } catch (_) { data = null; }
    if (!response.ok) throw new ApiError(response.status, data);
    return data;
  }

  // ---------------------------------------------------------------------
  // 2. State and start-up
  // ---------------------------------------------------------------------

  const state = {
    id: null,             // the session's id
    snapshot: null,       // the snapshot drawn last
    revision: -1,         // its revision
    world: null,          // the WorldView, kept from the first load
    worldRevision: null,  // the revision it was fetched at
    index: null,          // lookups over the world (indexWorld)
    numbers: null,        // lookups over the learning view, built on demand
    hovered: null,        // the via-point in the inspector
    drag: null,           // the pointer gesture in progress
    drawn: null,          // {revision, at}: when the last redraw ended
    busy: false,          // a command is in flight
    events: null,         // the EventSource
    queue: Promise.resolve(), // snapshots are applied one after another
  };

  const sessionPath = (suffix = '') => `/api/sessions/${encodeURIComponent(state.id)}${suffix}`;

  async function start() {
    bindMap();
    bindControls();
    const id = new URLSearchParams(location.search).get('session');
    try {
      if (id) {
        state.id = id;
        await openSession(id, await api('GET', sessionPath()));
      } else {
        const created = await api('POST', '/api/sessions', { bundled: 'paper' });
        await openSession(created.id, created.snapshot);
      }
    } catch (error) {
      showError(error);
      setStatus('not connected', 'offline');
    }
  }

  /** Switches the page to a session (at start-up, or after loading a file). */
  async function openSession(id, snapshot) {
    if (state.events) state.events.close();
    Object.assign(state, { id, snapshot: null, revision: -1, world: null, worldRevision: null,
      index: null, numbers: null, hovered: null, drag: null });
    const url = new URL(location.href);
    url.searchParams.set('session', id);
    history.replaceState(null, '', url);
    await enqueue(snapshot, 'load');
    subscribe();
  }

  // ---------------------------------------------------------------------
  // 3. Applying snapshots
  // ---------------------------------------------------------------------

  /** Applies a snapshot after those already queued; resolves once drawn. */
  function enqueue(snapshot, source) {
    // A snapshot of the session shown when it was queued: one still queued
    // from a session the page has left is dropped.
    const id = state.id;
    const run = state.queue.then(() => (state.id === id ? applySnapshot(snapshot, source) : false));
    state.queue = run.catch(() => {});
    return run;
  }

  /** Draws a snapshot newer than the one shown; refetches the world when it changed. */
  async function applySnapshot(snapshot, source) {
    if (snapshot.revision <= state.revision) return false;
    let snap = snapshot;
    if (snap.world_revision !== state.worldRevision) {
      if (!snap.world) {
        const full = await api('GET', sessionPath());
        snap = full.revision >= snap.revision ? full : { ...snap, world: full.world };
        if (snap.revision <= state.revision) return false;
      }
      setWorld(snap.world, snap.world_revision);
    }
    state.revision = snap.revision;
    state.snapshot = { ...snap, world: null };
    state.numbers = null;
    drawSnapshot(state.snapshot);
    state.drawn = { revision: snap.revision, at: performance.now() };
    document.body.dataset.revision = String(snap.revision);
    document.body.dataset.source = source;
    return true;
  }

  function drawSnapshot(snap) {
    drawHeader(snap);
    drawTask(snap);
    drawLearning(snap);
    drawInspector();
    drawTimeline(snap.timeline);
    drawCurves(snap.learning);
    drawModePanels(snap);
  }

  // ---------------------------------------------------------------------
  // 4. Drawing the world
  // ---------------------------------------------------------------------

  function setWorld(world, revision) {
    state.world = world;
    state.worldRevision = revision;
    state.index = indexWorld(world);
    drawWorld(world);
  }

  /** Lookups by name, and the sizes of marks for this world's scale. */
  function indexWorld(world) {
    const scale = Math.max(world.rows, world.cols) / 100;
    const spacing = Math.sqrt((world.rows * world.cols) / Math.max(1, world.via_points.length));
    return {
      viaPoints: new Map(world.via_points.map((v) => [v.name, v])),
      pairs: new Map(world.pairs.map((p) => [pairKey(p.from, p.to), p])),
      circles: new Map(),
      scale,
      radius: Math.max(0.6, Math.min(1.6 * scale, 0.3 * spacing, 0.36 * nearestSpacing(world.via_points))),
      labelled: world.via_points.length <= 200,
      marked: [],
    };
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

  /** Rebuilds the whole SVG: layers from the bottom up. */
  function drawWorld(world) {
    const map = $('map');
    map.replaceChildren();
    map.setAttribute('viewBox', `0 0 ${world.cols} ${world.rows}`);
    map.style.setProperty('--u', String(state.index.scale));
    map.append(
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
    const s = state.index.radius * 0.8;
    return svg('g', { class: 'feature-mark', 'data-feature': f.name }, [
      svg('title', { text: `feature ${f.name}` }),
      svg('rect', { class: 'feature', x: x - s / 2, y: y - s / 2, width: s, height: s, transform: `rotate(45 ${x} ${y})` }),
      state.index.labelled ? svg('text', { class: 'label feature-label', x: x + s, y: y + s * 1.6, text: f.name }) : null,
    ]);
  }

  /** Circles (the targets of pointer gestures), then their names on top. */
  function viaPointLayer(world) {
    const { radius: r, circles, labelled } = state.index;
    const dots = svg('g', { id: 'via-point-circles' });
    const labels = svg('g', { id: 'via-point-labels' });
    for (const v of world.via_points) {
      const [x, y] = centre(v.cell);
      const circle = svg('circle', {
        class: v.linkage ? 'via-point linkage' : 'via-point', cx: x, cy: y, r,
        'data-via-point': v.name, tabindex: 0, role: 'button', 'aria-label': `via-point ${v.name}`,
      }, [svg('title', { text: `${v.name}${v.linkage ? ' (linkage)' : ''}: click to recommend it, drag to another via-point to recommend that pair` })]);
      circles.set(v.name, circle);
      dots.append(circle);
      if (labelled) labels.append(viaPointLabel(v, x, y, r, world.cols));
    }
    return svg('g', { id: 'via-points' }, [dots, labels]);
  }

  function viaPointLabel(v, x, y, r, cols) {
    const right = x < cols * 0.82;
    return svg('text', {
      class: v.linkage ? 'label linkage' : 'label', x: right ? x + r * 1.35 : x - r * 1.35, y: y - r * 0.9,
      'text-anchor': right ? 'start' : 'end', text: v.name,
    });
  }

  // ---------------------------------------------------------------------
  // 5. Drawing what is learnt
  // ---------------------------------------------------------------------

  /** Marks the start, the target and the goals on the via-point circles. */
  function drawTask(snap) {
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
    if (!state.index.labelled) labelTask(snap.task);
  }

  /** In a world too crowded for every name: the start's and the target's only. */
  function labelTask(task) {
    const layer = $('via-point-labels');
    layer.replaceChildren();
    if (!task) return;
    const names = [task.start, task.target.kind === 'via_point' ? task.target.name : null];
    for (const name of names) {
      const v = name && state.index.viaPoints.get(name);
      if (!v) continue;
      const [x, y] = centre(v.cell);
      layer.append(viaPointLabel(v, x, y, state.index.radius, state.world.cols));
    }
  }

  function drawLearning(snap) {
    const learning = snap.learning;
    const route = $('route');
    const previous = $('previous-route');
    if (!learning) {
      for (const el of [route, previous, $('route-loop')]) el.setAttribute('d', '');
      route.dataset.states = '';
      route.dataset.revision = String(snap.revision);
      $('neutralised-layer').replaceChildren();
      drawRouteSummary(snap);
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
    drawRouteSummary(snap);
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

  /** Recommended pairs held at the bound: a dashed start of their path and a ⊘. */
  function drawNeutralised(list) {
    const layer = $('neutralised-layer');
    layer.replaceChildren();
    const r = state.index.radius * 0.75;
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

  /** The line above the map: the route in words and how it ends. */
  function drawRouteSummary(snap) {
    const box = $('route-summary');
    const learning = snap.learning;
    if (!learning) {
      box.replaceChildren(html('span', { class: 'states', text: 'No task yet' }),
        html('span', { class: 'meta', text: 'add via-points, then choose a start and a target' }));
      return;
    }
    const end = learning.route.end;
    const endText = end.kind === 'goal' ? 'reaches the target'
      : end.kind === 'loop' ? `loops: it comes back to ${end.at}` : 'stops at a dead end';
    box.replaceChildren(
      html('span', { text: 'Route' }),
      html('span', { class: 'states', title: routeWords(learning.route.states), text: routeShort(learning.route.states) }),
      html('span', { class: `end ${end.kind}`, text: endText }),
      html('span', { class: 'meta', text: `${learning.sweeps} sweeps${learning.converged ? ', converged' : ', not converged'}` +
        (learning.executions ? `, ${learning.executions} executions` : '') }),
    );
  }

  // ---------------------------------------------------------------------
  // 6. Advice by direct manipulation
  // ---------------------------------------------------------------------

  const viaPointOf = (node) => (node instanceof Element ? node.closest('[data-via-point]') : null)?.dataset.viaPoint ?? null;
  const viaPointUnder = (event) => viaPointOf(document.elementFromPoint(event.clientX, event.clientY));

  /** The SVG (cell) coordinates of a pointer event. */
  function svgPoint(event) {
    const matrix = $('map').getScreenCTM();
    if (!matrix) return { x: 0, y: 0 };
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(matrix.inverse());
    return { x: p.x, y: p.y };
  }

  function bindMap() {
    const map = $('map');
    map.addEventListener('pointerdown', onPointerDown);
    map.addEventListener('pointermove', onPointerMove);
    map.addEventListener('pointerup', onPointerUp);
    map.addEventListener('pointercancel', endDrag);
    map.addEventListener('pointerover', (e) => { const name = viaPointOf(e.target); if (name) inspect(name); });
    map.addEventListener('focusin', (e) => { const name = viaPointOf(e.target); if (name) inspect(name); });
    map.addEventListener('keydown', (e) => {
      const name = viaPointOf(e.target);
      if (name && (e.key === 'Enter' || e.key === ' ')) {
        e.preventDefault();
        advise({ state: name }, performance.now());
      }
    });
  }

  function onPointerDown(event) {
    if (event.button !== 0 || !state.index) return;
    const from = viaPointOf(event.target);
    state.drag = { from, x: event.clientX, y: event.clientY, moved: false };
    if (from) {
      event.preventDefault();
      $('map').setPointerCapture(event.pointerId);
      state.index.circles.get(from).classList.add('drag-source');
    }
  }

  /** While dragging from a via-point: the rubber band, snapped onto a target under the pointer. */
  function onPointerMove(event) {
    const drag = state.drag;
    if (!drag || !drag.from) return;
    if (Math.hypot(event.clientX - drag.x, event.clientY - drag.y) > 3) drag.moved = true;
    if (!drag.moved) return;
    const over = viaPointUnder(event);
    const target = over && over !== drag.from ? over : null;
    if (drag.over !== target) {
      if (drag.over) state.index.circles.get(drag.over).classList.remove('drop-target');
      if (target) state.index.circles.get(target).classList.add('drop-target');
      drag.over = target;
    }
    const [x1, y1] = centre(state.index.viaPoints.get(drag.from).cell);
    const [x2, y2] = target ? centre(state.index.viaPoints.get(target).cell) : [svgPoint(event).x, svgPoint(event).y];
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
      advise({ pair: [drag.from, to] }, t0);
    } else if (drag.from && !drag.moved) {
      advise({ state: drag.from }, t0);
    } else if (!drag.from && !drag.moved) {
      clickCell(svgPoint(event));
    }
  }

  function endDrag() {
    const drag = state.drag;
    state.drag = null;
    $('band')?.setAttribute('visibility', 'hidden');
    if (drag && drag.from && state.index) {
      state.index.circles.get(drag.from)?.classList.remove('drag-source');
      if (drag.over) state.index.circles.get(drag.over)?.classList.remove('drop-target');
    }
  }

  function advise(advice, t0) {
    if (!state.snapshot) return;
    if (!state.snapshot.task) {
      showError({ code: 'no_task', message: 'there is no task yet: choose a start and a target first',
        hint: 'use the selectors of “Lay out the world”' });
      return;
    }
    return command('/advice', advice, t0);
  }

  /**
   * Posts a command of the session (`?world=false`: the world is kept), draws
   * the snapshot it answers, and records the time from the gesture `t0` to the
   * end of the redraw in `document.body.dataset.lastLatencyMs` (the redraw of
   * that revision, which the event stream may have brought first).
   */
  async function command(suffix, body, t0) {
    if (state.busy) {
      setStatus('busy: wait for the last request', 'offline');
      return;
    }
    setBusy(true);
    const sent = performance.now();
    try {
      const snap = await api('POST', sessionPath(`${suffix}?world=false`), body);
      const answered = performance.now();
      clearMessage();
      await enqueue(snap, 'response');
      if (t0 !== undefined) {
        const drawnAt = state.drawn && state.drawn.revision === snap.revision ? state.drawn.at : performance.now();
        const data = document.body.dataset;
        data.lastLatencyMs = (Math.min(drawnAt, performance.now()) - t0).toFixed(1);
        data.lastRequestMs = (answered - sent).toFixed(1);
        data.latencyRevision = String(snap.revision);
      }
    } catch (error) {
      showError(error);
    } finally {
      setBusy(false);
    }
  }

  function setBusy(busy) {
    state.busy = busy;
    document.body.classList.toggle('busy', busy);
    document.body.dataset.busy = String(busy);
    if (state.snapshot) drawTimelineButtons(state.snapshot.timeline);
  }

  // ---------------------------------------------------------------------
  // 7. The inspector
  // ---------------------------------------------------------------------

  /** Lookups over the current learning view, built when first needed. */
  function numbers() {
    if (state.numbers) return state.numbers;
    const learning = state.snapshot && state.snapshot.learning;
    const n = { states: new Map(), pairsFrom: new Map(), neutralised: new Map() };
    if (learning) {
      for (const s of learning.states) n.states.set(s.name, s);
      for (const p of learning.pairs) {
        if (!n.pairsFrom.has(p.from)) n.pairsFrom.set(p.from, []);
        n.pairsFrom.get(p.from).push(p);
      }
      for (const x of learning.neutralised) n.neutralised.set(pairKey(x.state, x.action), x);
    }
    state.numbers = n;
    return n;
  }

  function inspect(name) {
    if (state.hovered === name) return;
    if (state.hovered) state.index?.circles.get(state.hovered)?.classList.remove('hovered');
    state.hovered = name;
    state.index?.circles.get(name)?.classList.add('hovered');
    drawInspector();
  }

  function drawInspector() {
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

  // ---------------------------------------------------------------------
  // 8. The timeline, undo and redo
  // ---------------------------------------------------------------------

  function drawTimelineButtons(timeline) {
    $('undo').disabled = state.busy || !timeline.can_undo;
    $('redo').disabled = state.busy || timeline.redo.length === 0;
  }

  function drawTimeline(timeline) {
    drawTimelineButtons(timeline);
    const items = timeline.steps.map((step, i) => stepItem(step, i === timeline.steps.length - 1 ? 'current' : null));
    if (!items.length) items.push(html('li', { class: 'undone-head', text: 'No steps yet: choose a start and a target first.' }));
    if (timeline.redo.length) {
      items.push(html('li', { class: 'undone-head', text: 'Undone (Redo gives them again):' }));
      for (const step of timeline.redo) items.push(stepItem(step, 'undone'));
    }
    const list = $('timeline-steps');
    list.replaceChildren(...items);
    list.scrollTop = list.scrollHeight;
  }

  function stepItem(step, cls) {
    return html('li', { class: cls }, [
      html('span', { class: 'label', text: step.label }),
      html('span', { class: 'words' }, describeAction(step.action)),
      step.route ? html('span', { class: 'route', title: routeWords(step.route.states), text: `→ ${routeShort(step.route.states)}` +
        (step.route.end.kind === 'loop' ? ` (loops back to ${step.route.end.at})` : '') }) : null,
    ]);
  }

  /** A step in words (text and elements). */
  function describeAction(action) {
    switch (action.kind) {
      case 'start': return ['learning from the start'];
      case 'advice': return describeAdvice(action.advice);
      case 'explore': return [`explored ${action.episodes} episodes`];
      default: return [action.kind];
    }
  }

  function describeAdvice(advice) {
    if (advice.kind === 'pair') return ['recommended ', actionEl(advice.action), ` at ${advice.state}`];
    return [advice.from ? `recommended via-point ${advice.state} (path from ${advice.from})`
      : `recommended via-point ${advice.state}`];
  }

  function undo(t0) { if (!$('undo').disabled) command('/undo', undefined, t0); }
  function redo(t0) { if (!$('redo').disabled) command('/redo', undefined, t0); }

  /** Ctrl+Z / Cmd+Z undoes; Ctrl+Shift+Z / Cmd+Shift+Z / Ctrl+Y redoes. */
  function onKey(event) {
    if (!(event.ctrlKey || event.metaKey) || event.altKey) return;
    const tag = event.target && event.target.tagName;
    if (tag === 'INPUT' || tag === 'TEXTAREA' || tag === 'SELECT') return;
    const key = event.key.toLowerCase();
    if (key === 'z' && !event.shiftKey) { event.preventDefault(); undo(event.timeStamp); }
    else if ((key === 'z' && event.shiftKey) || key === 'y') { event.preventDefault(); redo(event.timeStamp); }
  }

  // ---------------------------------------------------------------------
  // 9. The curves (Figures 5 and 6)
  // ---------------------------------------------------------------------

  const PALETTE = ['#0969da', '#cf222e', '#1a7f37', '#bf8700', '#8250df', '#bf3989', '#1b7c83', '#57606a'];

  function drawCurves(learning) {
    const curves = learning ? learning.curves : [];
    drawChart($('chart-rv'), curves, (c) => c.user_reward, 'r_v');
    drawChart($('chart-q'), curves, (c) => c.q, 'Q');
    $('curve-legend').replaceChildren(...curves.map((c, i) => html('li', {}, [
      html('span', { class: 'swatch', style: `background:${PALETTE[i % PALETTE.length]}` }),
      `${c.from}, `, actionEl(c.to),
    ])));
  }

  /** A line chart of one quantity of every curve against the sweep. */
  function drawChart(el, curves, valuesOf, name) {
    const W = 300, H = 150, m = { l: 44, r: 8, t: 18, b: 24 };
    el.setAttribute('viewBox', `0 0 ${W} ${H}`);
    el.replaceChildren();
    const points = curves.flatMap((c) => c.sweeps.map((s, i) => [s, valuesOf(c)[i]]));
    if (!points.length) {
      el.append(svg('text', { class: 'empty', x: W / 2, y: H / 2, 'text-anchor': 'middle',
        text: 'No advice yet: each advised pair’s curve grows here.' }));
      return;
    }
    const [x0, x1] = extent(points.map((p) => p[0]), 1);
    const [y0, y1] = extent(points.map((p) => p[1]), 0.05);
    const sx = (x) => m.l + ((x - x0) / (x1 - x0)) * (W - m.l - m.r);
    const sy = (y) => H - m.b - ((y - y0) / (y1 - y0)) * (H - m.t - m.b);
    for (const t of niceTicks(y0, y1, 4)) {
      el.append(svg('line', { class: t === 0 ? 'zero' : 'grid', x1: m.l, x2: W - m.r, y1: sy(t), y2: sy(t) }),
        svg('text', { x: m.l - 5, y: sy(t) + 3.5, 'text-anchor': 'end', text: fmtTick(t) }));
    }
    for (const t of niceTicks(x0, x1, 5)) {
      el.append(svg('text', { x: sx(t), y: H - m.b + 14, 'text-anchor': 'middle', text: fmtTick(t) }));
    }
    el.append(svg('line', { class: 'axis', x1: m.l, x2: W - m.r, y1: H - m.b, y2: H - m.b }),
      svg('line', { class: 'axis', x1: m.l, x2: m.l, y1: m.t, y2: H - m.b }),
      svg('text', { x: W - m.r, y: H - 2, 'text-anchor': 'end', text: 'sweep' }),
      svg('text', { class: 'axis-name', x: m.l, y: 11, 'text-anchor': 'middle', text: name }));
    curves.forEach((c, i) => {
      const values = valuesOf(c);
      const step = Math.max(1, Math.floor(c.sweeps.length / 400));
      const pts = c.sweeps.filter((_, k) => k % step === 0 || k === c.sweeps.length - 1)
        .map((s) => `${sx(s).toFixed(1)},${sy(values[c.sweeps.indexOf(s)]).toFixed(1)}`);
      el.append(svg('polyline', { class: 'series', points: pts.join(' '), stroke: PALETTE[i % PALETTE.length] },
        [svg('title', { text: `${c.from}, a^${c.to}` })]));
    });
  }

  /** [min, max] padded by `pad` of the range (or ±pad around a single value). */
  function extent(values, pad) {
    let lo = Math.min(...values), hi = Math.max(...values);
    if (hi - lo < 1e-12) { lo -= pad || 1; hi += pad || 1; return [lo, hi]; }
    const p = (hi - lo) * (pad < 1 ? pad : 0);
    return [lo - p, hi + p];
  }

  function niceTicks(lo, hi, count) {
    const raw = (hi - lo) / count;
    const p = 10 ** Math.floor(Math.log10(raw));
    const f = raw / p;
    const step = (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * p;
    const ticks = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return ticks;
  }

  const fmtTick = (t) => (Math.abs(t) >= 1000 || Number.isInteger(t) ? String(Math.round(t)) : String(+t.toPrecision(3)));

  // ---------------------------------------------------------------------
  // 10. Exploration and live events (SSE)
  // ---------------------------------------------------------------------

  /** Other tools may drive the same session: redraw on every newer revision. */
  function subscribe() {
    const events = new EventSource(sessionPath('/events'));
    state.events = events;
    const parse = (e) => { try { return JSON.parse(e.data); } catch (_) { return null; } };
    events.addEventListener('snapshot', (e) => {
      const snap = parse(e);
      if (snap) enqueue(snap, 'event').catch(showError);
    });
    events.addEventListener('progress', (e) => {
      const p = parse(e);
      if (!p) return;
      showProgress(p.done, p.of);
      if (p.route && state.world) drawExploringRoute(p.route);
    });
    events.onopen = () => {
      drawHeader(state.snapshot);
      // Changes made before the stream (re)opened are not in it: fetch the
      // state once (only a newer revision is drawn).
      const id = state.id;
      api('GET', sessionPath('?world=false'))
        .then((snap) => { if (state.id === id) return enqueue(snap, 'event'); })
        .catch(showError);
    };
    events.onerror = () => drawHeader(state.snapshot);
  }

  /** The route after a chunk of exploration, before the step's snapshot. */
  function drawExploringRoute(route) {
    const paths = routePaths(route);
    const drawn = $('route');
    drawn.setAttribute('d', paths.route);
    $('route-loop').setAttribute('d', paths.loop);
    drawn.dataset.exploring = route.states.join(',');
  }

  async function explore() {
    const episodes = Number($('episodes').value);
    if (!Number.isInteger(episodes) || episodes < 1) {
      showError({ code: 'bad_request', message: `episodes = ${$('episodes').value}: expected a whole number ≥ 1` });
      return;
    }
    showProgress(0, episodes);
    $('explore').disabled = true;
    try {
      await command('/explore', { episodes });
    } finally {
      $('explore').disabled = false;
    }
  }

  function showProgress(done, of) {
    const bar = $('progress');
    bar.max = Math.max(1, of);
    bar.value = done;
    bar.title = `${done} of ${of} episodes`;
  }

  // ---------------------------------------------------------------------
  // 11. Drafts: adding via-points, choosing the task
  // ---------------------------------------------------------------------

  function drawModePanels(snap) {
    const draft = !snap.task;
    $('draft-panel').hidden = !draft;
    $('explore-panel').hidden = !(snap.task && snap.task.probabilities_learnt);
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
  function clickCell(point) {
    if (!state.snapshot || state.snapshot.task || !state.world) return;
    const cell = [Math.floor(point.y), Math.floor(point.x)];
    const row = state.world.grid[cell[0]];
    if (!row || cell[1] < 0 || cell[1] >= row.length) return;
    if (row[cell[1]] === '#') {
      showError({ code: 'obstacle', message: `cell (${cell[0]}, ${cell[1]}) is an obstacle`, hint: 'click a free (white) cell' });
      return;
    }
    const name = window.prompt(`Name of the new via-point at (${cell[0]}, ${cell[1]})`, nextName());
    if (name) command('/via-points', { name: name.trim(), cell });
  }

  function nextName() {
    let k = 1;
    while (state.index.viaPoints.has(`v${k}`)) k += 1;
    return `v${k}`;
  }

  function setTask() {
    command('/task', { start: $('start-select').value, target: $('target-select').value });
  }

  // ---------------------------------------------------------------------
  // 12. Messages, status, save and load
  // ---------------------------------------------------------------------

  /** Shows a refusal next to the map: the server's message and hint. */
  function showError(error) {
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

  function clearMessage() {
    const box = $('message');
    box.hidden = true;
    box.className = '';
    box.replaceChildren();
  }

  function setStatus(text, cls) {
    $('status').replaceChildren(html('span', { class: cls, text }));
  }

  function drawHeader(snap) {
    if (!snap) return;
    $('scenario-name').textContent = snap.scenario.name;
    $('scenario-description').textContent = snap.scenario.description;
    $('scenario-description').title = snap.scenario.description;
    document.title = `${snap.scenario.name} · sculpt advisor`;
    const save = $('save');
    save.href = sessionPath('/scenario');
    save.download = `${snap.scenario.name}.ron`;
    const live = state.events && state.events.readyState === EventSource.OPEN;
    $('status').replaceChildren(html('span', { text: `revision ${snap.revision} · ` }),
      html('span', { class: live ? 'live' : 'offline', text: live ? '● live' : '○ reconnecting' }));
  }

  /** Load: the file's text is POSTed as RON, and the page switches to the new session. */
  async function loadFile() {
    const input = $('load');
    const file = input.files && input.files[0];
    if (!file) return;
    try {
      const created = await api('POST', '/api/sessions', await file.text());
      await openSession(created.id, created.snapshot);
      clearMessage();
    } catch (error) {
      showError(error);
    } finally {
      input.value = '';
    }
  }

  function bindControls() {
    $('undo').addEventListener('click', (e) => undo(e.timeStamp));
    $('redo').addEventListener('click', (e) => redo(e.timeStamp));
    $('explore').addEventListener('click', explore);
    $('set-task').addEventListener('click', setTask);
    $('load').addEventListener('change', loadFile);
    $('message').addEventListener('click', (e) => { if (e.target.closest('.close')) clearMessage(); });
    document.addEventListener('keydown', onKey);
  }

  start();
})();
