# A copvk batch as a Kubernetes Indexed Job on CPU nodes (lavapipe), one pod per shard
# (docs/batch.md). Each pod runs `copvk batch --list LIST -o OUT`; JOB_COMPLETION_INDEX (set by
# the Job controller) and COPVK_SHARD_COUNT (keep it equal to .spec.completions) pick its share.
# Applying the Job again after a failure skips every bundle already done.
apiVersion: batch/v1
kind: Job
metadata:
  name: copvk-batch
  labels:
    app.kubernetes.io/name: copvk
spec:
  completionMode: Indexed
  completions: 3
  parallelism: 3
  backoffLimit: 6
  template:
    metadata:
      labels:
        app.kubernetes.io/name: copvk
    spec:
      restartPolicy: OnFailure
      containers:
        - name: copvk
          image: copvk:latest
          command: ["copvk", "batch", "--list", "/data/bundles.txt", "-o", "/data/out",
                    "--progress", "lines"]
          env:
            - name: COPVK_SHARD_COUNT
              value: "3"
          resources:
            requests:
              cpu: "2"
              memory: 8Gi
            limits:
              memory: 16Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: copvk-data
