# Workers: a Deployment to scale (kubectl scale deployment/reyes-worker --replicas=N).
# A killed or rescheduled pod loses only its leases, which expire and go to other workers.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: reyes-worker
  labels: {app: reyes, role: worker}
spec:
  replicas: 3
  selector:
    matchLabels: {app: reyes, role: worker}
  template:
    metadata:
      labels: {app: reyes, role: worker}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9090"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 60  # SIGTERM: the worker finishes the buckets it holds
      containers:
        - name: worker
          image: reyes-worker:latest
          args: ["--coordinator", "reyes-coordinator:7070", "--threads", "0",
                 "--token-file", "/secrets/token", "--tls-ca", "/secrets/ca.pem"]
          ports:
            - {name: metrics, containerPort: 9090}
          volumeMounts:
            - {name: secrets, mountPath: /secrets, readOnly: true}
            - {name: cache, mountPath: /cache}
          resources:
            requests: {cpu: "2", memory: 2Gi}
      volumes:
        - name: secrets
          secret: {secretName: reyes-farm}
        - name: cache
          emptyDir: {sizeLimit: 4Gi}
