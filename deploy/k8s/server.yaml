# The server: one per DDS domain (a second one would step down), its SQLite file on a persistent volume.
# The headless Service gives the pod the stable name cgpip-server-0.cgpip-server that the islands peer.
apiVersion: v1
kind: Service
metadata:
  name: cgpip-server
  labels:
    app.kubernetes.io/name: cgpip-server
    app.kubernetes.io/part-of: cgpip
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: cgpip-server
  ports:
    # Domain 0: unicast discovery at 7410 + 2i and data at 7411 + 2i for participant index i (docs/cluster.md).
    - name: dds-discovery
      protocol: UDP
      port: 7410
    - name: dds-data
      protocol: UDP
      port: 7411
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: cgpip-server
  labels:
    app.kubernetes.io/name: cgpip-server
    app.kubernetes.io/part-of: cgpip
spec:
  serviceName: cgpip-server
  replicas: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: cgpip-server
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cgpip-server
        app.kubernetes.io/part-of: cgpip
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      terminationGracePeriodSeconds: 30
      containers:
        - name: server
          image: cgpip:latest
          args: ["server", "--db", "/var/lib/cgpip/jobs.db", "--domain", "0"]
          env:
            - name: CYCLONEDDS_URI
              value: file:///etc/cgpip/server.xml
            - name: CGPIP_DOMAIN
              value: "0"
          resources:
            # Claims are verified on every core the server has (docs/cluster.md: islands per server).
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              memory: 4Gi
          readinessProbe:
            exec:
              command: ["cgpip", "status", "--domain", "0", "--timeout", "10"]
            initialDelaySeconds: 10
            periodSeconds: 30
            timeoutSeconds: 15
          volumeMounts:
            - name: data
              mountPath: /var/lib/cgpip
            - name: dds
              mountPath: /etc/cgpip
              readOnly: true
      volumes:
        - name: dds
          configMap:
            name: cgpip-dds
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 5Gi
