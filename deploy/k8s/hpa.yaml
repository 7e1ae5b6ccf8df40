# Scales on CPU, and on renders waiting: pemrender_queue_depth from /metrics as a Pods
# metric, which needs a custom-metrics adapter (e.g. prometheus-adapter) serving it.
# Without one the HPA reports the metric missing and scales on CPU alone.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: pemrender
  labels: {app.kubernetes.io/name: pemrender}
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: pemrender}
  minReplicas: 3
  maxReplicas: 12
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
    - type: Pods
      pods:
        metric: {name: pemrender_queue_depth}
        # A queue of 16 (PEMRENDER_QUEUE_LENGTH) answers 429 when full; scale at 4 waiting.
        target: {type: AverageValue, averageValue: "4"}
  behavior:
    # Every scale event moves ~1/N of the probes to a new owner (rebuilt there): slowly down.
    scaleDown:
      stabilizationWindowSeconds: 600
      policies: [{type: Pods, value: 1, periodSeconds: 120}]
