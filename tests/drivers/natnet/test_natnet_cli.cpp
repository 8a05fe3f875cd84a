// The command-line tool: `decode natnet` on every golden vector, and `emulate natnet` as a
// separate process answering a raw connect on loopback.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "base/udp_socket.hpp"
#include "drivers/natnet/natnet_client_encoder.hpp"
#include "drivers/natnet/natnet_golden.hpp"

using natnet_test::golden_path;
using nlohmann::json;

namespace {

// CTest passes the tool in STEADYHAND_CLI; the build also bakes in its location as a
// fallback for running the executable by hand.
std::string cli() {
  const char* c = std::getenv("STEADYHAND_CLI");
  if (c && *c) return c;
#ifdef NATNET_TEST_CLI_PATH
  return NATNET_TEST_CLI_PATH;
#else
  return "";
#endif
}

struct CliRun {
  int exit_code = -1;
  std::string out;
};

CliRun run_cli(const std::string& args) {
  CliRun r;
  std::string cmd = "'" + cli() + "' " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

json decode(const std::string& file, const std::string& version) {
  CliRun r = run_cli("decode natnet '" + golden_path(file) + "'" +
                     (version.empty() ? "" : " --version " + version));
  EXPECT_EQ(r.exit_code, 0) << file << ": " << r.out;
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": not JSON: " << e.what() << "\n" << r.out;
    return json{};
  }
}

void expect_golden_frame(const json& f, bool v41) {
  EXPECT_EQ(f["frame_number"], 1234);
  ASSERT_EQ(f["rigid_bodies"].size(), 1u);
  const json& rb = f["rigid_bodies"][0];
  EXPECT_EQ(rb["id"], 1);
  EXPECT_EQ(rb["position_m"], json::array({0.5, 1.25, -0.75}));
  EXPECT_FLOAT_EQ(rb["orientation_xyzw"][1].get<float>(), 0.70710677f);
  EXPECT_FLOAT_EQ(rb["orientation_xyzw"][3].get<float>(), 0.70710677f);
  EXPECT_EQ(rb["mean_error_m"], 0.0009765625);
  EXPECT_EQ(rb["tracking_valid"], true);
  ASSERT_EQ(f["labeled_markers"].size(), 1u);
  const json& m = f["labeled_markers"][0];
  EXPECT_EQ(m["id_hex"], "0x00010001");
  EXPECT_EQ(m["model_id"], 1);
  EXPECT_EQ(m["member_id"], 1);
  EXPECT_EQ(m["position_m"], json::array({0.5, 1.3125, -0.75}));
  EXPECT_EQ(m["size_m"], 0.015625);
  EXPECT_EQ(m["params"], 10);
  EXPECT_EQ(m["residual_m"], 0.000244140625);
  EXPECT_EQ(f["timestamp_s"], 12.5);
  EXPECT_EQ(f["mid_exposure_ticks"], 1000000);
  EXPECT_EQ(f["data_received_ticks"], 1002000);
  EXPECT_EQ(f["transmit_ticks"], 1003500);
  EXPECT_EQ(f["has_precision_timestamp"], v41);
  EXPECT_EQ(f["params"], 0);
}

}  // namespace

TEST(NatNetCli, DecodesEveryGoldenVector) {
  ASSERT_FALSE(cli().empty()) << "STEADYHAND_CLI is not set (CTest sets it)";
  json a = decode("frame_v41_1rb_1lm.bin", "4.1");
  EXPECT_EQ(a["message"], "NAT_FRAMEOFDATA");
  EXPECT_EQ(a["payload_bytes"], 186);
  expect_golden_frame(a["frame"], true);
  EXPECT_EQ(a["frame"]["has_eod"], true);
  json b = decode("frame_v41_1rb_1lm_no_eod.bin", "4.1");
  expect_golden_frame(b["frame"], true);
  EXPECT_EQ(b["frame"]["has_eod"], false);
  for (const char* v : {"3.0", "3.1", "4.0"})
    expect_golden_frame(decode("frame_v31_1rb_1lm.bin", v)["frame"], false);

  for (const char* f : {"serverinfo_motive310_natnet41_multicast.bin",
                        "serverinfo_motive310_natnet41_unicast.bin"}) {
    json s = decode(f, "")["server_info"];
    EXPECT_EQ(s["app_name"], "Motive");
    EXPECT_EQ(s["app_version"], "3.1.0.0");
    EXPECT_EQ(s["natnet_version"], "4.1.0.0");
    EXPECT_EQ(s["clock_hz"], 10000000);
    EXPECT_EQ(s["data_port"], 1511);
    EXPECT_EQ(s["multicast_group"], "239.255.42.99");
    EXPECT_EQ(s["multicast"], std::string(f).find("multicast") != std::string::npos);
  }
  struct D {
    const char* file;
    const char* version;
    bool names, rotation;
  } defs[] = {{"modeldef_v31_hand.bin", "3.1", false, false},
              {"modeldef_v41_hand.bin", "4.1", true, false},
              {"modeldef_v42_hand.bin", "4.2", true, true}};
  for (const D& d : defs) {
    json m = decode(d.file, d.version)["model_definitions"];
    ASSERT_EQ(m["rigid_bodies"].size(), 1u) << d.file;
    const json& rb = m["rigid_bodies"][0];
    EXPECT_EQ(rb["name"], "Hand");
    EXPECT_EQ(rb["id"], 1);
    EXPECT_EQ(rb["parent_id"], -1);
    EXPECT_EQ(rb["markers"][0]["offset_m"], json::array({0.0625, 0.0, 0.0}));
    EXPECT_EQ(rb["markers"][0]["name"], d.names ? "Marker1" : "");
    EXPECT_EQ(rb.contains("rotation_offset_xyzw"), d.rotation);
    if (d.rotation) {
      EXPECT_EQ(rb["rotation_offset_xyzw"], json::array({0.0, 0.0, 0.0, 1.0}));
    }
    EXPECT_EQ(m["marker_sets"][0]["name"], "Hand");
    EXPECT_EQ(m["marker_sets"][0]["marker_names"], json::array({"Marker1"}));
  }
  EXPECT_EQ(decode("keepalive.bin", "")["message"], "NAT_KEEPALIVE");
  EXPECT_EQ(decode("request_modeldef.bin", "")["message"], "NAT_REQUEST_MODELDEF");
  EXPECT_EQ(decode("connect_libnatnet_style_269.bin", "")["message"], "NAT_CONNECT");
}

