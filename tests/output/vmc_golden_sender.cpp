// Sends one tick of golden VMC poses to 127.0.0.1:PORT, for the python-osc receiver test:
//   vmc_golden_sender PORT tpose|curl
// tpose: both hands flat in the T-pose; curl: the same with each index MCP flexed 90 degrees.
// Encoded by the production encoder (output/frame_encoder) and sent from a real UDP socket.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "base/udp_socket.hpp"
#include "output/frame_encoder.hpp"
#include "vmc_test_poses.hpp"

using namespace steadyhand;

int main(int argc, char** argv) {
  if (argc != 3 || (std::strcmp(argv[2], "tpose") != 0 && std::strcmp(argv[2], "curl") != 0)) {
    std::fprintf(stderr, "usage: vmc_golden_sender PORT tpose|curl\n");
    return 2;
  }
  const long port = std::strtol(argv[1], nullptr, 10);
  if (port <= 0 || port > 65535) {
    std::fprintf(stderr, "vmc_golden_sender: bad port '%s'\n", argv[1]);
    return 2;
  }
  const double mcp = std::strcmp(argv[2], "curl") == 0 ? M_PI / 2 : 0.0;
  output::OutputConfig config;
  output::FrameEncoder encoder(config);
  output::OutputFrame frame;
  frame.timetag = osc::timetag_from_unix_ns(1797984000LL * 1000000000LL);
  frame.elapsed_s = 1.0;
  for (sh_hand hand : {SH_HAND_LEFT, SH_HAND_RIGHT}) {
    frame.hands[hand] = output::testing::tpose_hand(hand, mcp);
  }
  std::array<osc::Writer, output::kMaxPackets> packets;
  const int n = encoder.encode(frame, packets);
  net::UdpSocket s;
  s.open();
  const net::Endpoint to{net::ipv4_be(127, 0, 0, 1), static_cast<uint16_t>(port)};
  for (int i = 0; i < n; ++i) {
    int err = 0;
    if (!s.send_to(to, packets[i].data(), packets[i].size(), &err)) {
      std::fprintf(stderr, "vmc_golden_sender: send failed: %s\n", std::strerror(err));
      return 1;
    }
  }
  std::printf("sent %d datagrams\n", n);
  return 0;
}
