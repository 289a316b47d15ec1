# The evaluations are CPU-bound: scale on CPU against the pods' request (500m).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: drcore
  labels:
    app.kubernetes.io/name: drcore
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: drcore
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
