# One ashlar batch run as a Kubernetes Indexed Job: pod k gets JOB_COMPLETION_INDEX=k and runs
# shard k of COMPLETIONS; every shard writes under the shared volume's /out, then one
# `ashlar batch merge /out` (any pod or machine with the volume) checks and combines.
# Keep spec.completions and --shards equal. A preempted pod is retried (backoffLimitPerIndex)
# and skips the jobs its previous try finished. Merge when it completes, e.g.
#   kubectl wait --for=condition=complete job/ashlar-sweep --timeout=24h
#   kubectl apply -f deploy/k8s/merge-job.yaml
# tools/tests/deploy.rs checks every document here against the Kubernetes API types.
---
# The shared output volume: ReadWriteMany, so every shard's pod (on any node) writes into it.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: ashlar-out
  labels:
    app.kubernetes.io/name: ashlar
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: ashlar-sweep
  labels:
    app.kubernetes.io/name: ashlar
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 3
  maxFailedIndexes: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: ashlar
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: ghcr.io/example/ashlar:latest
          args: ["batch", "run", "/manifests/example.toml", "--out", "/out", "--shards", "8"]
          env:
            - name: LP_NUM_THREADS
              value: "4"
          resources:
            requests:
              cpu: "4"
              memory: 8Gi
            limits:
              memory: 8Gi
              # On GPU nodes (NVIDIA device plugin), request one GPU instead of the CPU driver
              # (a quantity is a string; the test checks this variant too):
              # nvidia.com/gpu: "1"
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        # The ReadWriteMany claim above (NFS, CephFS, a CSI object-store driver).
        - name: out
          persistentVolumeClaim:
            claimName: ashlar-out
