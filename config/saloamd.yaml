# saloamd configuration: every key with its unit and default. An absent key keeps its default;
# unknown keys and bad values are refused at start-up, naming the key and line.
# This file is `saloamd --print-default-config` (a test keeps the two equal).

# The process itself.
process:
  # Lock memory (mlockall) so that no hot thread takes a page fault; done only with CAP_IPC_LOCK
  # or an unlimited RLIMIT_MEMLOCK (the unit's LimitMEMLOCK=infinity), else a warning. Default:
  # true.
  lock_memory: true
  # Run the receiver, decoder and mapping threads as SCHED_BATCH: their wake-ups then never
  # preempt the labeller and odometry, which the pose waits for (a cut in latency; same poses).
  # Default: true.
  batch_background_threads: true

# The LiDAR.
sensor:
  # Sensor model (all use the 1206-byte data packet). One of: hdl64e-s2, hdl64e-s2.1, hdl64e-s3,
  # hdl32e, vlp16. Default: hdl64e-s2.
  model: hdl64e-s2
  # Return mode the sensor is set to (dual: HDL-64E S3, HDL-32E, VLP-16). One of: strongest,
  # last, dual. Default: strongest.
  return_mode: strongest
  # Calibration of this unit, ROS YAML or Velodyne db.xml, relative to this file; "" = the
  # nominal calibration of the model built into saloamd (logged as a warning). Default: "".
  calibration: ""

# Packet input and the queue to the decoder.
input:
  # Where packets come from: the live sensor (udp) or a capture (pcap). One of: udp, pcap.
  # Default: udp.
  source: udp

  # Live packets from the sensor (input.source: udp).
  udp:
    # Local IPv4 address to bind (0.0.0.0: all; a multicast group to receive it). Default:
    # "0.0.0.0".
    bind_address: "0.0.0.0"
    # UDP port the sensor sends data packets to. Range: 1 to 65535. Default: 2368.
    port: 2368
    # Accept packets only from this IPv4 address; "" = any sender (others are counted as
    # foreign). Default: "".
    sensor_address: ""
    # Accept packets only from this source port; 0 = any. Range: 0 to 65535. Default: 0.
    sensor_port: 0
    # IPv4 multicast group to join; "" = unicast/broadcast. Default: "".
    multicast_group: ""
    # Address of the local interface to join the group on. Default: "0.0.0.0".
    multicast_interface: "0.0.0.0"
    # SO_RCVBUF request, bytes (8 MiB is about 2 s of HDL-64E S2 traffic; capped by
    # net.core.rmem_max). Range: 65536 to 2147483647. Default: 8388608.
    receive_buffer_bytes: 8388608
    # Datagrams per recvmmsg call. Range: 1 to 1024. Default: 32.
    batch_size: 32

  # Replay of a capture (input.source: pcap, or the --pcap option).
  pcap:
    # Capture to replay (.pcap or .pcapng), relative to this file. Default: "".
    path: ""
    # Replay speed: capture (as recorded), max (as fast as the pipeline goes) or a factor such
    # as 2. Default: "capture".
    rate: "capture"
    # Start again at the end of the capture. Default: false.
    loop: false
    # UDP destination port of the data packets in the capture; 0 = any. Range: 0 to 65535.
    # Default: 2368.
    port: 2368
  # Packets queued between receiver and decoder, a power of two (8192: 2.4 s of HDL-64E S2).
  # Range: 16 to 1048576. Default: 8192.
  ring_packets: 8192
  # Live input: which packet a full ring drops (drop-oldest keeps the freshest data). One of:
  # drop-oldest, drop-newest. Default: drop-oldest.
  ring_policy: drop-oldest
  # Longest wait of the receiver for a packet, ms (bounds shutdown and heartbeat). Range: 1 to
  # 1000. Default: 50.
  read_timeout_ms: 50