TEST(NatNetCli, DecodeErrors) {
  ASSERT_FALSE(cli().empty());
  // Frames need the server's version.
  EXPECT_EQ(run_cli("decode natnet '" + golden_path("frame_v41_1rb_1lm.bin") + "'").exit_code, 2);
  // The wrong version does not decode: exit 1, JSON with the error.
  CliRun r = run_cli("decode natnet '" + golden_path("frame_v41_1rb_1lm.bin") + "' --version 3.1");
  EXPECT_EQ(r.exit_code, 1);
  json j = json::parse(r.out);
  EXPECT_TRUE(j.contains("error"));
  std::printf("4.1 frame decoded as 3.1: %s\n", j["error"].get<std::string>().c_str());
  EXPECT_EQ(run_cli("decode natnet /nonexistent/file.bin --version 4.1").exit_code, 1);
  EXPECT_EQ(run_cli("decode natnet").exit_code, 2);
  EXPECT_EQ(run_cli("decode vmc x").exit_code, 2);
  EXPECT_EQ(
      run_cli("decode natnet '" + golden_path("keepalive.bin") + "' --version four").exit_code, 2);
}

TEST(NatNetCli, EmulatorProcessAnswersConnect) {
  ASSERT_FALSE(cli().empty());
  std::string cmd =
      "'" + cli() + "' emulate natnet --port 0 --data-port 0 --version 3.1 --duration 3 --quiet";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[512];
  unsigned port = 0;
  while (fgets(line, sizeof line, p)) {
    if (std::sscanf(line, "client URI: natnet://127.0.0.1:%u", &port) == 1) break;
  }
  ASSERT_GT(port, 0u) << "no 'client URI' line";
  using namespace steadyhand::natnet;
  using namespace steadyhand::net;
  UdpSocket s;
  s.open();
  s.bind(ipv4_be(127, 0, 0, 1), 0);
  auto c = encode_connect(default_connect_request());
  ASSERT_TRUE(
      s.send_to(Endpoint{ipv4_be(127, 0, 0, 1), static_cast<uint16_t>(port)}, c.data(), c.size()));
  bool ready[1];
  const UdpSocket* socks[1] = {&s};
  std::vector<uint8_t> buf(65536);
  long n = -1;
  for (int i = 0; i < 20 && n < 0; ++i) {
    wait_readable(socks, 1, 100, ready);
    n = s.receive(buf.data(), buf.size(), nullptr);
  }
  ASSERT_EQ(n, 283);
  EXPECT_EQ(buf[0], 1);        // NAT_SERVERINFO
  EXPECT_EQ(buf[4 + 260], 3);  // NatNet 3.1
  EXPECT_EQ(buf[4 + 261], 1);
  EXPECT_EQ(buf[4 + 256], 2);  // Motive 2.3
  int frames = 0;
  for (int i = 0; i < 50; ++i) {
    wait_readable(socks, 1, 20, ready);
    long k = s.receive(buf.data(), buf.size(), nullptr);
    if (k > 0 && buf[0] == 7) ++frames;
  }
  EXPECT_GT(frames, 10);
  while (fgets(line, sizeof line, p)) {}
  int st = pclose(p);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  EXPECT_EQ(run_cli("emulate natnet --version x").exit_code, 2);
  EXPECT_EQ(run_cli("emulate natnet --fault nonsense").exit_code, 2);
}
