# quadgrasp on Kubernetes: `kubectl apply -f docker/k8s/` (with redis.yaml, the shared store).
# The image is the one docker/Dockerfile builds (`docker build -f docker/Dockerfile -t
# quadgrasp:latest .`), loaded into the cluster's nodes (kind load / minikube image load)
# or pushed to a registry the cluster pulls from, then named here.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: quadgrasp
  labels: {app.kubernetes.io/name: quadgrasp}
spec:
  replicas: 3
  selector:
    matchLabels: {app.kubernetes.io/name: quadgrasp}
  strategy:
    type: RollingUpdate
    # Never below the current capacity during a rollout: a new pod is ready before an old
    # one is told to drain.
    rollingUpdate: {maxSurge: 1, maxUnavailable: 0}
  template:
    metadata:
      labels: {app.kubernetes.io/name: quadgrasp}
    spec:
      # preStop (5 s) and the server's drain (--grace-seconds 40) both count against this.
      terminationGracePeriodSeconds: 45
      automountServiceAccountToken: false
      securityContext:
        # The Dockerfile's USER is a name (quadgrasp, uid 10001): the kubelet cannot check a
        # name for runAsNonRoot, and refuses to start the pod, unless the uid is given.
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: quadgrasp
          image: quadgrasp:latest
          imagePullPolicy: IfNotPresent
          command: ["quadgrasp", "serve"]
          env:
            - {name: QUADGRASP_LISTEN, value: "0.0.0.0:8080"}
            # One compute thread per requested core.
            - {name: QUADGRASP_WORKERS, value: "2"}
            - {name: QUADGRASP_STORE, value: "redis://quadgrasp-redis:6379/0"}
            # The pod name, so that X-Quadgrasp-Replica matches `kubectl get pods`.
            - name: QUADGRASP_REPLICA_NAME
              valueFrom:
                fieldRef: {fieldPath: metadata.name}
            # With an API key (a Secret quadgrasp-api-key with key `key`):
            # - {name: QUADGRASP_API_KEY_FILE, value: /run/secrets/quadgrasp/key}
          ports:
            - {name: http, containerPort: 8080}
          startupProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 1
            failureThreshold: 30
          # /readyz is 503 while draining (take no new requests) or saturated (every compute
          # slot busy: shed load to the other pods for a while); it stays 200 ("degraded")
          # without Redis, so that a store outage does not empty the Service.
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          # Liveness only asks whether the process answers: a busy pod is not restarted.
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            preStop:
              # The pod's removal from the Service's endpoints and SIGTERM happen at the same
              # time; kube-proxy and ingresses learn of the removal a few seconds later and
              # keep sending new connections until then. Serving normally for 5 s before the
              # drain starts lets them catch up instead of those connections being refused.
              exec: {command: ["sleep", "5"]}
          resources:
            # Two cores requested, so the scheduler gives each pod two of its own (matching
            # QUADGRASP_WORKERS). No CPU limit: CFS throttling would only add latency.
            requests: {cpu: "2", memory: 1Gi}
            # The cache (256 MiB), bodies in flight (128 MiB) and the import workers
            # (children of the server, so in the same cgroup) fit under this.
            limits: {memory: 1536Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
          volumeMounts:
            # The server writes no files; a scratch /tmp in case a library wants one.
            - {name: tmp, mountPath: /tmp}
            # - {name: api-key, mountPath: /run/secrets/quadgrasp, readOnly: true}
      volumes:
        - name: tmp
          emptyDir: {sizeLimit: 64Mi}
        # - name: api-key
        #   secret: {secretName: quadgrasp-api-key}
---
apiVersion: v1
kind: Service
metadata:
  name: quadgrasp
  labels: {app.kubernetes.io/name: quadgrasp}
spec:
  type: ClusterIP
  selector: {app.kubernetes.io/name: quadgrasp}
  ports:
    - {name: http, port: 80, targetPort: http}
---
# Voluntary disruptions (node drains, cluster upgrades) leave at least one pod serving.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: quadgrasp
spec:
  minAvailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: quadgrasp}
---
# Optional: more pods when the average CPU use passes 70 % of the request (needs the
# metrics server). Compute is CPU-bound, so CPU is the signal; the shared store is what
# lets a new pod answer `mesh_id` requests for meshes another pod received. While it is
# in place, each `kubectl apply` of the Deployment above resets the count to its
# `replicas: 3` until the HPA corrects it: drop that line once the HPA manages the count.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: quadgrasp
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: quadgrasp}
  minReplicas: 3
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
