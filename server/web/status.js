// The service's state (GET /v1/status): device, queue, caches and uploads.
import { callJson } from './api.js';
import { fillList, mebibytes } from './format.js';

const $ = (id) => document.getElementById(id);

export async function refreshStatus() {
  const s = await callJson('/v1/status');
  fillList($('status-figures'), [
    ['device', `${s.device.name} (${s.device.type}, Vulkan ${s.device.vulkan})`],
    ['driver', s.device.driver || 'not reported'],
    ['device state', s.device.unavailable ||
      (s.device.recreations ? `ready, reopened ${s.device.recreations} times after a loss` : 'ready')],
    ['queue', `${s.queue.depth} waiting of ${s.queue.capacity}, ${s.queue.running} running on ${s.queue.workers} workers`],
    ['uploads', `${s.stored.probes} probes, ${s.stored.scenes} scenes`],
    ['memory', `${mebibytes(s.resident_bytes)} MiB resident`],
    ['version', s.version + (s.draining ? ', shutting down' : '')],
  ]);
  $('status-caches').tBodies[0].replaceChildren(...s.caches.map((c) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = c.name.replace('_', ' ');
    const cells = [c.entries, `${mebibytes(c.bytes)} / ${mebibytes(c.budget_bytes)}`, c.hits, c.misses].map((v) => {
      const td = document.createElement('td');
      td.textContent = v;
      return td;
    });
    tr.append(th, ...cells);
    return tr;
  }));
  $('status-panel').dataset.device = s.device.name;
}