# Packet decoding (drivers/velodyne, docs/velodyne.md).
decoder:
  # Returns nearer than this are dropped (sensor cover, roof), m. Range: 0 to 10. Default: 0.9.
  min_range_m: 0.9
  # Returns farther than this are dropped, m. Range: 1 to 131. Default: 131.
  max_range_m: 131
  # Focal-distance unit of the intensity correction: the manual's (cm) or the ROS driver's (m).
  # One of: velodyne-manual, ros-driver. Default: velodyne-manual.
  intensity: velodyne-manual
  # HDL-32E/VLP-16: take the return mode from packet byte 1204. Default: true.
  follow_packet_return_mode: true
  # HDL-64E: follow the return mode stated by the status stream. Default: true.
  follow_status_return_mode: true

# Packets to scans, one per revolution.
assembler:
  # Azimuth where scans start, 0.01 deg (18000: behind the vehicle). Range: 0 to 35999. Default:
  # 18000.
  cut_azimuth_cdeg: 18000
  # Close the open scan after this long without packets, ms. Range: 10 to 10000. Default: 300.
  stall_timeout_ms: 300
  # Device time may advance at most this much between packets, ms; more is a time jump. Range: 1
  # to 10000. Default: 50.
  max_time_gap_ms: 50
  # A scan longer than this (device time) is closed as a stall, ms. Range: 50 to 10000. Default:
  # 1000.
  max_scan_duration_ms: 1000
  # Pass on scans that did not start at the cut (the first, after a stall); odometry expects
  # whole turns. Default: false.
  emit_partial_scans: false
  # Points reserved per scan (one allocation per scan). Range: 1000 to 10000000. Default:
  # 140000.
  reserve_points: 140000

# Point-wise semantic labels (the S in S-ALOAM).
labels:
  # rules: the rule-based labeller; sidecar: the label file of a simulated capture; none: plain
  # A-LOAM. One of: rules, sidecar, none. Default: rules.
  source: rules
  # Label sidecar for labels.source sidecar, relative to this file. Default: "".
  sidecar: ""
  # labels.source rules: threads per scan (2: a helper thread names the ground while the
  # labeller's own thread names the segments, which cuts the latency; same labels). Range: 1 to
  # 2. Default: 2.
  threads: 2
  # labels.source rules: the scan is labelled in parts, each an arc of azimuth from the scan's
  # first firing, labelled with part_margin_deg of the returns either side of it: the parts
  # before the last while the rest of the scan arrives, so that the pose waits for the last part
  # only. Where each part ends, degrees, increasing; "" = the whole scan at its end. The road is
  # seeded straight ahead and behind (with the cut behind the vehicle, 18000: 180 and 0 or 360)
  # and grows on from a part's margins into the next part. Default: "150 310".
  parts_deg: "150 310"
  # labels.source rules: returns either side of a part labelled with it, degrees (a segment that
  # reaches past them is named from the part it shows). Range: 0 to 90. Default: 20.
  part_margin_deg: 20

