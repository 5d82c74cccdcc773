# A direct shear campaign as parallel pods: a Kubernetes Indexed Job runs one pod per normal
# stress (completionIndex 0..N-1), each a local run (`graindem run --local`, no server) of the
# shear scene for its stress, writing to shared storage (a ReadWriteMany volume):
#   /shared/campaign/scenes/shear-<index>.json   prepared beforehand, one per normal stress
#   /shared/campaign/results/shear-<index>.h5    written by pod <index> (.tmp, renamed at the end)
# This is how a campaign outgrows one machine: the stresses are independent once the specimen
# exists. Prepare the scenes (for example from `graindem` on a workstation) into the volume,
# then: kubectl apply -f deploy/k8s/campaign-indexed-job.yaml; kubectl get pods -l job-name=...
# A failed index is retried on its own (backoffLimitPerIndex needs Kubernetes >= 1.28; older
# clusters use backoffLimit for the whole Job).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: graindem-campaign
  labels:
    app.kubernetes.io/name: graindem-campaign
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: graindem-campaign-shear
  labels:
    app.kubernetes.io/name: graindem-campaign
spec:
  completionMode: Indexed
  completions: 4      # the normal stresses: 100, 200, 300, 400 kPa → indexes 0..3
  parallelism: 4
  backoffLimit: 8
  template:
    metadata:
      labels:
        app.kubernetes.io/name: graindem-campaign
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: shear
          image: graindem:0.1.0
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - >-
              set -e;
              i="$JOB_COMPLETION_INDEX";
              mkdir -p /shared/campaign/results;
              /usr/local/bin/graindem --threads 2 run --local
              "/shared/campaign/scenes/shear-$i.json"
              -o "/shared/campaign/results/shear-$i.h5"
          env:
            - name: OMP_NUM_THREADS
              value: "2"
          resources:
            requests:
              cpu: "2"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: shared
              mountPath: /shared
      volumes:
        - name: shared
          persistentVolumeClaim:
            claimName: graindem-campaign
