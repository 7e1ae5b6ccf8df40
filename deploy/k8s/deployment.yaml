apiVersion: apps/v1
kind: Deployment
metadata:
  name: pemrender
  labels: {app.kubernetes.io/name: pemrender}
spec:
  replicas: 3
  selector:
    matchLabels: {app.kubernetes.io/name: pemrender}
  strategy:
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}
  template:
    metadata:
      labels: {app.kubernetes.io/name: pemrender}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # Above the render deadline (60 s) plus the longest render, so SIGTERM's drain ends
      # before the kubelet's SIGKILL.
      terminationGracePeriodSeconds: 120
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: pemrender
          image: pemrender:latest
          args: ["--listen", "0.0.0.0:8080", "--cache-dir", "/var/cache/pemrender"]
          envFrom:
            - configMapRef: {name: pemrender}
          ports:
            - {name: http, containerPort: 8080, protocol: TCP}
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            initialDelaySeconds: 10
            periodSeconds: 15
            failureThreshold: 4
          startupProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 2
            failureThreshold: 30
          lifecycle:
            # The endpoint leaves the Service's endpoints while this sleeps, so no new
            # request arrives after SIGTERM; the service then finishes the ones in flight.
            preStop:
              exec: {command: ["sleep", "10"]}
          # Memory: the budgets in the ConfigMap (1664 MiB) + 512 MiB for the process
          # (lavapipe, HTTP buffers, one render's frame; 274 MiB resident measured after
          # a render) = 2176 MiB. CPU: lavapipe renders use every core it gets.
          resources:
            requests: {cpu: "2", memory: 2176Mi, ephemeral-storage: 1Gi}
            limits: {cpu: "4", memory: 2176Mi, ephemeral-storage: 4Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: cache, mountPath: /var/cache/pemrender}
            - {name: tmp, mountPath: /tmp}
      volumes:
        # The disk tier: an emptyDir survives container restarts, not rescheduling.
        - name: cache
          emptyDir: {sizeLimit: 4Gi}
        - name: tmp
          emptyDir: {sizeLimit: 1Gi}
