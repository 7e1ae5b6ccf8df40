// Calls to the service: the bearer token a person typed in, and problems (RFC 9457) turned
// into sentences a person can act on.

const tokenKey = 'pemrender-token';
let tokenInput = null;

// Keeps the token for this tab only (sessionStorage), never in a URL.
export function useTokenInput(input) {
  tokenInput = input;
  input.value = sessionStorage.getItem(tokenKey) ?? '';
  input.addEventListener('change', () => sessionStorage.setItem(tokenKey, input.value.trim()));
}

// status -1: refused here, before anything was sent; 0: no answer.
export class Problem extends Error {
  constructor(status, title, detail, field) {
    super(detail);
    this.status = status;
    this.title = title;
    this.detail = detail;
    this.field = field;
  }
}

async function problemOf(response) {
  let body = {};
  try {
    body = await response.json();
  } catch {
    // not a problem body (a proxy's page): the status says enough
  }
  return new Problem(response.status, body.title ?? response.statusText, body.detail ?? '', body.field);
}

// fetch, with the token, that throws a Problem for any status but 2xx and 304.
export async function call(path, options = {}) {
  const headers = new Headers(options.headers ?? {});
  const token = tokenInput?.value.trim();
  if (token) headers.set('Authorization', `Bearer ${token}`);
  let response;
  try {
    response = await fetch(path, { ...options, headers });
  } catch {
    throw new Problem(0, 'Unreachable', 'the service did not answer; is it still running?');
  }
  if (!response.ok && response.status !== 304) throw await problemOf(response);
  return response;
}

export async function callJson(path, options) {
  return (await call(path, options)).json();
}

// "Uploading the probe failed: the file could not be used — probe: bad RGBE header."
export function describe(problem, doing) {
  const detail = problem.detail ? ` — ${problem.detail}` : '';
  const field = problem.field ? ` (the setting at fault: ${problem.field})` : '';
  const says = {
    [-1]: problem.detail,
    0: `the service could not be reached${detail}`,
    400: `the service did not accept the request${detail}${field}`,
    401: 'the service needs an access token: type it under “Access token” at the top of the page',
    404: `it is not there any more${detail}`,
    413: `it is over one of the service's limits${detail}${field}`,
    415: `the service does not take this kind of file${detail}`,
    422: `the file could not be used${detail}`,
    429: 'the service is busy (its render queue is full); try again in a moment',
    503: `the service cannot do it now${detail}`,
  }[problem.status] ?? `${problem.title || 'error'} (${problem.status})${detail}`;
  return `${doing} failed: ${says}.`;
}

// One line for each kind of work whose last try failed, so a failed render and a failed
// partition picture do not hide each other.
const shown = new Map();

function showProblems() {
  document.getElementById('problem').replaceChildren(...[...shown.values()].map((message) => {
    const p = document.createElement('p');
    p.textContent = message;
    return p;
  }));
}

// Runs `work`; a Problem it throws is shown as "`doing` failed: ...", and null returned.
// Success clears the line of the same kind of work (the render that works now). A missing
// or wrong token is one line for every kind, and opens the token field.
export async function reporting(doing, work) {
  try {
    const result = await work();
    const cleared = [shown.delete(doing), shown.delete('token')].some(Boolean);
    if (cleared) showProblems();
    return result;
  } catch (error) {
    if (!(error instanceof Problem)) throw error;
    if (error.status === 401) {
      shown.set('token', 'The service needs an access token: type it under “Access token” at the top of the page.');
      document.getElementById('token-box').open = true;
    } else {
      shown.set(doing, describe(error, doing));
    }
    showProblems();
    return null;
  }
}
