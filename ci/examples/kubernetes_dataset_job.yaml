# A labelled dataset as a Kubernetes Indexed Job: pod i of N makes shard i+1 of N into
# a shared volume (ReadWriteMany claim `handloop-datasets`); after the Job completes,
# one more pod finalizes it:
#   kubectl apply -f ci/examples/kubernetes_dataset_job.yaml
#   kubectl wait --for=condition=complete job/handloop-dataset --timeout=2h
#   kubectl run handloop-finalize --rm -i --restart=Never \
#     --image=registry.example.com/handloop:COMMIT --overrides='...volume...' -- \
#     handloop dataset --finalize --verify --out /datasets/set1
# Items are pure functions of (config, seed, item): a pod that fails is retried
# (backoffLimitPerIndex) and resumes its shard where it stopped.
apiVersion: batch/v1
kind: Job
metadata:
  name: handloop-dataset
spec:
  completionMode: Indexed
  completions: 8          # N: keep equal to SHARDS
  parallelism: 8
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: dataset
          image: registry.example.com/handloop:COMMIT   # ci/examples/Dockerfile
          env:
            - {name: SHARDS, value: "8"}
            - {name: COUNT, value: "50000"}
          command: ["bash", "-c"]
          args:
            - >-
              handloop dataset --count $COUNT --out /datasets/set1
              --shard $((JOB_COMPLETION_INDEX + 1))/$SHARDS --threads 2
          resources:
            requests: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: datasets, mountPath: /datasets}
      volumes:
        - name: datasets
          persistentVolumeClaim:
            claimName: handloop-datasets
