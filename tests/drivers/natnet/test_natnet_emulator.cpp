// The emulator's own (server-side) encoder against the golden vectors, and the emulator's
// behaviour on loopback seen through raw sockets (no client code involved).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "base/udp_socket.hpp"
#include "drivers/natnet/natnet_golden.hpp"
#include "natnet/natnet_emulator.hpp"
#include "natnet/natnet_server_encoder.hpp"

using namespace steadyhand::natnet_emu;
using natnet_test::golden;

namespace {

FrameOut golden_frame() {
  FrameOut f;
  f.frame_number = 1234;
  RigidBodyOut rb;
  rb.id = 1;
  rb.position = {0.5f, 1.25f, -0.75f};
  rb.orientation = {0.0f, 0.70710677f, 0.0f, 0.70710677f};
  rb.mean_error = 0.0009765625f;
  rb.params = 1;
  f.rigid_bodies.push_back(rb);
  LabeledMarkerOut m;
  m.id = 0x00010001;
  m.position = {0.5f, 1.3125f, -0.75f};
  m.size = 0.015625f;
  m.params = 0x0A;
  m.residual = 0.000244140625f;
  f.labeled_markers.push_back(m);
  f.timestamp = 12.5;
  f.mid_exposure = 1000000;
  f.data_received = 1002000;
  f.transmit = 1003500;
  return f;
}

SceneDefs golden_scene() {
  SceneDefs s;
  RigidBodyDef rb;
  rb.name = "Hand";
  rb.id = 1;
  MarkerDef m;
  m.offset = {0.0625f, 0, 0};
  m.name = "Marker1";
  rb.markers.push_back(m);
  s.rigid_bodies.push_back(rb);
  s.marker_sets.push_back(MarkerSetDef{"Hand", {"Marker1"}});
  return s;
}

}  // namespace

TEST(NatNetServerEncoder, GoldenServerInfo) {
  ServerInfoOut s;  // defaults: Motive 3.1.0.0, NatNet 4.1.0.0, 10 MHz, 1511, 239.255.42.99
  s.multicast = true;
  EXPECT_EQ(encode_server_info(s), golden("serverinfo_motive310_natnet41_multicast.bin"));
  s.multicast = false;
  EXPECT_EQ(encode_server_info(s), golden("serverinfo_motive310_natnet41_unicast.bin"));
  s.legacy_264 = true;
  EXPECT_EQ(encode_server_info(s).size(), 4u + 264u);
}

TEST(NatNetServerEncoder, GoldenModelDefinitions) {
  EXPECT_EQ(encode_model_defs(golden_scene(), Ver{3, 1, 0, 0}), golden("modeldef_v31_hand.bin"));
  EXPECT_EQ(encode_model_defs(golden_scene(), Ver{3, 0, 0, 0}), golden("modeldef_v31_hand.bin"));
  EXPECT_EQ(encode_model_defs(golden_scene(), Ver{4, 1, 0, 0}), golden("modeldef_v41_hand.bin"));
  EXPECT_EQ(encode_model_defs(golden_scene(), Ver{4, 2, 0, 0}), golden("modeldef_v42_hand.bin"));
  // The emulator's default scene is the golden scene.
  Emulator emu(EmulatorConfig{});
  EXPECT_EQ(encode_model_defs(emu.scene_defs(), Ver{4, 1, 0, 0}), golden("modeldef_v41_hand.bin"));
}

TEST(NatNetServerEncoder, GoldenFrames) {
  FrameLayout l41;
  EXPECT_EQ(encode_frame(golden_frame(), l41), golden("frame_v41_1rb_1lm.bin"));
  FrameLayout no_eod;
  no_eod.end_of_data = false;
  EXPECT_EQ(encode_frame(golden_frame(), no_eod), golden("frame_v41_1rb_1lm_no_eod.bin"));
  for (Ver v : {Ver{3, 0, 0, 0}, Ver{3, 1, 0, 0}, Ver{4, 0, 0, 0}}) {
    FrameLayout l;
    l.version = v;
    EXPECT_EQ(encode_frame(golden_frame(), l), golden("frame_v31_1rb_1lm.bin"));
  }
  FrameLayout py40;
  py40.version = Ver{4, 0, 0, 0};
  py40.precision_in_4_0 = true;
  EXPECT_EQ(encode_frame(golden_frame(), py40).size(), 146u + 8u);
  // Empty frames have the fixed sizes of the fact sheet (payload 78 / 122).
  EXPECT_EQ(encode_frame(FrameOut{}, FrameLayout{}).size(), 4u + 122u);
  FrameLayout l31;
  l31.version = Ver{3, 1, 0, 0};
  EXPECT_EQ(encode_frame(FrameOut{}, l31).size(), 4u + 78u);
}

