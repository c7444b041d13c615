# synergosd on Kubernetes: the replicas, their shared model store and the Service the proxy uses.
# The pods speak cleartext gRPC on the pod network and are reached only through the proxy
# (proxy.yaml: TLS termination and HTTP/2 protection; network-policy.yaml: nobody else may connect).
# Sizing, upgrades and the image: docs/deploy.md, "Kubernetes".
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: synergos-models
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: model-store
spec:
  # Every replica reads and writes the same models (a model learned through one is used by all):
  # the volume must be shared, e.g. NFS or CephFS.
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: synergosd
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: server
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: synergos
      app.kubernetes.io/component: server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: synergos
        app.kubernetes.io/component: server
    spec:
      # SIGTERM: health turns NOT_SERVING (the pod leaves the Service), running calls get
      # SYNERGOS_DRAIN seconds; the grace period covers the drain and the exit.
      terminationGracePeriodSeconds: 20
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: synergosd
          image: localhost/synergos:latest
          imagePullPolicy: IfNotPresent
          env:
            - name: SYNERGOS_LISTEN
              value: "0.0.0.0:50051"
            # Cleartext on the pod network, allowed by network-policy.yaml only from the proxy.
            - name: SYNERGOS_INSECURE
              value: "true"
            # One worker per CPU of the limit below (the default would count the node's cores).
            - name: SYNERGOS_WORKERS
              value: "2"
            - name: SYNERGOS_QUEUE_LIMIT
              value: "64"
            - name: SYNERGOS_DRAIN
              value: "10"
            - name: SYNERGOS_LOG_LEVEL
              value: "info"
            - name: SYNERGOS_MODELS_DIR
              value: /var/lib/synergos/models
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          # The standard gRPC health service (grpc.health.v1): SERVING once the robot, the scene and
          # the models are loaded, NOT_SERVING from the start of a shutdown.
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 1
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          # docs/deploy.md "Sizing": two workers keep two cores busy (about 90 demonstration plans/s
          # per core); resident memory measured 38 MB idle and 44 MB at most with 64 plans in flight.
          # The limit leaves room for point-cloud octrees and large recordings (MapFile, Learn).
          resources:
            requests:
              cpu: "2"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: models
              mountPath: /var/lib/synergos/models
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: models
          persistentVolumeClaim:
            claimName: synergos-models
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
---
# Headless: the proxy resolves it to the ready pods' addresses and balances per call over them.
apiVersion: v1
kind: Service
metadata:
  name: synergosd-pods
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: server
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: grpc
