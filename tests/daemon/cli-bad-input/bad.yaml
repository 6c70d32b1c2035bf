udp:
  pose_prot: 5600
