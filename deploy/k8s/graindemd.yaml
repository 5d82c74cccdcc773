# graindemd on Kubernetes: one server pod (StatefulSet) with its data directory on a persistent
# volume, a ClusterIP Service for gRPC (50051, TLS) and the operations HTTP port (9464), and
# HTTP probes on the operations port: liveness on /healthz and readiness on /readyz, which is
# 200 only while the job manager accepts jobs and the job store can be written (the template
# libraries are read before the port opens; on SIGTERM it turns 503 before the drain). The
# kubelet's gRPC probes speak no TLS, hence the HTTP ones; both probes stay open, every other
# path and every Jobs, Templates and reflection call needs the token.
# Secure by default: graindemd refuses to listen on 0.0.0.0 without TLS and a token. Make the
# two Secrets first (a random token and a self-signed certificate for the names graindemd and
# graindemd.<namespace>.svc; or bring your own certificate as a kubernetes.io/tls Secret):
#   deploy/k8s/make-secrets.sh | kubectl apply -f -
# then: kubectl apply -f deploy/k8s/graindemd.yaml. Clients: graindem --server graindemd:50051
# --tls-ca tls.crt --token "$(cat token)". Prometheus scrapes /metrics with the same token
# (bearer_token_file). Kubernetes >= 1.24. Image: deploy/build-image.sh.
apiVersion: v1
kind: ConfigMap
metadata:
  name: graindemd-config
  labels:
    app.kubernetes.io/name: graindemd
data:
  graindemd.conf: |
    # deploy/graindemd.conf with the container's addresses (docs/operations.md)
    listen = "0.0.0.0:50051"
    data-dir = "/var/lib/graindemd"
    workers = 1
    engine-threads = 2
    queue-limit = 64
    checkpoint-interval = 30
    metrics-listen = "0.0.0.0:9464"
---
apiVersion: v1
kind: Service
metadata:
  name: graindemd
  labels:
    app.kubernetes.io/name: graindemd
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: graindemd
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: graindemd
  labels:
    app.kubernetes.io/name: graindemd
spec:
  serviceName: graindemd
  replicas: 1  # one server owns one data directory
  selector:
    matchLabels:
      app.kubernetes.io/name: graindemd
  template:
    metadata:
      labels:
        app.kubernetes.io/name: graindemd
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM drains: running jobs checkpoint (seconds for large specimens) and resume on the
      # next start.
      terminationGracePeriodSeconds: 60
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: graindemd
          image: graindem:0.1.0
          imagePullPolicy: IfNotPresent
          # The image's entrypoint reads /etc/graindemd/graindemd.conf (the ConfigMap below).
          args: ["--listen", "0.0.0.0:50051", "--metrics-listen", "0.0.0.0:9464",
                 "--tls-cert", "/etc/graindemd/tls/tls.crt", "--tls-key", "/etc/graindemd/tls/tls.key",
                 "--token-file", "/etc/graindemd/token/token"]
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # Sized from docs/performance.md and docs/operations.md ("Sizing"): one job with 2
          # engine threads (1.24e7 sphere-steps/s on the settled 6500-sphere bed; a second
          # thread gives 1.64x); resident memory ~35 MiB at 6500 spheres and ~64 MiB at 50 000,
          # so 1 GiB covers the largest scene accepted (--max-bodies 200 000) with margin.
          resources:
            requests:
              cpu: "2"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 2Gi
          livenessProbe:
            httpGet:
              port: metrics
              path: /healthz
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 6
          readinessProbe:
            httpGet:
              port: metrics
              path: /readyz
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
          startupProbe:
            httpGet:
              port: metrics
              path: /healthz
            periodSeconds: 2
            failureThreshold: 60
          volumeMounts:
            - name: data
              mountPath: /var/lib/graindemd
            - name: config
              mountPath: /etc/graindemd/graindemd.conf
              subPath: graindemd.conf
              readOnly: true
            - name: tls
              mountPath: /etc/graindemd/tls
              readOnly: true
            - name: token
              mountPath: /etc/graindemd/token
              readOnly: true
      volumes:
        - name: config
          configMap:
            name: graindemd-config
        - name: tls
          secret:
            secretName: graindemd-tls
        - name: token
          secret:
            secretName: graindemd-token
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 50Gi