TEST(NatNetServerEncoder, DecodesGoldenConnects) {
  auto a = golden("connect_libnatnet_style_269.bin");
  ClientHello h = decode_connect(a.data() + 4, a.size() - 4);
  EXPECT_EQ(h.payload_size, 269u);
  EXPECT_EQ(h.name, "NatNetLib");
  EXPECT_EQ(h.app_version, (Ver{4, 4, 0, 0}));
  EXPECT_EQ(h.natnet_version, (Ver{4, 4, 0, 0}));
  EXPECT_FALSE(h.subscribed_data_only);
  EXPECT_EQ(h.requested_bitstream, (Ver{0, 0, 0, 0}));
  auto b = golden("connect_python_sdk_style_271.bin");
  ClientHello p = decode_connect(b.data() + 4, b.size() - 4);
  EXPECT_EQ(p.payload_size, 271u);
  EXPECT_EQ(p.name, "Ping");
  EXPECT_EQ(p.requested_bitstream, (Ver{4, 1, 0, 0}));
  ClientHello e = decode_connect(nullptr, 0);  // the SDK 3.x sample's empty connect
  EXPECT_EQ(e.payload_size, 0u);
}

TEST(NatNetServerEncoder, Responses) {
  EXPECT_EQ(encode_response_float(120.0f), (Bytes{3, 0, 4, 0, 0x00, 0x00, 0xf0, 0x42}));
  EXPECT_EQ(encode_response_int(0), (Bytes{3, 0, 4, 0, 0, 0, 0, 0}));
  EXPECT_EQ(encode_unrecognized(), (Bytes{100, 0, 0, 0}));
  EXPECT_EQ(encode_echo_response(1, 2).size(), 20u);
}

// Raw-socket client: no steadyhand client code, so this checks the emulator alone.
namespace {
using steadyhand::net::Endpoint;
using steadyhand::net::ipv4_be;
using steadyhand::net::UdpSocket;

struct RawClient {
  UdpSocket s;
  Endpoint server;
  explicit RawClient(uint16_t port) {
    s.open();
    s.set_receive_buffer(4 << 20);
    s.bind(ipv4_be(127, 0, 0, 1), 0);
    server = Endpoint{ipv4_be(127, 0, 0, 1), port};
  }
  void send(const Bytes& b) { ASSERT_TRUE(s.send_to(server, b.data(), b.size())); }
  // Next datagram within timeout; empty if none.
  Bytes recv(int timeout_ms, Endpoint* from = nullptr) {
    bool ready[1];
    const UdpSocket* socks[1] = {&s};
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      Bytes b(65536);
      long n = s.receive(b.data(), b.size(), from);
      if (n >= 0) {
        b.resize(static_cast<size_t>(n));
        return b;
      }
      steadyhand::net::wait_readable(socks, 1, 20, ready);
    }
    return {};
  }
  Bytes recv_id(uint16_t id, int timeout_ms, Endpoint* from = nullptr) {
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      Bytes b = recv(50, from);
      if (b.size() >= 2 && (b[0] | (b[1] << 8)) == id) return b;
    }
    return {};
  }
};

Bytes connect_bytes() {
  Bytes b(4 + 269, 0);
  b[2] = 269 & 0xff;
  b[3] = 269 >> 8;
  return b;
}
}  // namespace

TEST(NatNetEmulator, AnswersAndStreamsUnicastFromItsDataPort) {
  EmulatorConfig cfg;
  cfg.command_port = 0;
  cfg.data_port = 0;
  cfg.client_timeout_s = 1.0;
  Emulator emu(cfg);
  emu.start();
  RawClient c(emu.command_port());
  c.send(connect_bytes());
  Bytes info = c.recv_id(kIdServerInfo, 1000);
  ASSERT_EQ(info.size(), 283u);
  EXPECT_EQ(info[4 + 260], 4);
  EXPECT_EQ(info[4 + 261], 1);
  uint16_t advertised;
  std::memcpy(&advertised, info.data() + 4 + 272, 2);
  EXPECT_EQ(advertised, emu.data_port());
  c.send(Bytes{4, 0, 0, 0});
  Bytes defs = c.recv_id(kIdModelDef, 1000);
  EXPECT_EQ(defs, golden("modeldef_v41_hand.bin"));
  c.send(Bytes{2, 0, 10, 0, 'F', 'r', 'a', 'm', 'e', 'R', 'a', 't', 'e', 0});
  EXPECT_EQ(c.recv_id(kIdResponse, 1000), (Bytes{3, 0, 4, 0, 0x00, 0x00, 0xf0, 0x42}));
  c.send(Bytes{2, 0, 12, 0, 'T', 'e', 's', 't', 'R', 'e', 'q', 'u', 'e', 's', 't', 0});
  EXPECT_EQ(c.recv_id(kIdUnrecognized, 1000).size(), 4u);

  // Frames: from the data port, at ~120 Hz, while keep-alives flow.
  auto t0 = std::chrono::steady_clock::now();
  int frames = 0;
  Endpoint from;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1000)) {
    Bytes f = c.recv(100, &from);
    if (f.size() >= 2 && f[0] == kIdFrame) {
      ++frames;
      EXPECT_EQ(from.port, emu.data_port());
      EXPECT_EQ(f.size(), 190u);
    }
    if (frames % 30 == 0) c.send(Bytes{10, 0, 0, 0});
  }
  std::printf("emulator unicast: %d frames in 1 s\n", frames);
  EXPECT_GE(frames, 100);
  EXPECT_LE(frames, 130);
  EXPECT_GT(emu.stats().keep_alives, 0u);

  // Without keep-alives the emulator drops the client after client_timeout_s.
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));
  while (!c.recv(10).empty()) {}
  EXPECT_EQ(emu.stats().clients, 0u);
  EXPECT_TRUE(c.recv(300).empty()) << "still streaming to a silent client";
  emu.stop();
}
