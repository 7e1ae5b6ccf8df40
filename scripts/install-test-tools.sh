#!/usr/bin/env bash
# Installs the npm tools the tests run (the OpenAPI linter) into .tools/, pinned.
# Idempotent: does nothing when the pinned versions are present.
set -euo pipefail
cd "$(dirname "$0")/.."
redocly_version=1.34.21
if [ "$(.tools/node_modules/.bin/redocly --version 2>/dev/null || true)" = "$redocly_version" ]; then
  exit 0
fi
if ! command -v npm >/dev/null; then
  echo "pemrender: npm is missing (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
mkdir -p .tools
npm install --prefix .tools --no-audit --no-fund --loglevel=error "@redocly/cli@$redocly_version" >/dev/null
