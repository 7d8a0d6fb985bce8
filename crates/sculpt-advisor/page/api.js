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

/**
 * Listens to a session's events: `on.snapshot(snap)`, `on.progress(p)`
 * with the parsed data, `on.open()` and `on.error()`. Returns the
 * EventSource (close it to stop).
 */
export function listen(path, on) {
  const events = new EventSource(path);
  const parse = (e) => { try { return JSON.parse(e.data); } catch (_) { return null; } };
  events.addEventListener('snapshot', (e) => { const snap = parse(e); if (snap) on.snapshot(snap); });
  events.addEventListener('progress', (e) => { const p = parse(e); if (p) on.progress(p); });
  events.onopen = () => on.open();
  events.onerror = () => on.error();
  return events;
}

/** Whether an event stream is connected. */
export const live = (events) => Boolean(events) && events.readyState === EventSource.OPEN;
