# Scale replicas on CPU: llvmpipe renders keep a busy pod near its CPU limit, so CPU
# utilisation is a direct measure of render load (each pod renders one job at a time).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: tpps
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: tpps}
  minReplicas: 2
  maxReplicas: 20
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
