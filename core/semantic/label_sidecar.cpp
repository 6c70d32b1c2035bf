#include "core/semantic/label_sidecar.hpp"

#include <array>
#include <bit>
#include <cstring>
#include <string>

namespace saloam::semantic {
namespace {

constexpr std::array<char, 8> kMagic{'S', 'A', 'L', 'O', 'A', 'M', 'L', 'B'};

std::uint32_t load_u32(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

void store_u32(unsigned char* b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
}

// Label words are stored little-endian; swap them in place on a big-endian host.
void to_from_little_endian(std::span<LabelWord> words) {
  if constexpr (std::endian::native == std::endian::big) {
    for (auto& w : words) w = __builtin_bswap32(w);
  }
}

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

}  // namespace

LabelSidecarReader::LabelSidecarReader(const std::filesystem::path& path)
    : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw LabelSidecarError("cannot open label sidecar " + quoted(path));
  std::error_code ec;
  file_bytes_ = std::filesystem::file_size(path, ec);
  if (ec) throw LabelSidecarError("cannot stat label sidecar " + quoted(path) + ": " + ec.message());

  std::array<unsigned char, kSidecarHeaderBytes> head{};
  in_.read(reinterpret_cast<char*>(head.data()), head.size());
  if (in_.gcount() != static_cast<std::streamsize>(head.size())) {
    throw LabelSidecarError("label sidecar " + quoted(path) + " is truncated: " + std::to_string(in_.gcount()) +
                            " bytes, the header alone is " + std::to_string(kSidecarHeaderBytes));
  }
  if (std::memcmp(head.data(), kMagic.data(), kMagic.size()) != 0) {
    throw LabelSidecarError("label sidecar " + quoted(path) + " has a bad magic (expected \"SALOAMLB\")");
  }
  const std::uint32_t version = load_u32(&head[8]);
  if (version != kSidecarVersion) {
    throw LabelSidecarError("label sidecar " + quoted(path) + " has version " + std::to_string(version) +
                            ", this reader knows version " + std::to_string(kSidecarVersion));
  }
  const std::uint32_t header_bytes = load_u32(&head[12]);
  // A longer header (a later minor revision) is skipped; a shorter one cannot hold version 1.
  if (header_bytes < kSidecarHeaderBytes || header_bytes > file_bytes_) {
    throw LabelSidecarError("label sidecar " + quoted(path) + " declares a " + std::to_string(header_bytes) +
                            "-byte header: version 1 needs at least " + std::to_string(kSidecarHeaderBytes) +
                            " and the file has " + std::to_string(file_bytes_) + " bytes");
  }
  header_.cut_azimuth_cdeg = static_cast<std::int32_t>(load_u32(&head[16]));
  header_.flags = load_u32(&head[20]);
  in_.seekg(static_cast<std::streamoff>(header_bytes));
  offset_ = header_bytes;
}

bool LabelSidecarReader::next(SidecarScan& out) {
  if (offset_ == file_bytes_) return false;
  const std::uint64_t record_offset = offset_;
  std::array<unsigned char, 8> head{};
  in_.read(reinterpret_cast<char*>(head.data()), head.size());
  if (in_.gcount() != static_cast<std::streamsize>(head.size())) {
    throw LabelSidecarError("label sidecar " + quoted(path_) + " is truncated at byte " +
                            std::to_string(record_offset) + ": a scan record header needs 8 bytes, " +
                            std::to_string(file_bytes_ - record_offset) + " remain");
  }
  out.scan_sequence = load_u32(&head[0]);
  const std::uint32_t count = load_u32(&head[4]);
  offset_ += head.size();
  // Check against the file size before allocating: a corrupt count must not allocate gigabytes.
  const std::uint64_t need = static_cast<std::uint64_t>(count) * sizeof(LabelWord);
  if (need > file_bytes_ - offset_) {
    throw LabelSidecarError("label sidecar " + quoted(path_) + " is truncated in scan " +
                            std::to_string(out.scan_sequence) + " (record at byte " + std::to_string(record_offset) +
                            "): " + std::to_string(count) + " labels need " + std::to_string(need) + " bytes, " +
                            std::to_string(file_bytes_ - offset_) + " remain");
  }
  out.labels.resize(count);
  in_.read(reinterpret_cast<char*>(out.labels.data()), static_cast<std::streamsize>(need));
  if (in_.gcount() != static_cast<std::streamsize>(need)) {
    throw LabelSidecarError("label sidecar " + quoted(path_) + ": read error in scan " +
                            std::to_string(out.scan_sequence) + " at byte " + std::to_string(offset_));
  }
  to_from_little_endian(out.labels);
  offset_ += need;
  return true;
}

LabelSidecarWriter::LabelSidecarWriter(const std::filesystem::path& path, const SidecarHeader& header)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw LabelSidecarError("cannot create label sidecar " + quoted(path));
  std::array<unsigned char, kSidecarHeaderBytes> head{};
  std::memcpy(head.data(), kMagic.data(), kMagic.size());
  store_u32(&head[8], kSidecarVersion);
  store_u32(&head[12], kSidecarHeaderBytes);
  store_u32(&head[16], static_cast<std::uint32_t>(header.cut_azimuth_cdeg));
  store_u32(&head[20], header.flags);  // bytes 24..31: reserved, zero
  out_.write(reinterpret_cast<const char*>(head.data()), head.size());
}

void LabelSidecarWriter::write(std::uint32_t scan_sequence, std::span<const LabelWord> labels) {
  std::array<unsigned char, 8> head{};
  store_u32(&head[0], scan_sequence);
  store_u32(&head[4], static_cast<std::uint32_t>(labels.size()));
  out_.write(reinterpret_cast<const char*>(head.data()), head.size());
  if constexpr (std::endian::native == std::endian::little) {
    out_.write(reinterpret_cast<const char*>(labels.data()),
               static_cast<std::streamsize>(labels.size() * sizeof(LabelWord)));
  } else {
    for (LabelWord w : labels) {
      std::array<unsigned char, 4> b{};
      store_u32(b.data(), w);
      out_.write(reinterpret_cast<const char*>(b.data()), b.size());
    }
  }
}

void LabelSidecarWriter::close() {
  if (!out_.is_open()) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw LabelSidecarError("cannot write label sidecar " + quoted(path_));
}

}  // namespace saloam::semantic
