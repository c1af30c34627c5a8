# The Secret both manifests mount at /secrets. Make it from deploy/make-certs.sh's output
# (the coordinator certificate needs the name "reyes-coordinator": pass it as an extra name):
#   deploy/make-certs.sh certs reyes-coordinator
#   kubectl create secret generic reyes-farm --from-file=token=certs/token \
#     --from-file=ca.pem=certs/ca.pem --from-file=coordinator.pem=certs/coordinator.pem \
#     --from-file=coordinator.key=certs/coordinator.key
apiVersion: v1
kind: Secret
metadata:
  name: reyes-farm
type: Opaque
stringData:
  token: "replace-with-the-output-of-make-certs"
