// The scene and the probe: uploads or the built-in ones, and the probe's figures and
// partition picture.
import { Problem, call, callJson, reporting } from './api.js';
import { count, figure, fillList, showBlob } from './format.js';

const $ = (id) => document.getElementById(id);

export const inputs = {
  scene: { id: 'default', name: 'the built-in scene', record: null },
  probe: { id: 'default', name: 'the built-in sky', record: null },
};

function sceneBody(files) {
  const mains = files.filter((f) => /\.(glb|gltf)$/i.test(f.name));
  if (mains.length !== 1)
    throw new Problem(-1, '', mains.length
      ? `choose one .glb or .gltf at a time, not ${mains.length}`
      : 'choose a .glb, or a .gltf together with the files it names');
  if (files.length === 1) {
    const glb = /\.glb$/i.test(files[0].name);
    return { body: files[0], headers: { 'Content-Type': glb ? 'model/gltf-binary' : 'model/gltf+json' } };
  }
  // Each part is named by its file name: the URI a .gltf beside its files uses.
  const form = new FormData();
  for (const f of files) form.append(f.name, f, f.name);
  return { body: form, headers: {} };
}

function showScene() {
  const { name, record } = inputs.scene;
  $('scene-info').textContent = record
    ? `${name}: ${count(record.triangles, 'triangle')}, ${count(record.materials, 'material')}` +
      (record.warnings.length ? `; ${record.warnings.join('; ')}` : '')
    : name;
  $('scene-info').dataset.id = inputs.scene.id;
}

async function chooseScene(id, name, record) {
  inputs.scene = { id, name, record: record ?? await callJson(`/v1/scenes/${id}`) };
  showScene();
}

function probeMediaType(file) {
  return /\.exr$/i.test(file.name) ? 'image/x-exr' : 'image/vnd.radiance';
}

function showProbe() {
  const { name, record } = inputs.probe;
  const e = record.energy;
  $('probe-info').textContent = `${name}${record.notes.length ? ` (${record.notes.join('; ')})` : ''}`;
  $('probe-info').dataset.id = inputs.probe.id;
  fillList($('probe-figures'), [
    ['size', `${record.width} × ${record.height}`],
    ['peak luminance', figure(record.peak)],
    ['mean luminance', figure(record.mean)],
    ['energy (R, G, B)', `${figure(e[0])}, ${figure(e[1])}, ${figure(e[2])}`],
  ]);
}

let partitionLights = 0;

// The partition picture for `lights` regions, fetched again only when it changes.
export async function showPartition(lights, force = false) {
  if (!force && lights === partitionLights) return;
  partitionLights = lights;
  await reporting('Drawing the partition', async () => {
    const response = await call(`/v1/probes/${inputs.probe.id}/partition.png?lights=${lights}`);
    $('partition-lights').textContent = lights;
    await showBlob($('partition'), response);
    $('partition').alt = `${inputs.probe.name} with its median cut into ${lights} regions`;
    $('partition').dataset.lights = lights;
  });
}

async function chooseProbe(id, name, record) {
  inputs.probe = { id, name, record: record ?? await callJson(`/v1/probes/${id}`) };
  showProbe();
  await showPartition(partitionLights, true);
}

// Reads the chosen scene and probe again (after a token was typed in, say).
export async function reloadInputs() {
  await reporting('Loading the scene', () => chooseScene(inputs.scene.id, inputs.scene.name));
  await reporting('Loading the probe', () => chooseProbe(inputs.probe.id, inputs.probe.name));
}

// Wires the controls; `changed` runs after a new scene or probe is in place.
export async function setUpInputs(lights, changed) {
  partitionLights = lights;
  $('scene-file').addEventListener('change', async (event) => {
    const files = [...event.target.files];
    if (!files.length) return;
    $('scene-info').textContent = 'Uploading…';
    const done = await reporting('Uploading the scene', async () => {
      const { body, headers } = sceneBody(files);
      const record = await callJson('/v1/scenes', { method: 'POST', body, headers });
      await chooseScene(record.id, files.find((f) => /\.(glb|gltf)$/i.test(f.name)).name, record);
      return true;
    });
    if (done) changed('scene');
    else showScene();
  });
  $('probe-file').addEventListener('change', async (event) => {
    const file = event.target.files[0];
    if (!file) return;
    $('probe-info').textContent = 'Uploading and checking…';
    const done = await reporting('Uploading the probe', async () => {
      const record = await callJson('/v1/probes', {
        method: 'POST', body: file, headers: { 'Content-Type': probeMediaType(file) },
      });
      await chooseProbe(record.id, file.name, record);
      return true;
    });
    if (done) changed('probe');
    else if (inputs.probe.record) showProbe();
  });
  $('scene-default').addEventListener('click', async () => {
    $('scene-file').value = '';
    if (await reporting('Loading the scene', () => chooseScene('default', 'The built-in scene').then(() => true)))
      changed('scene');
  });
  $('probe-default').addEventListener('click', async () => {
    $('probe-file').value = '';
    if (await reporting('Loading the probe', () => chooseProbe('default', 'The built-in sky').then(() => true)))
      changed('probe');
  });
  await reporting('Loading the scene', () => chooseScene('default', 'The built-in scene'));
  await reporting('Loading the probe', () => chooseProbe('default', 'The built-in sky'));
}
