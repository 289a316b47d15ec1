# drcore as stateless replicas: every pod answers any request alone (no session, no cache, no
# volume), so the replica count is free and a request can go to, or be retried on, any pod.
# Build and push the image from the repository's Dockerfile, then set `image` below.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: drcore
  labels:
    app.kubernetes.io/name: drcore
    app.kubernetes.io/component: api
spec:
  replicas: 2
  revisionHistoryLimit: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: drcore
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: drcore
        app.kubernetes.io/component: api
    spec:
      # The server drains requests in flight for DRCORE_SHUTDOWN_TIMEOUT_S after SIGTERM.
      terminationGracePeriodSeconds: 45
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: drcore
          image: drcore:1.0.0
          imagePullPolicy: IfNotPresent
          ports:
            - name: http
              containerPort: 8000
              protocol: TCP
          env:
            # One worker per pod: scale with replicas (and the autoscaler), not workers.
            - name: DRCORE_WORKERS
              value: "1"
            - name: DRCORE_PORT
              value: "8000"
            - name: DRCORE_MAX_BATCH_ITEMS
              value: "10000"
            - name: DRCORE_SHUTDOWN_TIMEOUT_S
              value: "30"
            # With API keys: a Secret `drcore-api-keys` with a comma-separated `keys`.
            - name: DRCORE_API_KEYS
              valueFrom:
                secretKeyRef:
                  name: drcore-api-keys
                  key: keys
                  optional: true
          resources:
            # One 10,000-aircraft batch peaks near 165 MB; idle near 75 MB.
            requests:
              cpu: 500m
              memory: 256Mi
            limits:
              memory: 1Gi
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          lifecycle:
            # Time for the endpoints to drop the pod before it stops accepting connections.
            preStop:
              sleep:
                seconds: 5
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
