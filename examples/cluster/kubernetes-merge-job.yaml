# The merge after the Indexed Job: every shard folder is checked against its manifests
# (a truncated or missing trace is refused) and combined into one output folder.
apiVersion: batch/v1
kind: Job
metadata:
  name: subsim-nightly-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/subsim:latest
          workingDir: /work
          command: ["/bin/sh", "-c"]
          args:
            - >-
              subsim merge --out /shared/out/nightly /shared/shards/nightly/*
              && subsim report /shared/out/nightly
          volumeMounts:
            - {name: shared, mountPath: /shared}
      volumes:
        - name: shared
          persistentVolumeClaim: {claimName: subsim-shared}
