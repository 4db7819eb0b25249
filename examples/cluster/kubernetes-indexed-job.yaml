# Kubernetes Indexed Job: 8 pods, each one shard, on a shared volume; then a merge Job.
#
#   kubectl apply -f examples/cluster/kubernetes-indexed-job.yaml
#   kubectl wait --for=condition=complete job/subsim-nightly --timeout=2h
#   kubectl apply -f examples/cluster/kubernetes-merge-job.yaml
#
# The pod gets K as JOB_COMPLETION_INDEX but is not told the number of completions, so N
# is passed as `--shard auto/8` (keep it equal to `completions`). A pod restarted after a
# node failure resumes its shard: `--resume` keeps the cases it completed.
apiVersion: batch/v1
kind: Job
metadata:
  name: subsim-nightly
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: subsim
          image: registry.example.com/subsim:latest
          workingDir: /work
          command: ["/bin/sh", "-c"]
          args:
            - >-
              subsim run campaigns/nightly.yaml --shard auto/8 --jobs 4 --traces failed
              --out /shared/shards/nightly/$JOB_COMPLETION_INDEX --resume
          resources:
            requests: {cpu: "4", memory: 2Gi}
          volumeMounts:
            - {name: shared, mountPath: /shared}
      volumes:
        - name: shared
          persistentVolumeClaim: {claimName: subsim-shared}
