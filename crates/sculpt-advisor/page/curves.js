// The curves of the advised pairs per sweep: r_v (Figure 5) and Q (Figure 6).

import { $, actionEl, html, svg } from './dom.js';

const PALETTE = ['#0969da', '#cf222e', '#1a7f37', '#bf8700', '#8250df', '#bf3989', '#1b7c83', '#57606a'];

export function drawCurves(learning) {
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
    // At most about 400 points a curve (every step-th sweep, and the last).
    const n = c.sweeps.length;
    const step = Math.max(1, Math.floor(n / 400));
    const pts = [];
    for (let k = 0; k < n; k += 1) {
      if (k % step === 0 || k === n - 1) pts.push(`${sx(c.sweeps[k]).toFixed(1)},${sy(values[k]).toFixed(1)}`);
    }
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
