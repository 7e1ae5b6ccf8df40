// The render: a request from the settings and the orbit, POST /v1/renders, the image and
// what the service says it cost (Server-Timing, X-PEM-Cache, X-Result-Cache).
import { call } from './api.js';
import { figure, fillList, showBlob } from './format.js';

const $ = (id) => document.getElementById(id);
const presetLights = { draft: 8, balanced: 32, high: 128, reference: 32 };

function wholeNumber(input) {
  const n = Number(input.value);
  return input.value !== '' && Number.isInteger(n) && n > 0 ? n : undefined;
}

// The settings form as request fields; `quality` and `size` may be overridden (compare).
export function settings() {
  return {
    quality: $('quality').value,
    size: Number($('size').value),
    lights: wholeNumber($('lights')),
    shadow_map_size: $('shadow-map-size').value ? Number($('shadow-map-size').value) : undefined,
    pem_filter: $('pem-filter').value || undefined,
    samples: wholeNumber($('samples')),
    exposure: 2 ** Number($('exposure').value),
    tonemap: $('tonemap').value,
    rotation: Number($('rotation').value),
  };
}

// How many lights (regions) the render's median cut makes.
export function lightCount(s) {
  return s.lights ?? presetLights[s.quality];
}

export function renderRequest(s, inputs, camera) {
  const request = {
    scene: inputs.scene.id,
    probe: inputs.probe.id,
    width: s.size,
    height: s.size,
    quality: s.quality,
    output: { format: 'png', exposure: s.exposure, tonemap: s.tonemap },
  };
  if (s.rotation) request.probe_rotation_deg = s.rotation;
  if (camera) request.camera = camera;
  if (s.quality === 'reference') {
    if (s.samples) request.samples = s.samples;
  } else {
    if (s.lights) request.lights = s.lights;
    if (s.shadow_map_size) request.shadow_map_size = s.shadow_map_size;
    if (s.pem_filter) request.pem_filter = s.pem_filter;
  }
  return request;
}

// "queue;dur=0.1, probe;dur=12.5" as [["queue", 0.1], ["probe", 12.5]].
export function stageTimes(header) {
  return (header ?? '').split(',').map((item) => item.trim()).filter(Boolean).map((item) => {
    const [name, ...params] = item.split(';');
    const dur = params.map((p) => p.trim()).find((p) => p.startsWith('dur='));
    return [name, dur ? Number(dur.slice(4)) : NaN];
  });
}

// POST /v1/renders; the response, whose body is the PNG.
export function fetchRender(request) {
  return call('/v1/renders', {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', Accept: 'image/png' },
    body: JSON.stringify(request),
  });
}

function showTimings(stages) {
  const rows = stages.map(([name, ms]) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = name;
    const td = document.createElement('td');
    td.textContent = figure(ms, 3);
    tr.append(th, td);
    return tr;
  });
  $('timings').tBodies[0].replaceChildren(...rows);
}

const pemWords = { hit: 'from the cache', miss: 'built for this render' };

// Shows a finished render and its costs; `request` is what it was asked for.
export async function showRender(response, request) {
  const img = $('render');
  await showBlob(img, response);
  img.width = request.width;
  img.height = request.height;
  img.dataset.etag = response.headers.get('ETag') ?? '';
  img.alt = `The render: ${request.quality}, ${request.width} × ${request.height}`;
  showTimings(stageTimes(response.headers.get('Server-Timing')));
  const pem = response.headers.get('X-PEM-Cache');
  fillList($('render-facts'), [
    ['render and encode', `${response.headers.get('X-Render-Ms') ?? '?'} ms`],
    ['PEM stacks', pem ? pemWords[pem] ?? pem : 'not needed (path tracer)'],
    ['image', response.headers.get('X-Result-Cache') === 'hit' ? 'from the recent results' : 'rendered now'],
    ['request', `${request.quality}, ${request.width} × ${request.height}` +
      (request.lights ? `, ${request.lights} lights` : '') +
      (request.shadow_map_size ? `, ${request.shadow_map_size}² maps` : '') +
      (request.pem_filter ? `, ${request.pem_filter} filter` : '') +
      (request.samples ? `, ${request.samples} samples` : '')],
  ]);
}
