# Keep one replica serving through node drains and upgrades.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: drcore
  labels:
    app.kubernetes.io/name: drcore
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: drcore
