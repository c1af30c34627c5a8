# The coordinator: a StatefulSet of one (jobs, tiles and blobs live on its persistent
# volume; a restarted pod resumes every job), with a Service for clients and workers.
# Images are the ones deploy/compose-up.sh builds; push them to your cluster's registry and
# change `image:` (these machines have no registry, so this cannot be run here).
apiVersion: v1
kind: Service
metadata:
  name: reyes-coordinator
  labels: {app: reyes, role: coordinator}
spec:
  selector: {app: reyes, role: coordinator}
  ports:
    - {name: grpc, port: 7070, targetPort: 7070}
    - {name: http, port: 8080, targetPort: 8080}
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: reyes-coordinator
  labels: {app: reyes, role: coordinator}
spec:
  serviceName: reyes-coordinator
  replicas: 1
  selector:
    matchLabels: {app: reyes, role: coordinator}
  template:
    metadata:
      labels: {app: reyes, role: coordinator}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      securityContext: {runAsUser: 999, fsGroup: 999}  # the image's user "reyes"
      containers:
        - name: coordinator
          image: reyes-coordinator:latest
          # The image's entrypoint listens on 7070 (gRPC) and 8080 (monitor, /metrics)
          # with its data in /data; tokens and TLS come from the Secret below.
          args: ["--lease-timeout", "10", "--fsync", "--token-file", "/secrets/token",
                 "--tls-cert", "/secrets/coordinator.pem", "--tls-key", "/secrets/coordinator.key"]
          ports:
            - {name: grpc, containerPort: 7070}
            - {name: http, containerPort: 8080}
          volumeMounts:
            - {name: data, mountPath: /data}
            - {name: secrets, mountPath: /secrets, readOnly: true}
          readinessProbe:
            httpGet: {path: /metrics, port: 8080}
            periodSeconds: 5
          resources:
            requests: {cpu: "1", memory: 1Gi}
      volumes:
        - name: secrets
          secret: {secretName: reyes-farm}
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 50Gi}
