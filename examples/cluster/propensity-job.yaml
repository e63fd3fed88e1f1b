# Squeal propensity as a Kubernetes Indexed Job: pod K (JOB_COMPLETION_INDEX) runs shard K of
# N = completions and writes it to a shared volume; merge afterwards with
#
#   squeal propensity --merge /shards/shard-*.json --json > propensity.json
#
# (e.g. `kubectl exec` into any pod that mounts the volume, or a second Job). Every pod runs the
# same brake, scatter, --samples, --seed, --method and criterion: the shards are slices of one
# deterministic run, so the merge equals the single-machine summary bit for bit. The image is any
# image with the `squeal` binary (`cargo install --path .`) and the two TOML files in /work.
apiVersion: batch/v1
kind: Job
metadata:
  name: squeal-propensity
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example/brake-squeal:latest
          resources:
            requests: { cpu: "4", memory: 512Mi }
            limits: { cpu: "4", memory: 1Gi }
          command: ["/bin/sh", "-c"]
          args:
            - >-
              squeal propensity --spec /work/brake.toml --scatter /work/scatter.toml
              --samples 1000000 --seed 2026 --method sobol --threads 4
              --shard "${JOB_COMPLETION_INDEX}/16" > "/shards/shard-${JOB_COMPLETION_INDEX}.json.part"
              && mv "/shards/shard-${JOB_COMPLETION_INDEX}.json.part" "/shards/shard-${JOB_COMPLETION_INDEX}.json"
          volumeMounts:
            - { name: shards, mountPath: /shards }
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: squeal-shards
