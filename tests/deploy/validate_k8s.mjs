// Validates deploy/k8s/*.yaml offline against the Kubernetes OpenAPI schema (the pinned
// kubernetes-models package; kubectl's client-side validation needs a server), and checks
// that the Deployment's sizing follows the ConfigMap.
//   node validate_k8s.mjs TOOLS_NODE_MODULES K8S_DIR
import fs from 'node:fs';
import path from 'node:path';

const [modules, dir] = process.argv.slice(2);
const yaml = (await import(path.join(modules, 'js-yaml/index.js'))).default;
const models = path.join(modules, 'kubernetes-models');

// apiVersion "apps/v1" -> kubernetes-models/apps/v1/<Kind>.js; "v1" -> kubernetes-models/v1.
async function modelFor(doc) {
  const file = path.join(models, doc.apiVersion, `${doc.kind}.js`);
  if (!/^[A-Za-z0-9./]+$/.test(doc.apiVersion ?? '') || !fs.existsSync(file))
    throw new Error(`no schema for ${doc.apiVersion} ${doc.kind}`);
  return (await import(file))[doc.kind];
}

async function validate(doc) {
  const Model = await modelFor(doc);
  new Model(doc).validate();  // throws naming the field
}

function mebibytes(q) {
  const m = /^(\d+)(Mi|Gi)B?$/.exec(q);
  if (!m) throw new Error(`unexpected quantity ${q}`);
  return Number(m[1]) * (m[2] === 'Gi' ? 1024 : 1);
}

const docs = [];
for (const name of fs.readdirSync(dir).filter((n) => n.endsWith('.yaml')).sort()) {
  for (const doc of yaml.loadAll(fs.readFileSync(path.join(dir, name), 'utf8'))) {
    if (!doc) continue;
    await validate(doc);
    docs.push(doc);
    console.log(`valid: ${name}: ${doc.apiVersion} ${doc.kind} ${doc.metadata.name}`);
  }
}
const kinds = docs.map((d) => d.kind).sort().join(' ');
const want = 'ConfigMap Deployment HorizontalPodAutoscaler Job PodDisruptionBudget Service Service';
if (kinds !== want) throw new Error(`kinds: ${kinds}, want ${want}`);

// The memory request and limit are the sum of the cache budgets plus 512 MiB for the
// process; the grace period outlasts the render deadline.
const config = docs.find((d) => d.kind === 'ConfigMap').data;
const budgets = Object.entries(config).filter(([k]) => k.endsWith('_CACHE_BYTES'));
if (budgets.length !== 5) throw new Error(`${budgets.length} cache budgets in the ConfigMap, want 5`);
const sum = budgets.reduce((s, [, v]) => s + mebibytes(v), 0);
const pod = docs.find((d) => d.kind === 'Deployment').spec.template.spec;
const res = pod.containers[0].resources;
for (const which of ['requests', 'limits'])
  if (mebibytes(res[which].memory) !== sum + 512)
    throw new Error(`memory ${which} ${res[which].memory}, want budgets ${sum}Mi + 512Mi`);
if (!(pod.terminationGracePeriodSeconds * 1000 > Number(config.PEMRENDER_DEADLINE_MS)))
  throw new Error('terminationGracePeriodSeconds is not above PEMRENDER_DEADLINE_MS');

// The check can fail: a wrong field type, a misspelt quantity and an unknown kind are refused.
const deployment = docs.find((d) => d.kind === 'Deployment');
const broken = [
  (d) => { d.spec.template.spec.containers[0].ports[0].containerPort = 'eighty'; },
  (d) => { d.spec.template.spec.containers[0].resources.limits.memory = 'lots'; },
  (d) => { d.spec.replicas = '3'; },
  (d) => { d.kind = 'Deploymint'; },
];
for (const [i, breakIt] of broken.entries()) {
  const copy = structuredClone(deployment);
  breakIt(copy);
  let refused = false;
  try { await validate(copy); } catch (e) { refused = true; console.log(`refused as it should be (${i}): ${e.message.split(',')[0]}`); }
  if (!refused) throw new Error(`broken manifest ${i} was accepted`);
}
console.log(`${docs.length} objects valid; memory ${sum}Mi + 512Mi`);
