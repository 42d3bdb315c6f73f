# Second step of ci/examples/kubernetes_suite_job.yaml: joins the shards and compares
# the merged report with the baseline baked into the image. The Job fails (exit 1)
# when a verdict is not as expected or accuracy regressed; /results/compare.md is the
# markdown for a review comment.
apiVersion: batch/v1
kind: Job
metadata:
  name: handloop-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/handloop:COMMIT
          command: ["bash", "-c"]
          args:
            - >-
              handloop merge /results/shard-* --report /results/merged --overwrite;
              merged=$?;
              handloop compare /opt/handloop/scenarios/baselines/report.json /results/merged
              --markdown /results/compare.md;
              compared=$?;
              exit $(( merged > compared ? merged : compared ))
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: handloop-results
