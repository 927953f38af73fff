# Cyclone DDS for pod networks, which carry no multicast: every process listens on fixed ports
# (ParticipantIndex auto) and the islands reach the server at its stable StatefulSet name. The server needs
# no list of islands: it learns each one from the discovery message the island sends it, and answers it.
apiVersion: v1
kind: ConfigMap
metadata:
  name: cgpip-dds
  labels:
    app.kubernetes.io/part-of: cgpip
data:
  # Islands and clients outside the server's pod.
  island.xml: |
    <?xml version="1.0" encoding="UTF-8"?>
    <CycloneDDS xmlns="https://cdds.io/config">
      <Domain Id="any">
        <General><AllowMulticast>false</AllowMulticast></General>
        <Discovery>
          <ParticipantIndex>auto</ParticipantIndex>
          <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
          <Peers><Peer address="cgpip-server-0.cgpip-server"/></Peers>
        </Discovery>
      </Domain>
    </CycloneDDS>
  # The server, and `kubectl exec cgpip-server-0 -- cgpip status` beside it (hence localhost).
  server.xml: |
    <?xml version="1.0" encoding="UTF-8"?>
    <CycloneDDS xmlns="https://cdds.io/config">
      <Domain Id="any">
        <General><AllowMulticast>false</AllowMulticast></General>
        <Discovery>
          <ParticipantIndex>auto</ParticipantIndex>
          <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
          <Peers><Peer address="localhost"/></Peers>
        </Discovery>
      </Domain>
    </CycloneDDS>
