# The islands: scale with `kubectl scale deployment/cgpip-islands --replicas=N`. Each pod runs one island
# process with one island per requested CPU; the server shares the islands among its jobs.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: cgpip-islands
  labels:
    app.kubernetes.io/name: cgpip-islands
    app.kubernetes.io/part-of: cgpip
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: cgpip-islands
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cgpip-islands
        app.kubernetes.io/part-of: cgpip
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      # SIGTERM: the islands finish their generation and leave; the server moves their jobs at once.
      terminationGracePeriodSeconds: 30
      initContainers:
        # Cyclone resolves the server's name once, when the island starts: wait until the name exists.
        - name: wait-for-server
          image: cgpip:latest
          command: ["sh", "-c", "until getent hosts cgpip-server-0.cgpip-server; do echo waiting for the server; sleep 2; done"]
      containers:
        - name: island
          image: cgpip:latest
          args: ["island", "--threads", "4", "--cache-mb", "512", "--domain", "0", "--exit-without-server", "60"]
          env:
            - name: CYCLONEDDS_URI
              value: file:///etc/cgpip/island.xml
            - name: CGPIP_DOMAIN
              value: "0"
          resources:
            # One CPU per island (--threads), so that islands do not share cores.
            requests:
              cpu: "4"
              memory: 2Gi
            limits:
              cpu: "4"
              memory: 3Gi
          volumeMounts:
            - name: dds
              mountPath: /etc/cgpip
              readOnly: true
      volumes:
        - name: dds
          configMap:
            name: cgpip-dds
