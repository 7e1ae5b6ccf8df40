# Voluntary evictions (node drains) take one pod at a time: its probes move to the others.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: pemrender
  labels: {app.kubernetes.io/name: pemrender}
spec:
  maxUnavailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: pemrender}
