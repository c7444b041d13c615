# Replicas follow the CPU load; planning is CPU-bound (docs/deploy.md, "Sizing"). At least one
# replica stays up during voluntary disruptions (node drains, cluster upgrades).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: synergosd
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: server
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: synergosd
  minReplicas: 2
  maxReplicas: 8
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
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: synergosd
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: server
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: synergos
      app.kubernetes.io/component: server