# The method's first half: filter 1, features, scan-to-scan odometry (docs/odometry.md).
odometry:
  # 2: a helper thread takes half of filter 1's gates, of the rings' features and of the
  # correspondence searches, which cuts the pose's latency (same features and poses); 1: all on
  # the odometry thread. Range: 1 to 2. Default: 2.
  threads: 2

  # Filter 1: range gates and labels (core/preprocess).
  filter:
    # Drop points labelled unlabeled (0). Default: true.
    drop_unlabeled: true
    # Nearer points are the ego vehicle and are dropped, m. Range: 0 to 50. Default: 5.
    min_range_m: 5
    # Farther points are dropped, m. Range: 1 to 131. Default: 120.
    max_range_m: 120
    # Dual return: also keep the last returns. Default: false.
    keep_second_returns: false
    # Labels without motion: movable points closer than this form one cluster, m. Range: 0.05 to
    # 5. Default: 0.5.
    movable_cluster_tolerance_m: 0.5
    # Labels without motion: smaller movable clusters are noise and dropped. Range: 1 to 100000.
    # Default: 15.
    min_movable_cluster_points: 15

  # Edge and plane features (core/features).
  features:
    # semantic: labels choose edge and plane candidates (S-ALOAM); geometric: curvature alone
    # (A-LOAM). One of: semantic, geometric. Default: semantic.
    mode: semantic
    # Equal index ranges per ring. Range: 1 to 64. Default: 6.
    sectors_per_ring: 6
    # Sharp edges per sector. Range: 1 to 1000. Default: 2.
    max_sharp_per_sector: 2
    # Less-sharp edges per sector, sharp included. Range: 1 to 10000. Default: 20.
    max_edges_per_sector: 20
    # Flat points per sector. Range: 1 to 1000. Default: 4.
    max_flat_per_sector: 4
    # Curvature above: edge, below: plane, m^2. Range: 1e-06 to 100. Default: 0.1.
    curvature_threshold_m2: 0.1
    # Neighbour suppression stops at a squared gap above this, m^2. Range: 1e-06 to 100.
    # Default: 0.05.
    suppression_gap_m2: 0.05
    # Voxel of the less-flat points, m. Range: 0.01 to 5. Default: 0.2.
    plane_voxel_m: 0.2
    # Semantic mode: voxel of the less-flat ground points, m. Range: 0.01 to 5. Default: 0.4.
    ground_voxel_m: 0.4
    # Semantic mode: also apply the curvature threshold to labelled candidates. Default: false.
    semantic_curvature_gate: false
    # Semantic mode: static movable objects (parked cars) are edge and plane candidates.
    # Default: false.
    movable_as_features: false

  # Scan-to-scan odometry (core/odometry).
  frame_to_frame:
    # Deskew with the per-point firing times. Default: true.
    deskew: true
    # predicted: constant-velocity re-projection then a rigid solve; joint-aloam: A-LOAM's
    # in-sweep residuals. One of: predicted, joint-aloam. Default: predicted.
    deskew_model: predicted
    # Correspondence gate, m^2. Range: 0.01 to 1000. Default: 25.
    max_squared_distance_m2: 25
    # Second and third points within this many rings. Range: 1 to 16. Default: 2.
    nearby_rings: 2
    # Huber loss scale, m. Range: 0.0001 to 10. Default: 0.1.
    huber_m: 0.1
    # Association and solve rounds (at most, with reassociate_step_m). Range: 1 to 20. Default:
    # 2.
    rounds: 2
    # Ceres iterations per round. Range: 1 to 100. Default: 4.
    iterations_per_round: 4
    # Rounds the first solve (no velocity yet) runs at least. Range: 1 to 50. Default: 4.
    rounds_without_velocity: 4
    # Rounds the first solve runs at most, while a round still moves the estimate. Range: 1 to
    # 1000. Default: 100.
    max_rounds_without_velocity: 100
    # The first solve has converged when a round moves the estimate by less (translation plus
    # rotation at 10 m), m. Range: 1e-06 to 1. Default: 0.01.
    converged_step_m: 0.01
    # A later solve stops after a round that moves the estimate by less (as converged_step_m);
    # 0: A-LOAM's fixed rounds. 0.03 cuts the pose's latency by about 2 ms, but costs the
    # highway drive 5 % t_err (BENCHMARK.md ## Mapping), m. Range: 0 to 1. Default: 0.
    reassociate_step_m: 0
    # Flag the pose when fewer correspondences are found. Range: 0 to 100000. Default: 10.
    warn_below_correspondences: 10
    # A scan with fewer features is not used: the pose holds. Range: 1 to 100000. Default: 10.
    min_features: 10
    # A direction whose information eigenvalue is below this is degenerate (about: constraints).
    # Range: 0 to 1000000000. Default: 20.
    min_eigenvalue: 20
    # Rotations are weighed as the displacement they cause at this distance, m. Range: 0.1 to
    # 1000. Default: 10.
    rotation_lever_m: 10

