// saloam-listen: prints and checks what saloamd publishes, from the network (UDP pose and
// status datagrams) or from a `candump -L` log of its CAN frames; writes a TUM trajectory.

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <exception>

#include "drivers/can/dbc.hpp"
#include "tools/cli/number_checks.hpp"
#include "tools/listen/candump_checker.hpp"
#include "tools/listen/udp_listener.hpp"

int main(int argc, char** argv) {
  using namespace saloam;
  CLI::App app{"Receives and checks saloam's pose output (UDP datagrams, or a candump -L log of the CAN frames): "
               "counts CRC failures, sequence gaps and alive-counter jumps, prints a summary line.",
               "saloam-listen"};
  listen::UdpListenOptions udp;
  std::uint16_t udp_port = 0;
  std::string candump;
  std::string dbc_path;
  std::string tum;
  bool quiet = false;
  bool strict = false;
  auto* udp_option = app.add_option("--udp", udp_port, "receive pose datagrams on this UDP port")->check(CLI::Range(1, 65535));
  auto* candump_option = app.add_option("--candump", candump, "read a candump -L log instead")->check(CLI::ExistingFile);
  udp_option->excludes(candump_option);
  app.add_option("--status-port", udp.status_port, "also receive status datagrams on this port (with --udp)")
      ->check(CLI::Range(1, 65535))
      ->needs(udp_option);
  app.add_option("--group", udp.group, "join this IPv4 multicast group (with --udp)")->needs(udp_option);
  app.add_option("--bind", udp.bind_address, "local IPv4 address to bind / the multicast interface")->capture_default_str();
  app.add_option("--count", udp.count, "stop after this many poses (with --udp)")->needs(udp_option);
  app.add_option("--timeout", udp.timeout_s, "stop after this many seconds; with --count, fewer poses is a failure")
      ->check(saloam::cli::positive_number())
      ->needs(udp_option);
  app.add_option("--dbc", dbc_path, "DBC to decode with (default: the config/saloam.dbc built in)")
      ->check(CLI::ExistingFile)
      ->needs(candump_option);
  app.add_option("--tum", tum, "write the received poses as a TUM trajectory (time x y z qx qy qz qw)");
  app.add_flag("--quiet", quiet, "print only problems and the summary");
  app.add_flag("--strict", strict, "exit 1 if any CRC, sequence, counter or format problem was seen");
  CLI11_PARSE(app, argc, argv);
  if (!udp_option->count() && !candump_option->count()) {
    fmt::print(stderr, "saloam-listen: error: give --udp PORT or --candump FILE (see --help)\n");
    return 2;
  }
  try {
    listen::ListenOutput out(quiet, tum);
    bool ok = false;
    if (udp_option->count()) {
      udp.pose_port = udp_port;
      ok = listen::listen_udp(udp, out);
    } else {
      const can::Dbc dbc = dbc_path.empty() ? can::parse_dbc(can::builtin_dbc(), "built-in saloam.dbc")
                                            : can::load_dbc(dbc_path);
      ok = listen::check_candump(candump, dbc, out);
    }
    if (!out.finish()) return 1;
    if (!ok) return 1;
    return strict && out.totals.problems() > 0 ? 1 : 0;
  } catch (const std::exception& error) {
    fmt::print(stderr, "saloam-listen: error: {}\n", error.what());
    return 1;
  }
}
