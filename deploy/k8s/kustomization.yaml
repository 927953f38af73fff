# kubectl apply -k deploy/k8s/ (after building the image; see docs/cluster.md).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - cyclonedds.yaml
  - server.yaml
  - islands.yaml
