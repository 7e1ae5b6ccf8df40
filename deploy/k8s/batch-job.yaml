# Offline renders of a manifest, split over N indexed pods. NOT USABLE YET: the
# `pemrender batch` command does not exist; this is the shape it is planned to take
# (each pod renders its shard $JOB_COMPLETION_INDEX/N of the manifest).
apiVersion: batch/v1
kind: Job
metadata:
  name: pemrender-batch
  labels: {app.kubernetes.io/name: pemrender-batch}
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 4
  backoffLimitPerIndex: 2
  template:
    metadata:
      labels: {app.kubernetes.io/name: pemrender-batch}
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: batch
          image: pemrender:latest
          command: ["/bin/sh", "-c"]
          # N is the Job's completions (8).
          args: ["exec /usr/bin/pemrender batch --shard \"$JOB_COMPLETION_INDEX/8\" --manifest /work/manifest.json --out /work/out"]
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "4", memory: 3Gi}
          volumeMounts:
            - {name: work, mountPath: /work}
      volumes:
        # The manifest, its inputs and the outputs: a shared ReadWriteMany claim.
        - name: work
          persistentVolumeClaim: {claimName: pemrender-batch}
