# The pods behind one name. Cache affinity (one probe, one pod) is nginx's job
# (deploy/nginx.conf hashes X-Probe-Id over the pods); this Service spreads requests.
apiVersion: v1
kind: Service
metadata:
  name: pemrender
  labels: {app.kubernetes.io/name: pemrender}
spec:
  selector: {app.kubernetes.io/name: pemrender}
  ports:
    - {name: http, port: 8080, targetPort: http, protocol: TCP}
---
# Headless: one DNS record per ready pod, for nginx's upstream list.
apiVersion: v1
kind: Service
metadata:
  name: pemrender-pods
  labels: {app.kubernetes.io/name: pemrender}
spec:
  clusterIP: None
  selector: {app.kubernetes.io/name: pemrender}
  ports:
    - {name: http, port: 8080, targetPort: http, protocol: TCP}