# The method's second half: frame-to-map and filter 2, on its own thread (docs/mapping.md).
mapping:
  # Off: the poses are odometry alone (dead reckoning). Default: true.
  enabled: true
  # 2: filter 2's visibility image is built on a helper thread while the scan is registered
  # (same map and poses); 1: all on the mapping thread. Range: 1 to 2. Default: 2.
  threads: 2
  # Down-sampling of the scan's edges before matching, m. Range: 0.01 to 10. Default: 0.4.
  edge_voxel_m: 0.4
  # ... of its planes, m. Range: 0.01 to 10. Default: 0.8.
  plane_voxel_m: 0.8
  # 5 nearest neighbours accepted if the 5th is closer than this, m^2. Range: 0.01 to 100.
  # Default: 1.
  max_fifth_squared_m2: 1
  # k-d trees hold map points within sqrt(max_fifth_squared_m2) + this of a feature; negative:
  # the whole local map, m. Range: -1 to 100. Default: 1.
  footprint_margin_m: 1
  # Association and solve rounds. Range: 1 to 20. Default: 2.
  rounds: 2
  # A later round keeps a correspondence when its feature moved less than this, m. Range: 0 to
  # 10. Default: 0.05.
  research_distance_m: 0.05
  # Ceres iterations per round. Range: 1 to 100. Default: 4.
  iterations_per_round: 4
  # Huber loss scale, m. Range: 0.0001 to 10. Default: 0.1.
  huber_m: 0.1
  # Solve only with more local edge points. Range: 0 to 1000000. Default: 10.
  min_local_edges: 10
  # ... and more local plane points. Range: 0 to 1000000. Default: 50.
  min_local_planes: 50
  # Flag the pose when a round finds fewer correspondences. Range: 0 to 100000. Default: 10.
  warn_below_correspondences: 10

  # Line and plane tests of the 5 neighbours.
  fit:
    # A line if the largest scatter eigenvalue exceeds this times the second. Range: 1 to 1000.
    # Default: 3.
    line_eigen_ratio: 3
    # The residual's points: centroid +- this, m. Range: 0.001 to 10. Default: 0.1.
    line_half_length_m: 0.1
    # A plane if every neighbour is within this of it, m. Range: 0.001 to 10. Default: 0.2.
    plane_max_distance_m: 0.2

  # Degenerate directions of mapping's solve.
  degeneracy:
    # A direction whose information eigenvalue is below this is degenerate (about: constraints).
    # Range: 0 to 1000000000. Default: 20.
    min_eigenvalue: 20
    # Rotations are weighed as the displacement they cause at this distance, m. Range: 0.1 to
    # 1000. Default: 10.
    rotation_lever_m: 10

  # The cube map (A-LOAM's window).
  map:
    # Cube edge of the map window, m. Range: 1 to 1000. Default: 50.
    cube_m: 50
    # Cubes of the window along x. Range: 3 to 201. Default: 21.
    width: 21
    # Cubes of the window along y. Range: 3 to 201. Default: 21.
    height: 21
    # Cubes of the window along z. Range: 3 to 201. Default: 11.
    depth: 11
    # Re-centre the window when the sensor is this close to a border, cubes. Range: 1 to 100.
    # Default: 3.
    recentre_margin: 3
    # Local map: cubes either side of the sensor along x. Range: 0 to 100. Default: 2.
    local_half_width: 2
    # Local map: cubes either side along y. Range: 0 to 100. Default: 2.
    local_half_height: 2
    # Local map: cubes either side along z. Range: 0 to 100. Default: 1.
    local_half_depth: 1
    # Cubes farther than this from the sensor's (x or y) are freed (bounded memory), cubes.
    # Range: 0 to 100. Default: 4.
    retain_half_width: 4
    # Voxel of the edge map, m. Range: 0.01 to 10. Default: 0.4.
    edge_voxel_m: 0.4
    # Voxel of the plane map, m. Range: 0.01 to 10. Default: 0.8.
    plane_voxel_m: 0.8
    # A voxel's centroid counts as at most this many points when new points merge into it.
    # Range: 1 to 100000. Default: 1.
    merge_weight_cap: 1

  # Filter 2: map points of moving objects are removed (docs/mapping.md).
  dynamic_filter:
    # Filter 2 on: map points seen through or relabelled lose stability and go. Default: true.
    enabled: true
    # A supporting correspondence's residual after the solve is below this, m. Range: 0 to 10.
    # Default: 0.3.
    max_support_residual_m: 0.3
    # A movable cluster is inserted at once when this share of its features is supported. Range:
    # 0 to 1. Default: 0.5.
    min_supported_fraction: 0.5
    # Pending clusters without evidence this long are dropped, scans. Range: 0 to 1000. Default:
    # 3.
    pending_max_scans: 3
    # Stability of a new map point, log-odds. Range: -100 to 100. Default: 0.
    initial_log_odds: 0
    # Added when seen again at its range with its label group, log-odds. Range: 0 to 100.
    # Default: 0.4.
    hit_log_odds: 0.4
    # Subtracted when a ray passed through it to a farther return, log-odds. Range: 0 to 100.
    # Default: 0.5.
    see_through_log_odds: 0.5
    # Subtracted: another label at a movable point's range, log-odds. Range: 0 to 100. Default:
    # 1.
    movable_label_penalty: 1
    # Subtracted: another label at a static point's range, log-odds. Range: 0 to 100. Default:
    # 0.
    static_label_penalty: 0
    # Stability cap, log-odds. Range: 0 to 1000. Default: 3.
    max_log_odds: 3
    # Stability cap of movable-class points, log-odds. Range: 0 to 1000. Default: 1.
    movable_max_log_odds: 1
    # Points below are deleted, log-odds. Range: -1000 to 0. Default: -1.
    delete_below_log_odds: -1
    # "At its range": within this ..., m. Range: 0 to 10. Default: 0.3.
    range_margin_m: 0.3
    # ... plus this share of the point's range. Range: 0 to 1. Default: 0.02.
    range_margin_fraction: 0.02
    # Map points farther from the sensor are not scored, m. Range: 1 to 200. Default: 60.
    max_check_range_m: 60

  # The range image filter 2 reads.
  visibility:
    # Column width, deg. Range: 0.01 to 10. Default: 0.4.
    azimuth_bin_deg: 0.4
    # Closer returns are ignored, m. Range: 0 to 50. Default: 2.
    min_range_m: 2
    # Farther returns are ignored, m. Range: 1 to 200. Default: 120.
    max_range_m: 120
    # Every n-th return of a ring estimates the ring's elevation. Range: 1 to 1000. Default: 8.
    elevation_sample_stride: 8

