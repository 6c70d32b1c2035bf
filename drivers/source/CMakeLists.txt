# Packet sources: pcap replay (libpcap), live UDP (recvmmsg), the pcap writer.
saloam_add_library(saloam_source DEPS saloam_velodyne saloam_ring PkgConfig::PCAP spdlog::spdlog fmt::fmt Threads::Threads)
