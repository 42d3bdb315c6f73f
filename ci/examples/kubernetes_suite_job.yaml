# The regression suite as a Kubernetes Indexed Job: pod i of N runs
# `handloop suite --shard (i+1)/N` into a shared volume; a second Job merges the
# shards and compares the result with the committed baseline. ci/README.md has the
# steps (image from ci/examples/Dockerfile, a ReadWriteMany volume, the order).
#
#   kubectl apply -f ci/examples/kubernetes_suite_job.yaml          # the shards
#   kubectl wait --for=condition=complete job/handloop-suite --timeout=30m
#   kubectl apply -f ci/examples/kubernetes_merge_job.yaml           # merge + compare
apiVersion: batch/v1
kind: Job
metadata:
  name: handloop-suite
spec:
  completionMode: Indexed
  completions: 4        # N: keep equal to SHARDS below
  parallelism: 4
  backoffLimit: 0       # a failed shard is a result to look at, not to retry
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: suite
          image: registry.example.com/handloop:COMMIT   # built from ci/examples/Dockerfile
          env:
            - name: SHARDS
              value: "4"
          command: ["bash", "-c"]
          # JOB_COMPLETION_INDEX is 0-based; shards are 1-based. Exit 1 (a verdict not
          # as expected) still leaves a report for the merge, so it counts as done.
          args:
            - >-
              k=$((JOB_COMPLETION_INDEX + 1));
              handloop suite /opt/handloop/scenarios --report /results/shard-$k
              --shard $k/$SHARDS --threads 2 --overwrite || [ $? -eq 1 ]
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: handloop-results   # ReadWriteMany, shared by the shards
