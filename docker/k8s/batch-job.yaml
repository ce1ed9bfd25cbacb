# An offline batch split over pods: an Indexed Job whose pod I renders the jobs with
# index = I (mod N) (tpps batch --shard I/N). N must equal spec.completions. Every shard
# writes into the same output directory (outputs and manifests are per job / per shard, so
# the shards do not collide) and a re-run skips completed outputs, so a failed pod's
# retry resumes. The volume (ReadWriteMany) holds /data/jobs.jsonl or a scenes directory.
apiVersion: batch/v1
kind: Job
metadata:
  name: tpps-batch
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 4
  backoffLimit: 16
  template:
    spec:
      restartPolicy: OnFailure
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: tpps
          image: tpps:latest
          # A shell, so that $JOB_COMPLETION_INDEX (set by Kubernetes for Indexed Jobs) expands.
          command: ["/bin/sh", "-c"]
          args:
            - exec tpps batch /data/jobs.jsonl -o /data/out --shard "$JOB_COMPLETION_INDEX/8" --format png
          env:
            - name: LP_NUM_THREADS
              valueFrom:
                resourceFieldRef: {containerName: tpps, resource: limits.cpu, divisor: "1"}
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: tpps-batch-data}
