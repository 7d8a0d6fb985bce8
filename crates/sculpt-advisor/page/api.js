// The server: one request (fetch), and the session's event stream (SSE).

/** A refusal of the server: `{"error": {code, message, hint}}`. */
export class ApiError extends Error {
  constructor(status, body) {
    const error = (body && body.error) || {};
    super(error.message || `the server answered ${status}`);
    this.status = status;
    this.code = error.code || `http_${status}`;
    this.hint = error.hint || null;
  }
}

/** One request. A string body is sent as text (RON), anything else as JSON. */
export async function api(method, path, body) {
  return (await timedApi(method, path, body)).data;
}

/**
 * [`api`], with where its time went: `{data, timing}`, `timing` holding the
 * page's timestamps (`performance.now()`) when the answer's headers came
 * (`headersAt`), when its body had come (`bodyAt`) and when it was parsed
 * (`parsedAt`), the server's own time for it in milliseconds
 * (`serverMs`, from its `Server-Timing` header; null without one) and when
 * the server sent it, on the page's clock (`sentAt`; null without one).
 */
export async function timedApi(method, path, body) {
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
  const headersAt = performance.now();
  const text = await response.text();
  const bodyAt = performance.now();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch (_) { data = null; }
  const parsedAt = performance.now();
  if (!response.ok) throw new ApiError(response.status, data);
  return { data, timing: { headersAt, bodyAt, parsedAt, serverMs: serverMs(response.headers), sentAt: sentAt(response.headers) } };
}

/** The duration of the `Server-Timing` header's first metric, in ms (null without one). */
function serverMs(headers) {
  const m = /dur=([0-9.]+)/.exec(headers.get('server-timing') || '');
  return m ? Number(m[1]) : null;
}

/**
 * When the server sent its answer (`Server-Timing`'s `sent;desc="MS"`, ms
 * since the Unix epoch), on the page's clock (`performance.now()`); null
 * without one. Meaningful when the server runs on the page's machine.
 */
function sentAt(headers) {
  const m = /sent;desc="([0-9.]+)"/.exec(headers.get('server-timing') || '');
  return m ? Number(m[1]) - performance.timeOrigin : null;
}

/**
 * Listens to a session's events: `on.snapshot(snap, arrival)` (`arrival`:
 * the page's timestamps when the event came, `at`, and when it was parsed,
 * `parsedAt`), `on.progress(p)` with the parsed data, `on.open()` and
 * `on.error()`. Returns the EventSource (close it to stop).
 */
export function listen(path, on) {
  const events = new EventSource(path);
  const parse = (e) => { try { return JSON.parse(e.data); } catch (_) { return null; } };
  events.addEventListener('snapshot', (e) => {
    const at = performance.now();
    const snap = parse(e);
    if (snap) on.snapshot(snap, { at, parsedAt: performance.now() });
  });
  events.addEventListener('progress', (e) => { const p = parse(e); if (p) on.progress(p); });
  events.onopen = () => on.open();
  events.onerror = () => on.error();
  return events;
}

/** Whether an event stream is connected. */
export const live = (events) => Boolean(events) && events.readyState === EventSource.OPEN;
