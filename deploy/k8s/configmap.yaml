# The service's limits and cache budgets as the PEMRENDER_* variables `pemrender serve`
# reads (serve --help). The Deployment's memory request/limit is derived from the five
# *_CACHE_BYTES: keep them in step (docs/deploy.md, "Sizing").
apiVersion: v1
kind: ConfigMap
metadata:
  name: pemrender
  labels: {app.kubernetes.io/name: pemrender}
data:
  PEMRENDER_LISTEN: "0.0.0.0:8080"
  PEMRENDER_CACHE_DIR: /var/cache/pemrender
  PEMRENDER_QUEUE_LENGTH: "16"
  PEMRENDER_CONCURRENT_RENDERS: "2"
  PEMRENDER_HTTP_THREADS: "32"
  PEMRENDER_DEADLINE_MS: "60000"
  PEMRENDER_MAX_BODY_BYTES: 256MiB
  # 256 + 512 + 512 + 256 + 128 = 1664 MiB of caches.
  PEMRENDER_PROBE_CACHE_BYTES: 256MiB
  PEMRENDER_LIGHTING_CACHE_BYTES: 512MiB
  PEMRENDER_SCENE_CACHE_BYTES: 512MiB
  PEMRENDER_SHADOW_CACHE_BYTES: 256MiB
  PEMRENDER_RESULT_CACHE_BYTES: 128MiB
  PEMRENDER_MAX_OUTPUT_PIXELS: "16777216"
  PEMRENDER_MAX_PROBE_PIXELS: "33554432"
