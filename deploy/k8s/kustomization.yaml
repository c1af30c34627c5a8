# kubectl apply -k deploy/k8s   (after creating the reyes-farm Secret, see secret.example.yaml)
resources:
  - coordinator.yaml
  - worker.yaml
