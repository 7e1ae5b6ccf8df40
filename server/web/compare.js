// Compare: this view (A) against the path-traced reference or another preset (B), both
// rendered at a small size, shown with a divider or flipped, and measured by POST /v1/diff
// (relRMSE and FLIP on the displayed sRGB images, and the FLIP heatmap).
import { callJson } from './api.js';
import { figure, showBlob } from './format.js';
import { fetchRender, renderRequest, settings } from './render.js';

const $ = (id) => document.getElementById(id);

// The two requests: A is the settings as they are; B the reference, or the other preset
// with its own knobs.
export function comparedRequests(inputs, camera) {
  const s = { ...settings(), size: Number($('compare-size').value) };
  const a = renderRequest(s, inputs, camera);
  const b = $('against-reference').checked
    ? renderRequest({ ...s, quality: 'reference', samples: Number($('compare-samples').value) || 32 }, inputs, camera)
    : renderRequest({ ...s, quality: $('compare-preset').value, lights: undefined, shadow_map_size: undefined,
      pem_filter: undefined }, inputs, camera);
  return [a, b];
}

function describeRequest(r) {
  return r.quality === 'reference' ? `the reference (${r.samples ?? 256} samples)` : r.quality;
}

function showSplit() {
  // B is drawn over A, cut away left of the divider.
  $('compare-b').style.clipPath = `inset(0 0 0 ${$('compare-split').value}%)`;
}

export function setUpCompare() {
  $('compare-split').addEventListener('input', showSplit);
  $('compare-flip').addEventListener('click', () => {
    const showingB = $('compare-flip').getAttribute('aria-pressed') !== 'true';
    $('compare-flip').setAttribute('aria-pressed', String(showingB));
    $('compare-flip').textContent = showingB ? 'Flip: show A' : 'Flip: show B';
    $('compare-split').value = showingB ? 0 : 100;
    showSplit();
  });
  showSplit();
}

// Renders A and B, shows them and their difference. Throws a Problem.
export async function runCompare(inputs, camera) {
  const [a, b] = comparedRequests(inputs, camera);
  $('compare-state').textContent = `Rendering A (${describeRequest(a)}) and B (${describeRequest(b)}) at ` +
    `${a.width} × ${a.height}…`;
  $('compare-panel').setAttribute('aria-busy', 'true');
  try {
    const [ra, rb] = await Promise.all([fetchRender(a), fetchRender(b)]);
    const [pa, pb] = await Promise.all([ra.blob(), rb.blob()]);
    $('compare-state').textContent = 'Measuring the difference…';
    const form = new FormData();
    form.append('test', pa, 'a.png');
    form.append('reference', pb, 'b.png');
    const report = await callJson('/v1/diff?heatmap=true', { method: 'POST', body: form });
    $('compare-result').hidden = false;
    await Promise.all([showBlob($('compare-a'), new Response(pa)), showBlob($('compare-b'), new Response(pb))]);
    $('compare-a').alt = `A: ${describeRequest(a)}`;
    $('compare-b').alt = `B: ${describeRequest(b)}`;
    $('compare-heatmap').src = report.heatmap;
    $('compare-rel-rmse').textContent = `${figure(100 * report.metrics.rel_rmse, 3)} %`;
    $('compare-flip-mean').textContent = figure(report.metrics.flip.mean, 3);
    $('compare-verdict').textContent = `${report.verdict} (against the default gate: mean FLIP ≤ 0.05)`;
    $('compare-state').textContent = `A: ${describeRequest(a)}, B: ${describeRequest(b)}, ${a.width} × ${a.height}.`;
    $('compare-result').dataset.relRmse = report.metrics.rel_rmse;
  } finally {
    $('compare-panel').removeAttribute('aria-busy');
  }
}
