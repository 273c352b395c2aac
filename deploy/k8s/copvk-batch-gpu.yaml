# A copvk batch as a Kubernetes Indexed Job on NVIDIA GPU nodes, one pod and one GPU per shard
# (docs/batch.md). NVIDIA's container toolkit mounts the driver and its Vulkan ICD into the pod
# when NVIDIA_DRIVER_CAPABILITIES includes "graphics"; copvk then picks the GPU over lavapipe.
apiVersion: batch/v1
kind: Job
metadata:
  name: copvk-batch-gpu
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
      runtimeClassName: nvidia
      containers:
        - name: copvk
          image: copvk:latest
          command: ["copvk", "batch", "--list", "/data/bundles.txt", "-o", "/data/out",
                    "--progress", "lines"]
          env:
            - name: COPVK_SHARD_COUNT
              value: "3"
            - name: NVIDIA_VISIBLE_DEVICES
              value: all
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: compute,utility,graphics
          resources:
            requests:
              cpu: "2"
              memory: 8Gi
            limits:
              memory: 16Gi
              nvidia.com/gpu: 1
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: copvk-data
