input:
  udp:
    bind_address: "192.0.2.1"
labels:
  source: none
odometry:
  features:
    mode: geometric
can:
  enabled: false
