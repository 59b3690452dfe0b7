# The merge after deploy/k8s/indexed-job.yaml completes: one pod on the same ReadWriteMany
# claim checks every job of the plan is there once with its checksum and writes batch.json,
# bench.json and index.html next to the shards' outputs. It fails (and names the missing
# jobs in its log) when the sweep is incomplete.
#   kubectl wait --for=condition=complete job/ashlar-sweep --timeout=24h
#   kubectl apply -f deploy/k8s/merge-job.yaml && kubectl logs -f job/ashlar-merge
apiVersion: batch/v1
kind: Job
metadata:
  name: ashlar-merge
  labels:
    app.kubernetes.io/name: ashlar
spec:
  backoffLimit: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: ashlar
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: ghcr.io/example/ashlar:latest
          args: ["batch", "merge", "/out"]
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: ashlar-out
