# tpps render service: N stateless replicas, each one process with one render thread.
#   kubectl apply -f docker/k8s/        (image: build docker/Dockerfile, push, set below)
apiVersion: apps/v1
kind: Deployment
metadata:
  name: tpps
  labels: {app.kubernetes.io/name: tpps}
spec:
  replicas: 3
  selector:
    matchLabels: {app.kubernetes.io/name: tpps}
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}
  template:
    metadata:
      labels: {app.kubernetes.io/name: tpps}
    spec:
      # Longer than --max-deadline-ms: on SIGTERM tpps finishes every accepted request.
      terminationGracePeriodSeconds: 75
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: tpps
          image: tpps:latest
          imagePullPolicy: IfNotPresent
          args: ["serve", "--host", "0.0.0.0", "--port", "8080", "--queue", "8",
                 "--deadline-ms", "10000", "--max-deadline-ms", "60000", "--threads", "32"]
          ports:
            - {name: http, containerPort: 8080}
          env:
            # llvmpipe: one rasterizer thread per core of this pod's CPU limit (it would
            # otherwise start one per node core and fight the CFS quota).
            - name: LP_NUM_THREADS
              valueFrom:
                resourceFieldRef: {containerName: tpps, resource: limits.cpu, divisor: "1"}
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
            # On GPU nodes (NVIDIA device plugin) add: limits: {nvidia.com/gpu: 1} and
            # env NVIDIA_DRIVER_CAPABILITIES=graphics,compute,utility (set in the image).
          # /readyz: 200 once the GL context is up, 503 while starting or rebuilding it.
          # /livez: 200 while the process answers (a context rebuild is not a reason to restart).
          startupProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 1
          livenessProbe:
            httpGet: {path: /livez, port: http}
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          lifecycle:
            # Let the Service drop this pod from its endpoints before SIGTERM arrives.
            preStop:
              exec: {command: ["sleep", "5"]}