# The published pose: map correction * odometry, its covariance and flags.
pose:
  # Standard deviation of one point residual (covariance scale), m. Range: 0.0001 to 10.
  # Default: 0.05.
  residual_sigma_m: 0.05
  # Variance of a direction nothing constrains, m^2 or rad^2. Range: 1 to 1000000000000.
  # Default: 10000.
  max_variance: 10000
  # Lever of the information's rotation scaling, m. Range: 0.1 to 1000. Default: 10.
  rotation_lever_m: 10
  # A map correction older than this marks the pose mapping-lagging, scans. Range: 0 to 1000.
  # Default: 2.
  max_correction_age_scans: 2

# Odometry and mapping threads.
pipeline:
  # real-time drops scans when a stage lags; lockstep never drops (replays); auto: lockstep only
  # for a pcap at rate max. One of: auto, real-time, lockstep. Default: auto.
  mode: auto
  # Scans queued between decoder and labeller (power of two). Range: 1 to 64. Default: 4.
  scan_queue: 4
  # Scans waiting for odometry (power of two); real time: more are dropped, the oldest first.
  # Range: 1 to 64. Default: 4.
  input_capacity: 4
  # Scans waiting for mapping (power of two); real time: more are dropped and poses flagged
  # mapping-lagging. Range: 1 to 64. Default: 2.
  mapping_capacity: 2
  # Poses waiting for the publisher (power of two, more than 2 * input_capacity + 2). Range: 4
  # to 4096. Default: 64.
  result_capacity: 64

# Pose frames on CAN (docs/can.md, config/saloam.dbc).
can:
  # Publish poses on CAN. Default: true.
  enabled: true
  # SocketCAN interface (a missing one is retried every reopen_interval_ms). Default: "can0".
  interface: "can0"
  # classic: 7 frames of 8 bytes per pose; fd: one 64-byte frame (MTU 72); both (on an FD bus).
  # One of: classic, fd, both. Default: classic.
  format: classic
  # Publish every Nth pose (1: every scan, 10 Hz). Range: 1 to 1000. Default: 1.
  every_nth_pose: 1
  # CAN id of the first classic frame (768 = 0x300); the others follow; must match the DBC.
  # Range: 0 to 2041. Default: 768.
  classic_base_id: 768
  # CAN id of the FD frame (784 = 0x310). Range: 0 to 2047. Default: 784.
  fd_id: 784
  # E2E Profile 1 Data ID of classic frame i = base + i (4864 = 0x1300). Range: 0 to 65529.
  # Default: 4864.
  data_id_base: 4864
  # E2E Profile 5 Data ID of the FD frame (4880 = 0x1310). Range: 0 to 65535. Default: 4880.
  fd_data_id: 4880
  # Send the FD frame with bit-rate switch (CANFD_BRS). Default: true.
  fd_bit_rate_switch: true
  # SO_SNDBUF, bytes; 0 = kernel default. Range: 0 to 2147483647. Default: 0.
  send_buffer_bytes: 0
  # Retry period for a missing interface, ms. Range: 10 to 600000. Default: 1000.
  reopen_interval_ms: 1000

