# The replicas' shared store: a cache, not a database. Every entry can be sent again by a
# client (a mesh by its content), so no persistence, a single pod, and LRU eviction at the
# memory bound instead of refused writes. No password: only the cluster network reaches
# it (add --requirepass, a Secret and QUADGRASP_STORE_PASSWORD_FILE, or a NetworkPolicy,
# where that network is shared).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: quadgrasp-redis
  labels: {app.kubernetes.io/name: quadgrasp-redis}
spec:
  replicas: 1
  # Two Redis pods would be two stores that disagree: replace, never overlap.
  strategy: {type: Recreate}
  selector:
    matchLabels: {app.kubernetes.io/name: quadgrasp-redis}
  template:
    metadata:
      labels: {app.kubernetes.io/name: quadgrasp-redis}
    spec:
      automountServiceAccountToken: false
      securityContext:
        # The official image's redis user.
        runAsNonRoot: true
        runAsUser: 999
        runAsGroup: 999
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: redis
          image: redis:7-bookworm
          imagePullPolicy: IfNotPresent
          args: ["redis-server", "--maxmemory", "1gb", "--maxmemory-policy", "allkeys-lru",
                 "--save", "", "--appendonly", "no"]
          ports:
            - {name: redis, containerPort: 6379}
          readinessProbe:
            exec: {command: ["sh", "-c", "redis-cli ping | grep -q PONG"]}
            periodSeconds: 5
          livenessProbe:
            tcpSocket: {port: redis}
            periodSeconds: 10
          resources:
            # maxmemory counts the data only: leave room for fragmentation and buffers.
            requests: {cpu: 250m, memory: 1280Mi}
            limits: {memory: 1536Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
          volumeMounts:
            # Its working directory; nothing is written there without persistence.
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          emptyDir: {}
---
apiVersion: v1
kind: Service
metadata:
  name: quadgrasp-redis
  labels: {app.kubernetes.io/name: quadgrasp-redis}
spec:
  type: ClusterIP
  selector: {app.kubernetes.io/name: quadgrasp-redis}
  ports:
    - {name: redis, port: 6379, targetPort: redis}
