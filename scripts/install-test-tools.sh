#!/usr/bin/env bash
# Installs the npm tools the tests run into .tools/, pinned: the OpenAPI linter, the
# Kubernetes schema validator with its YAML parser (tests/deploy: kubectl's client-side
# validation needs a cluster), and playwright-core, which drives Debian's chromium in the
# page's browser tests (tests/web). Idempotent: does nothing when the pinned versions are present.
set -euo pipefail
cd "$(dirname "$0")/.."
redocly_version=1.34.21
kubernetes_models_version=5.1.0
js_yaml_version=4.3.2  # the version @redocly/cli pins, so both share one copy
# The last release that runs on Debian 12's Node.js 18; it brings no browser of its own.
playwright_core_version=1.61.1
installed() {  # name version
  [ "$(node -p "require('./.tools/node_modules/$1/package.json').version" 2>/dev/null || true)" = "$2" ]
}
if [ "$(.tools/node_modules/.bin/redocly --version 2>/dev/null || true)" = "$redocly_version" ] &&
   installed kubernetes-models "$kubernetes_models_version" && installed js-yaml "$js_yaml_version" &&
   installed playwright-core "$playwright_core_version"; then
  exit 0
fi
if ! command -v npm >/dev/null; then
  echo "pemrender: npm is missing (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
mkdir -p .tools
npm install --prefix .tools --no-audit --no-fund --loglevel=error --save-exact \
  "@redocly/cli@$redocly_version" "kubernetes-models@$kubernetes_models_version" "js-yaml@$js_yaml_version" \
  "playwright-core@$playwright_core_version" >/dev/null
