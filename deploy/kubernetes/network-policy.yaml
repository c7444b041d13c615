# Only the proxy may open connections to synergosd: the server (gRPC 1.51, without the 2023 HTTP/2
# denial-of-service fixes) never faces other clients directly.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: synergosd-from-proxy-only
  labels:
    app.kubernetes.io/name: synergos
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: synergos
      app.kubernetes.io/component: server
  policyTypes: ["Ingress"]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              app.kubernetes.io/name: synergos
              app.kubernetes.io/component: proxy
      ports:
        - protocol: TCP
          port: 50051