# Pose and status datagrams.
udp:
  # Publish pose and status datagrams over UDP. Default: true.
  enabled: true
  # IPv4 destination, unicast or multicast (224.0.0.0/4). Default: "127.0.0.1".
  destination: "127.0.0.1"
  # Binary pose datagrams (docs/pose-datagram.md). Range: 1 to 65535. Default: 5600.
  pose_port: 5600
  # Binary status datagrams; 0 = off. Range: 0 to 65535. Default: 5601.
  status_port: 5601
  # JSON lines of poses and status (debugging); 0 = off. Range: 0 to 65535. Default: 0.
  json_port: 0
  # IPv4 address of the outgoing interface; "" = routing table. Default: "".
  multicast_interface: ""
  # IP_MULTICAST_TTL, hops (1: this link only). Range: 0 to 255. Default: 1.
  multicast_ttl: 1
  # IP_MULTICAST_LOOP: listeners on this host receive too. Default: true.
  multicast_loopback: true
  # SO_SNDBUF, bytes; 0 = kernel default. Range: 0 to 2147483647. Default: 0.
  send_buffer_bytes: 0

# The status report (UDP status port and the log).
status:
  # Status report period, ms (also sent at once on a change). Range: 100 to 60000. Default:
  # 1000.
  period_ms: 1000
  # No packet for this long: the sensor is reported lost, ms. Range: 10 to 60000. Default: 200.
  sensor_timeout_ms: 200
  # Log one status report in N (changes are always logged); 0 = only changes. Range: 0 to 3600.
  # Default: 10.
  log_every_reports: 10
  # While the sensor is lost, the last pose is sent again this often, flagged held and sensor
  # lost (not valid), so that consumers see why it stopped, ms; 0 = send nothing. Range: 0 to
  # 10000. Default: 100.
  held_pose_period_ms: 100

# Progress checks behind the systemd watchdog.
supervisor:
  # A stage with pending work and no progress for this long is stalled: watchdog pings stop, ms.
  # Range: 100 to 600000. Default: 1500.
  stall_timeout_ms: 1500
  # Supervisor period, ms. Range: 5 to 1000. Default: 20.
  tick_ms: 20

# Map export at shutdown.
map:
  # Map file, relative to $STATE_DIRECTORY (systemd) or the working directory. Default:
  # "map.pcd".
  path: "map.pcd"
  # Binary PCD (PCL) or binary little-endian PLY. One of: pcd, ply. Default: pcd.
  format: pcd
  # Save the map when stopping (SIGTERM, SIGINT, the end of a replay). Default: false.
  save_on_shutdown: false

# Logging (hot threads never call the logger: they queue events).
logging:
  # Lowest level logged. One of: trace, debug, info, warn, error. Default: info.
  level: info
  # Asynchronous logger queue, messages; when full the oldest is dropped. Range: 64 to 1048576.
  # Default: 8192.
  queue_messages: 8192
  # Events a hot thread may queue for the log, a power of two; more are dropped and counted.
  # Range: 16 to 65536. Default: 1024.
  event_ring: 1024
  # A repeated warning is logged at most once per interval, s (with the count of the others).
  # Range: 0 to 3600. Default: 10.
  warning_interval_s: 10

# Test-only fault injection; leave as is in service.
debug:
  # This stage stops making progress stall_after_s after start-up (tests the watchdog). One of:
  # none, receiver, decoder, labels, publisher. Default: none.
  stall_stage: none
  # Seconds after start-up. Range: 0 to 1000000. Default: 0.
  stall_after_s: 0
