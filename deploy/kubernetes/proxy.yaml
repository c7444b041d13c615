# The proxy in front of synergosd: nginx (from the same image) terminates TLS, bounds what one
# HTTP/2 client may do, and balances every call (not every connection) over the ready synergosd pods
# found through the headless Service synergosd-pods. The TLS key pair comes from the Secret
# synergos-proxy-tls (`kubectl create secret tls synergos-proxy-tls --cert=... --key=...`).
# Namespace: the name synergosd-pods.default.svc.cluster.local below assumes `default`.
apiVersion: v1
kind: ConfigMap
metadata:
  name: synergos-proxy
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: proxy
data:
  nginx.conf: |
    worker_processes 2;
    pid /tmp/synergos-nginx.pid;
    error_log stderr notice;
    events {
      worker_connections 4096;
    }
    http {
      client_body_temp_path /tmp/nginx-client-body;
      proxy_temp_path /tmp/nginx-proxy;
      fastcgi_temp_path /tmp/nginx-fastcgi;
      uwsgi_temp_path /tmp/nginx-uwsgi;
      scgi_temp_path /tmp/nginx-scgi;
      log_format grpc '$remote_addr "$request_uri" $status upstream=$upstream_addr time=$request_time';
      access_log /dev/stdout grpc;

      # The pods' addresses, looked up again every 5 s: replicas added by the autoscaler receive
      # calls, replicas that are not ready leave the answer.
      resolver kube-dns.kube-system.svc.cluster.local valid=5s ipv6=off;
      resolver_timeout 2s;

      # HTTP/2 protection: gRPC 1.51 lacks the 2023 HTTP/2 fixes, so nginx, not synergosd, faces
      # the clients.
      http2_max_concurrent_streams 64;
      large_client_header_buffers 4 16k;
      client_header_timeout 30s;
      keepalive_timeout 120s;
      client_max_body_size 16m;
      client_body_timeout 60s;
      keepalive_requests 10000;
      limit_conn_zone $binary_remote_addr zone=per_client:10m;
      limit_req_zone $binary_remote_addr zone=calls:10m rate=200r/s;

      server {
        listen 8443 ssl http2;
        ssl_certificate /etc/synergos/tls/tls.crt;
        ssl_certificate_key /etc/synergos/tls/tls.key;
        ssl_protocols TLSv1.2 TLSv1.3;
        ssl_session_cache shared:tls:10m;
        limit_conn per_client 32;
        limit_req zone=calls burst=400 nodelay;
        location / {
          set $synergos_backend synergosd-pods.default.svc.cluster.local:50051;
          grpc_pass grpc://$synergos_backend;
          grpc_read_timeout 600s;
          grpc_send_timeout 600s;
          grpc_next_upstream error timeout;
        }
      }
      # Plain HTTP for the probes of this proxy only.
      server {
        listen 8080;
        location = /healthz {
          access_log off;
          return 200 "ok\n";
        }
      }
    }
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: synergos-proxy
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: proxy
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: synergos
      app.kubernetes.io/component: proxy
  template:
    metadata:
      labels:
        app.kubernetes.io/name: synergos
        app.kubernetes.io/component: proxy
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: nginx
          image: localhost/synergos:latest
          imagePullPolicy: IfNotPresent
          command: ["/usr/sbin/nginx"]
          args: ["-c", "/etc/synergos/proxy/nginx.conf", "-e", "stderr", "-g", "daemon off;"]
          ports:
            - name: grpcs
              containerPort: 8443
            - name: health
              containerPort: 8080
          readinessProbe:
            httpGet:
              path: /healthz
              port: health
            periodSeconds: 5
          livenessProbe:
            httpGet:
              path: /healthz
              port: health
            periodSeconds: 10
          resources:
            requests:
              cpu: 250m
              memory: 64Mi
            limits:
              cpu: "1"
              memory: 256Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/synergos/proxy
              readOnly: true
            - name: tls
              mountPath: /etc/synergos/tls
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: config
          configMap:
            name: synergos-proxy
        - name: tls
          secret:
            secretName: synergos-proxy-tls
        - name: tmp
          emptyDir:
            sizeLimit: 256Mi
---
# What clients connect to: TLS on port 443.
apiVersion: v1
kind: Service
metadata:
  name: synergos
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: proxy
spec:
  type: LoadBalancer
  selector:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: proxy
  ports:
    - name: grpcs
      port: 443
      targetPort: grpcs
      appProtocol: grpc
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: synergos-proxy
  labels:
    app.kubernetes.io/name: synergos
    app.kubernetes.io/component: proxy
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: synergos
      app.kubernetes.io/component: proxy
