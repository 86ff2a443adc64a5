# An `ldy generate` run on Kubernetes (docs/cluster.md): an Indexed Job with
# one pod per shard (the shard is the pod's JOB_COMPLETION_INDEX), and a
# merge Job that waits until every shard is finished, merges them and
# validates the result. Both mount one ReadWriteMany volume at /data.
#
#   kubectl apply -f scripts/cluster/k8s-generate.yaml
#   kubectl wait --for=condition=complete job/ldy-merge --timeout=24h
#
# To change the run, edit LDY_SCENE, LDY_SEED, LDY_OUT and LDY_SHARDS in both
# Jobs (the same values), `completions`, `parallelism` (how many pods at
# once) and the image (scripts/cluster/Dockerfile, pushed to your registry).
# A pod that fails is restarted for the same index and continues its shard
# (--resume); so is a pod that runs twice.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: ldy-data
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 100Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: ldy-generate
  labels: {app: ldy, step: generate}
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 48
  template:
    metadata:
      labels: {app: ldy, step: generate}
    spec:
      restartPolicy: OnFailure
      containers:
        - name: generate
          image: ldy:latest
          command: ["/bin/sh", "-c"]
          args:
            - exec /opt/ldy/scripts/cluster/generate-shard.sh "$LDY_SCENE" "$LDY_OUT" "$LDY_SEED"
              "$JOB_COMPLETION_INDEX" "$LDY_SHARDS"
          env:
            - {name: LDY_SCENE, value: /opt/ldy/scenes/ddronec-db2.yaml}
            - {name: LDY_SEED, value: "7"}
            - {name: LDY_OUT, value: /data/db2}
            - {name: LDY_SHARDS, value: "16"}
            - {name: LDY_THREADS, value: "2"}
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: ldy-data}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: ldy-merge
  labels: {app: ldy, step: merge}
spec:
  completions: 1
  parallelism: 1
  backoffLimit: 4
  template:
    metadata:
      labels: {app: ldy, step: merge}
    spec:
      restartPolicy: OnFailure
      initContainers:
        - name: wait-for-shards
          image: ldy:latest
          command: ["/bin/sh", "-c"]
          args: ['exec /opt/ldy/scripts/cluster/wait-for-shards.sh "$LDY_OUT" "$LDY_SHARDS" 60']
          env:
            - {name: LDY_OUT, value: /data/db2}
            - {name: LDY_SHARDS, value: "16"}
          resources:
            requests: {cpu: 100m, memory: 64Mi}
          volumeMounts:
            - {name: data, mountPath: /data}
      containers:
        - name: merge
          image: ldy:latest
          command: ["/bin/sh", "-c"]
          args: ['exec /opt/ldy/scripts/cluster/merge-shards.sh "$LDY_OUT" "$LDY_SHARDS"']
          env:
            - {name: LDY_OUT, value: /data/db2}
            - {name: LDY_SHARDS, value: "16"}
          resources:
            requests: {cpu: "1", memory: 2Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: ldy-data}
