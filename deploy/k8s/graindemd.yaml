# graindemd on Kubernetes: one server pod (StatefulSet) with its data directory on a persistent
# volume, a ClusterIP Service for gRPC (50051) and the operations HTTP port (9464), and gRPC
# health probes: liveness on the server ("") and readiness on graindem.v1.Jobs, which is
# SERVING only while the job manager accepts jobs (the template libraries are read before the
# port opens; on SIGTERM it turns NOT_SERVING before the drain). Kubernetes >= 1.24 (gRPC
# probes). Image: deploy/build-image.sh. Apply: kubectl apply -f deploy/k8s/graindemd.yaml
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
          args: ["--listen", "0.0.0.0:50051", "--metrics-listen", "0.0.0.0:9464"]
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
            grpc:
              port: 50051
              service: ""
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 6
          readinessProbe:
            grpc:
              port: 50051
              service: graindem.v1.Jobs
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
          startupProbe:
            grpc:
              port: 50051
              service: ""
            periodSeconds: 2
            failureThreshold: 60
          volumeMounts:
            - name: data
              mountPath: /var/lib/graindemd
            - name: config
              mountPath: /etc/graindemd
              readOnly: true
      volumes:
        - name: config
          configMap:
            name: graindemd-config
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 50Gi
