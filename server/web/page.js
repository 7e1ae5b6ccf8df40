// The page: wires the panels together. Renders are one at a time: a change while one runs
// asks for one more, with the settings as they are when it starts.
import { reporting, useTokenInput } from './api.js';
import { runCompare, setUpCompare } from './compare.js';
import { inputs, reloadInputs, setUpInputs, showPartition } from './inputs.js';
import { Orbit, attachOrbit } from './orbit.js';
import { fetchRender, lightCount, renderRequest, settings, showRender } from './render.js';
import { refreshStatus } from './status.js';

const $ = (id) => document.getElementById(id);
const orbit = new Orbit();
let rendering = false;
let wanted = false;

async function renderOnce() {
  const request = renderRequest(settings(), inputs, orbit.camera());
  $('render-state').textContent = `Rendering ${request.width} × ${request.height} at ${request.quality}…`;
  $('render-panel').setAttribute('aria-busy', 'true');
  const started = performance.now();
  const done = await reporting('Rendering', async () => {
    const response = await fetchRender(request);
    await showRender(response, request);
    const img = $('render');
    img.dataset.scene = request.scene;
    img.dataset.probe = request.probe;
    img.dataset.quality = request.quality;
    return true;
  });
  $('render-panel').removeAttribute('aria-busy');
  $('render-state').textContent = done
    ? `Rendered in ${Math.round(performance.now() - started)} ms (as the page saw it).`
    : 'The last render failed; the image is the one before it.';
  updateStatus();
}

async function render() {
  wanted = true;
  if (rendering) return;
  rendering = true;
  while (wanted) {
    wanted = false;
    await renderOnce();
  }
  rendering = false;
}

function autoRender() {
  if ($('auto-render').checked) render();
}

function updateStatus() {
  reporting('Reading the service state', refreshStatus);
}

function showOutputs() {
  $('exposure-value').textContent = `${Number($('exposure').value) > 0 ? '+' : ''}${$('exposure').value}`;
  $('rotation-value').textContent = `${$('rotation').value}°`;
  $('samples').disabled = $('quality').value !== 'reference';
  for (const id of ['lights', 'shadow-map-size', 'pem-filter']) $(id).disabled = $('quality').value === 'reference';
}

function showView() {
  $('view-angles').textContent = orbit.describe();
}

// ?quality=draft&size=128 (any field of the settings form, by name) sets it before the
// first render: a link can open the page at the settings it names.
function settingsFromAddress() {
  const params = new URLSearchParams(location.search);
  for (const element of $('settings').elements) {
    const value = params.get(element.name);
    if (!element.name || value === null) continue;
    // A choice the list lacks would leave it empty: such a value is passed over.
    if (element.options && ![...element.options].some((o) => o.value === value)) continue;
    element.value = value;
  }
}

async function start() {
  settingsFromAddress();
  useTokenInput($('token'));
  setUpCompare();
  showOutputs();
  showView();
  attachOrbit($('view'), orbit, autoRender, showView);
  $('view-reset').addEventListener('click', () => {
    orbit.setScene(orbit.record);
    showView();
    autoRender();
  });
  $('settings').addEventListener('submit', (event) => {
    event.preventDefault();
    render();
  });
  $('settings').addEventListener('change', (event) => {
    showOutputs();
    showPartition(lightCount(settings()));
    if (event.target.id !== 'auto-render') autoRender();
  });
  $('settings').addEventListener('input', showOutputs);
  $('compare-form').addEventListener('submit', async (event) => {
    event.preventDefault();
    $('compare-button').disabled = true;
    const done = await reporting('Comparing', () => runCompare(inputs, orbit.camera()).then(() => true));
    if (!done) $('compare-state').textContent = 'The comparison failed.';
    $('compare-button').disabled = false;
    updateStatus();
  });
  $('status-refresh').addEventListener('click', updateStatus);
  $('token').addEventListener('change', async () => {
    await reloadInputs();
    orbit.setScene(inputs.scene.record);
    showView();
    updateStatus();
    autoRender();
  });
  setInterval(() => {
    if (document.visibilityState === 'visible') updateStatus();
  }, 15000);

  await setUpInputs(lightCount(settings()), (which) => {
    if (which === 'scene') {
      orbit.setScene(inputs.scene.record);
      showView();
    }
    autoRender();
  });
  orbit.setScene(inputs.scene.record);
  updateStatus();
  render();
}

start();
