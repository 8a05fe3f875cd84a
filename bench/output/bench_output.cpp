// Pose-output benchmark (issue 19: part 7 and the rate and encode part of 4), printed and never
// asserted:
//   encode   the production encoder (output::FrameEncoder::encode, both hands, a pose read from
//            a running simulated glove) for vmc:// and osc://, ns per tick and per OSC message,
//            beside the same messages built by our osc::Writer alone, by liblo (when built with
//            it) and a memcpy of the same bytes; liblo's bytes are compared with ours once;
//   rate     real outputs through the C API to a UDP socket on 127.0.0.1 read here, at 60, 240
//            and 1000 Hz: ticks/s, datagrams/s received, missed ticks, send errors, the time
//            tags' step against 1/rate, the output thread's CPU;
//   latency  osc://, whose segment messages carry the sample time: each sample's first datagram,
//            from the sample time to the datagram reaching the receiving socket and to its
//            receive() returning, split at the tick it went out in.
//   steadyhand_bench_output [SECONDS] [--quick] [--markdown FILE]
#include <dirent.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "base/clock.hpp"
#include "base/udp_socket.hpp"
#include "output/frame_encoder.hpp"
#include "output/osc.hpp"
#include "output/output_config.hpp"
#include "steadyhand/steadyhand.h"

#ifdef STEADYHAND_BENCH_LIBLO
#  include <lo/lo.h>
#endif

using namespace steadyhand;

namespace {

std::ostringstream md;  // the markdown for bench/RESULTS.md

// The simulated glove's sample rate: below every output rate, so that each sample goes out in
// the first tick after its publication, and sharing no simple ratio with them, so that the
// wait for that tick sweeps the whole period.
constexpr int kSimRate_hz = 47;

std::string num(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

void md_row(const std::vector<std::string>& cells) {
  md << "|";
  for (const auto& c : cells) md << " " << c << " |";
  md << "\n";
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

double median(std::vector<double> v) { return pct(std::move(v), 0.5); }

/// Median over `reps` repetitions of the mean ns per call of `iters` calls of f.
template <typename F>
double time_ns(F&& f, int iters, int reps) {
  for (int i = 0; i < iters / 10 + 1; ++i) f();  // warm-up: buffers grown, caches hot
  std::vector<double> r;
  for (int k = 0; k < reps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < iters; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    r.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / iters);
  }
  return median(r);
}

void clobber(void* p) { asm volatile("" : : "r"(p) : "memory"); }

// --- the tracker -----------------------------------------------------------------------------

struct Tracker {
  sh_tracker* t = nullptr;
  sh_channel_id palm = SH_INVALID_ID;  ///< the right hand's palm IMU
  sh_convention convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;
  Tracker() {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    convention = d.convention;
    if (sh_tracker_create(&d, &t) != SH_OK) std::abort();
    const std::string uri = "sim:?hands=both&rate_hz=" + std::to_string(kSimRate_hz);
    if (sh_tracker_add_source(t, uri.c_str(), nullptr) != SH_OK) {
      std::fprintf(stderr, "%s: %s\n", uri.c_str(), sh_get_last_error_message());
      std::abort();
    }
    std::vector<sh_channel_info> list(SH_MAX_CHANNELS);
    for (auto& c : list) c.struct_size = sizeof c;
    uint32_t n = 0;
    sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, list.data());
    for (uint32_t i = 0; i < n; ++i) {
      if (list[i].hand == SH_HAND_RIGHT && list[i].segment == SH_SEGMENT_PALM) palm = list[i].id;
    }
    sh_tracker_start(t);
  }
  ~Tracker() { sh_tracker_destroy(t); }
};

// --- encode ----------------------------------------------------------------------------------

/// One decoded bundle, owning its strings: the messages to build again with another encoder.
struct Arg {
  char tag = 0;
  int32_t i = 0;
  float f = 0;
  int64_t h = 0;
  std::string s;
};
struct Msg {
  std::string address, tags;
  std::vector<Arg> args;
};
struct Bundle {
  uint64_t timetag = osc::kImmediately;
  std::vector<Msg> messages;
};

Bundle to_bundle(const osc::Writer& w) {
  std::vector<osc::Message> m;
  osc::decode(w.data(), w.size(), m);
  Bundle b;
  for (const auto& x : m) {
    b.timetag = x.timetag;
    Msg msg{std::string(x.address), std::string(x.tags), {}};
    for (const auto& a : x.args) {
      Arg arg;
      arg.tag = a.tag;
      arg.i = a.i;
      arg.f = a.f;
      arg.h = a.h;
      arg.s = std::string(a.s);
      msg.args.push_back(arg);
    }
    b.messages.push_back(std::move(msg));
  }
  return b;
}

void write_bundle(const Bundle& b, osc::Writer& w) {
  w.clear();
  w.begin_bundle(b.timetag);
  for (const Msg& m : b.messages) {
    w.begin_message(m.address, m.tags);
    for (const Arg& a : m.args) {
      switch (a.tag) {
        case 'i': w.add_int32(a.i); break;
        case 'f': w.add_float32(a.f); break;
        case 'h': w.add_int64(a.h); break;
        case 's': w.add_string(a.s); break;
        default: std::abort();
      }
    }
    w.end_message();
  }
  w.end_bundle();
}

#ifdef STEADYHAND_BENCH_LIBLO
/// The bundle built with liblo and serialised into `buf`; its size.
size_t liblo_bundle(const Bundle& b, std::vector<uint8_t>& buf) {
  lo_timetag tt{static_cast<uint32_t>(b.timetag >> 32), static_cast<uint32_t>(b.timetag)};
  lo_bundle bundle = lo_bundle_new(tt);
  for (const Msg& m : b.messages) {
    lo_message msg = lo_message_new();
    for (const Arg& a : m.args) {
      switch (a.tag) {
        case 'i': lo_message_add_int32(msg, a.i); break;
        case 'f': lo_message_add_float(msg, a.f); break;
        case 'h': lo_message_add_int64(msg, a.h); break;
        case 's': lo_message_add_string(msg, a.s.c_str()); break;
        default: std::abort();
      }
    }
    lo_bundle_add_message(bundle, m.address.c_str(), msg);
  }
  size_t size = lo_bundle_length(bundle);
  if (size > buf.size()) buf.resize(size);
  lo_bundle_serialise(bundle, buf.data(), &size);
  lo_bundle_free_recursive(bundle);  // the messages too
  return size;
}
#endif

struct EncodeRow {
  double ours = 0, writer = 0, liblo = -1, memcpy_ns = 0;
  size_t bytes = 0;
  uint32_t messages = 0;
  int datagrams = 0;
  std::string match = "liblo not built";
};

EncodeRow encode_bench(const char* uri, const output::OutputFrame& frame, int iters, int reps) {
  const output::OutputConfig config = output::parse_output_uri(uri);
  output::FrameEncoder enc(config);
  std::array<osc::Writer, output::kMaxPackets> packets;
  EncodeRow r;
  r.datagrams = enc.encode(frame, packets);
  std::vector<Bundle> bundles;
  for (int i = 0; i < r.datagrams; ++i) {
    r.bytes += packets[i].size();
    r.messages += packets[i].messages();
    bundles.push_back(to_bundle(packets[i]));
  }
  r.ours = time_ns(
      [&] {
        enc.encode(frame, packets);
        clobber(&packets);
      },
      iters, reps);
  std::array<osc::Writer, output::kMaxPackets> again;
  r.writer = time_ns(
      [&] {
        for (size_t i = 0; i < bundles.size(); ++i) write_bundle(bundles[i], again[i]);
        clobber(&again);
      },
      iters, reps);
  for (size_t i = 0; i < bundles.size(); ++i) {
    if (again[i].size() != packets[i].size() ||
        std::memcmp(again[i].data(), packets[i].data(), packets[i].size()) != 0) {
      std::printf("  osc::Writer rebuilt bundle %zu differently!\n", i);
    }
  }
#ifdef STEADYHAND_BENCH_LIBLO
  std::vector<std::vector<uint8_t>> lo(bundles.size(), std::vector<uint8_t>(4096));
  r.liblo = time_ns(
      [&] {
        for (size_t i = 0; i < bundles.size(); ++i) liblo_bundle(bundles[i], lo[i]);
        clobber(lo.data());
      },
      iters, reps);
  r.match = "yes, byte for byte";
  for (size_t i = 0; i < bundles.size(); ++i) {
    const size_t n = liblo_bundle(bundles[i], lo[i]);
    const osc::Writer& p = packets[i];
    if (n != p.size() || std::memcmp(lo[i].data(), p.data(), n) != 0) {
      size_t at = 0;
      while (at < std::min(n, p.size()) && lo[i][at] == p.data()[at]) ++at;
      r.match = "no: bundle " + std::to_string(i) + " (" + std::to_string(p.size()) +
                " bytes ours, " + std::to_string(n) + " liblo's) first differs at byte " +
                std::to_string(at);
      break;
    }
  }
#endif
  std::vector<uint8_t> src(r.bytes, 0x5A), dst(r.bytes);
  r.memcpy_ns = time_ns(
      [&] {
        clobber(src.data());
        std::memcpy(dst.data(), src.data(), r.bytes);
        clobber(dst.data());
      },
      iters, reps);
  return r;
}

// --- outputs through the C API ---------------------------------------------------------------

/// realtime clock minus monotonic, from the closest of a few back-to-back readings.
int64_t realtime_minus_monotonic_ns() {
  int64_t best_span = INT64_MAX, offset = 0;
  for (int k = 0; k < 20; ++k) {
    timespec a{}, b{}, c{};
    clock_gettime(CLOCK_MONOTONIC, &a);
    clock_gettime(CLOCK_REALTIME, &b);
    clock_gettime(CLOCK_MONOTONIC, &c);
    auto ns = [](const timespec& t) { return int64_t{t.tv_sec} * 1000000000 + t.tv_nsec; };
    if (ns(c) - ns(a) < best_span) {
      best_span = ns(c) - ns(a);
      offset = ns(b) - (ns(a) + ns(c)) / 2;
    }
  }
  return offset;
}

struct Datagram {
  std::vector<uint8_t> bytes;
  int64_t received_ns = 0;  ///< monotonic, receive() returned
  int64_t arrived_ns = 0;   ///< monotonic, the kernel queued it on the socket (SO_TIMESTAMPNS)
};

/// A socket on 127.0.0.1 read by a thread of its own (poll, then every queued datagram).
class Receiver {
 public:
  Receiver() {
    sock_.open();
    sock_.set_receive_buffer(8 << 20);
    sock_.bind(net::ipv4_be(127, 0, 0, 1), 0);
    port_ = sock_.local_endpoint().port;
    int on = 1;
    setsockopt(sock_.fd(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
    offset_ns_ = realtime_minus_monotonic_ns();
    got_.reserve(32768);
    thread_ = std::thread([this] { run(); });
  }
  ~Receiver() { stop(); }
  uint16_t port() const { return port_; }
  /// Stops the thread; the datagrams received.
  std::vector<Datagram>& stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return got_;
  }

 private:
  void run() {
    std::vector<uint8_t> buf(65536);
    while (!stop_) {
      pollfd p{sock_.fd(), POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      for (;;) {
        iovec iov{buf.data(), buf.size()};
        alignas(cmsghdr) char control[256];
        msghdr h{};
        h.msg_iov = &iov;
        h.msg_iovlen = 1;
        h.msg_control = control;
        h.msg_controllen = sizeof control;
        const ssize_t n = recvmsg(sock_.fd(), &h, MSG_DONTWAIT);
        const int64_t now = monotonic_ns();
        if (n < 0) break;
        Datagram d;
        d.received_ns = now;
        d.arrived_ns = now;
        for (cmsghdr* c = CMSG_FIRSTHDR(&h); c; c = CMSG_NXTHDR(&h, c)) {
          if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
            timespec ts{};
            std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
            d.arrived_ns = int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec - offset_ns_;
          }
        }
        d.bytes.assign(buf.begin(), buf.begin() + n);
        got_.push_back(std::move(d));
      }
    }
  }

  net::UdpSocket sock_;
  uint16_t port_ = 0;
  int64_t offset_ns_ = 0;
  std::atomic<bool> stop_{false};
  std::vector<Datagram> got_;
  std::thread thread_;
};

/// The thread id of the thread named `name` in this process, or -1.
long thread_named(const std::string& name) {
  DIR* d = opendir("/proc/self/task");
  if (!d) return -1;
  long tid = -1;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream f(std::string("/proc/self/task/") + e->d_name + "/comm");
    std::string comm;
    std::getline(f, comm);
    if (comm == name) tid = std::atol(e->d_name);
  }
  closedir(d);
  return tid;
}

/// A thread's CPU time so far (ns, the first field of its schedstat), or -1.
int64_t thread_cpu_ns(long tid) {
  if (tid < 0) return -1;
  std::ifstream f("/proc/self/task/" + std::to_string(tid) + "/schedstat");
  long long ns = -1;
  f >> ns;
  return ns;
}

sh_output_status output_status(sh_tracker* t, sh_output_id id) {
  sh_output_status s{};
  s.struct_size = sizeof s;
  sh_tracker_get_output_status(t, id, &s);
  return s;
}

struct RunResult {
  std::string scheme;
  double rate_hz = 0, seconds = 0;
  double ticks_per_s = 0, datagrams_per_s = 0, sent_per_s = 0;
  uint64_t missed = 0, send_errors = 0, lost = 0;
  double step_mean_ns = 0, step_maxdev_ns = 0, cpu_us_per_s = -1;
  uint64_t steps = 0, long_steps = 0;
  // osc only, µs: each sample's first datagram.
  std::vector<double> to_received_us, to_arrived_us, wait_us, tick_to_arrived_us,
      arrived_to_received_us;
  double palm_total_p50_us = 0, palm_total_p99_us = 0;
};

RunResult run_output(Tracker& tr, const std::string& scheme, double rate_hz, double seconds) {
  RunResult r;
  r.scheme = scheme;
  r.rate_hz = rate_hz;
  Receiver rx;
  const std::string uri = scheme + "://127.0.0.1:" + std::to_string(rx.port()) +
                          "?rate_hz=" + std::to_string(static_cast<int>(rate_hz));
  sh_tracker_reset_channel_statistics(tr.t, SH_INVALID_ID);
  sh_output_id id = SH_INVALID_ID;
  if (sh_tracker_add_output(tr.t, uri.c_str(), &id) != SH_OK) {
    std::fprintf(stderr, "%s: %s\n", uri.c_str(), sh_get_last_error_message());
    std::abort();
  }
  const long tid = thread_named("sh-output-" + std::to_string(id));
  const sh_output_status s0 = output_status(tr.t, id);
  const int64_t w0 = monotonic_ns(), c0 = thread_cpu_ns(tid);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const sh_output_status s1 = output_status(tr.t, id);
  const int64_t w1 = monotonic_ns(), c1 = thread_cpu_ns(tid);
  sh_channel_statistics cs{};
  cs.struct_size = sizeof cs;
  sh_tracker_get_channel_statistics(tr.t, tr.palm, &cs);
  sh_tracker_remove_output(tr.t, id);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the last datagrams
  std::vector<Datagram>& got = rx.stop();

  const double span_s = static_cast<double>(w1 - w0) * 1e-9;
  r.seconds = span_s;
  r.ticks_per_s = static_cast<double>(s1.ticks - s0.ticks) / span_s;
  r.sent_per_s = static_cast<double>(s1.datagrams - s0.datagrams) / span_s;
  r.missed = s1.missed_ticks;
  r.send_errors = s1.send_errors;
  if (c0 >= 0 && c1 >= 0) r.cpu_us_per_s = static_cast<double>(c1 - c0) * 1e-3 / span_s;
  r.palm_total_p50_us = static_cast<double>(cs.total.p50_ns) * 1e-3;
  r.palm_total_p99_us = static_cast<double>(cs.total.p99_ns) * 1e-3;
  uint64_t in_span = 0;
  for (const Datagram& d : got) in_span += d.received_ns >= w0 && d.received_ns < w1;
  r.datagrams_per_s = static_cast<double>(in_span) / span_s;

  // Per stream (vmc: the status bundle; osc: each hand's bundle), the time tags' steps; for
  // osc, each sample's first datagram.
  const double period_ns = 1e9 / rate_hz;
  // Tick n's time tag is the wall clock at the start plus n/rate: the start on the wall clock,
  // from the status's monotonic start and the clocks' offset (taken back to back there too),
  // numbers each received tick, whatever ticks were missed before it.
  const int64_t start_unix_ns = s0.started_ns + realtime_minus_monotonic_ns();
  std::map<std::string, int64_t> last_tag, newest_sent;
  std::vector<double> steps_ns;
  std::vector<osc::Message> m;
  for (const Datagram& d : got) {
    m.clear();
    osc::decode(d.bytes.data(), d.bytes.size(), m);
    if (m.empty()) continue;
    std::string stream;
    int64_t newest = INT64_MIN;
    if (scheme == "vmc") {
      if (m[0].address == "/VMC/Ext/Bone/Pos") continue;
      stream = "status";
    } else {
      const std::string_view a = m[0].address;  // PREFIX/left|right/SEGMENT
      stream = a.find("/left/") != std::string_view::npos ? "left" : "right";
      for (const auto& x : m) {
        if (x.tags == "fffffffih") newest = std::max(newest, x.args[8].h);
      }
    }
    const int64_t tag_ns = osc::unix_ns_from_timetag(m[0].timetag);
    auto it = last_tag.find(stream);
    if (it != last_tag.end()) {
      const double step = static_cast<double>(tag_ns - it->second);
      const long k = std::lround(step / period_ns);
      if (k == 1) {
        steps_ns.push_back(step);
      } else {
        ++r.long_steps;  // a missed tick or a lost datagram
        r.lost += static_cast<uint64_t>(std::max(0L, k - 1));
      }
    }
    last_tag[stream] = tag_ns;
    if (scheme != "osc" || newest <= 0) continue;
    auto& sent = newest_sent[stream];
    if (newest <= sent) continue;  // this sample went out in an earlier tick
    sent = newest;
    const auto n = std::llround(static_cast<double>(tag_ns - start_unix_ns) / period_ns);
    const int64_t due = s0.started_ns + std::llround(static_cast<double>(n) * period_ns);
    r.to_received_us.push_back(static_cast<double>(d.received_ns - newest) * 1e-3);
    r.to_arrived_us.push_back(static_cast<double>(d.arrived_ns - newest) * 1e-3);
    r.wait_us.push_back(static_cast<double>(due - newest) * 1e-3);
    r.tick_to_arrived_us.push_back(static_cast<double>(d.arrived_ns - due) * 1e-3);
    r.arrived_to_received_us.push_back(static_cast<double>(d.received_ns - d.arrived_ns) * 1e-3);
  }
  r.steps = steps_ns.size();
  r.step_mean_ns = mean(steps_ns);
  for (double s : steps_ns) r.step_maxdev_ns = std::max(r.step_maxdev_ns, std::fabs(s - period_ns));
  return r;
}

/// The 1-minute load average (/proc/loadavg), "?" where there is none.
std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string one;
  f >> one;
  return one.empty() ? "?" : one;
}

std::string p3(const std::vector<double>& v, int decimals = 0) {
  return num(pct(v, 0.5), decimals) + " / " + num(pct(v, 0.99), decimals) + " / " +
         num(pct(v, 1.0), decimals);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out;
  double seconds = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else if (!std::strcmp(argv[i], "--markdown") && i + 1 < argc) {
      out = argv[++i];
    } else if (argv[i][0] != '-') {
      seconds = std::atof(argv[i]);
    }
  }
  if (seconds <= 0) seconds = quick ? 2 : 5;
  const std::string load0 = load_average();
  const int iters = quick ? 2000 : 20000, reps = quick ? 5 : 9;
  std::printf("%u hardware threads; outputs run %.0f s each; encode: median of %d x %d ticks\n",
              std::thread::hardware_concurrency(), seconds, reps, iters);

  Tracker tr;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // filters initialised

  // A realistic tick: both hands read once from the running simulated glove.
  output::OutputFrame frame;
  frame.convention = tr.convention;
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    sh_tracker_get_hand_pose(tr.t, static_cast<sh_hand>(h), &frame.hands[static_cast<size_t>(h)]);
  }
  frame.timetag = osc::timetag_from_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                std::chrono::system_clock::now().time_since_epoch())
                                                .count());
  frame.elapsed_s = 12.5;

#ifdef STEADYHAND_BENCH_LIBLO
  const std::string liblo = std::string("liblo ") + STEADYHAND_BENCH_LIBLO;
#else
  const std::string liblo = "liblo";
  std::printf(
      "liblo: not found at build time (pkg-config liblo; Debian liblo-dev): its column "
      "is skipped\n");
#endif
  struct Proto {
    const char* name;
    const char* uri;
  };
  const Proto protos[] = {{"vmc", "vmc://127.0.0.1:39539"}, {"osc", "osc://127.0.0.1:9000"}};
  std::vector<EncodeRow> enc;
  for (const Proto& p : protos) {
    EncodeRow r = encode_bench(p.uri, frame, iters, reps);
    const double msgs = static_cast<double>(r.messages);
    std::printf(
        "encode %s, both hands: %d datagrams, %u messages, %zu bytes a tick\n"
        "  FrameEncoder::encode (production)     %7.0f ns/tick %6.1f ns/message\n"
        "  osc::Writer alone, the same messages  %7.0f ns/tick %6.1f ns/message\n",
        p.name, r.datagrams, r.messages, r.bytes, r.ours, r.ours / msgs, r.writer, r.writer / msgs);
    if (r.liblo >= 0) {
      std::printf("  %-37s %7.0f ns/tick %6.1f ns/message (%.2fx osc::Writer)\n",
                  (liblo + ", the same messages").c_str(), r.liblo, r.liblo / msgs,
                  r.liblo / r.writer);
    }
    std::printf("  memcpy of %zu bytes                  %7.0f ns/tick\n", r.bytes, r.memcpy_ns);
    std::printf("  liblo's serialised bytes equal ours: %s\n", r.match.c_str());
    enc.push_back(r);
  }

  md << "## Pose outputs: encode cost, rate and latency (vmc://, osc://)\n\n"
     << "`bench/output/bench_output.cpp`: one tick of both hands, the pose read once from a "
        "running `sim:?hands=both` tracker. Encode: ns per tick (per OSC message), the median "
        "of "
     << reps << " × " << iters
     << " ticks. `FrameEncoder::encode` is the production encoder, the VMC mapping (local "
        "rotations against the T-pose, Unity's frame) included; `osc::Writer` and "
     << liblo
     << " build the same messages from their decoded arguments (serialisation only; liblo: "
        "`lo_message_new`, `lo_message_add_*`, `lo_bundle_new`, `lo_bundle_add_message`, "
        "`lo_bundle_serialise` into a buffer, `lo_bundle_free_recursive`); memcpy copies the "
        "tick's bytes.\n\n";
  md_row({"output", "a tick", "FrameEncoder::encode", "osc::Writer alone", liblo, "memcpy",
          "liblo's bytes = ours"});
  md_row({"---", "---", "---", "---", "---", "---", "---"});
  for (size_t k = 0; k < enc.size(); ++k) {
    const EncodeRow& r = enc[k];
    const double msgs = static_cast<double>(r.messages);
    auto cell = [&](double ns) { return num(ns, 0) + " (" + num(ns / msgs, 1) + ")"; };
    md_row({protos[k].name,
            std::to_string(r.datagrams) + " datagrams, " + std::to_string(r.messages) +
                " messages, " + std::to_string(r.bytes) + " B",
            cell(r.ours), cell(r.writer), r.liblo >= 0 ? cell(r.liblo) : "not built",
            num(r.memcpy_ns, 0), r.liblo >= 0 ? r.match : "—"});
  }

  // Rate (vmc and osc) and latency (osc) at each rate, one output at a time.
  std::vector<RunResult> runs;
  for (double rate : {60.0, 240.0, 1000.0}) {
    for (const char* scheme : {"vmc", "osc"}) {
      RunResult r = run_output(tr, scheme, rate, seconds);
      std::printf(
          "%s at %4.0f Hz, %.1f s: %.1f ticks/s, %.1f datagrams/s sent, %.1f received, %llu "
          "missed ticks, %llu send errors, %llu datagrams missing from the time tags; time-tag "
          "step mean %.3f ns (1/rate %.3f), max deviation %.0f ns over %llu steps, %llu longer "
          "steps; output thread CPU %.0f us/s\n",
          scheme, rate, r.seconds, r.ticks_per_s, r.sent_per_s, r.datagrams_per_s,
          static_cast<unsigned long long>(r.missed), static_cast<unsigned long long>(r.send_errors),
          static_cast<unsigned long long>(r.lost), r.step_mean_ns, 1e9 / rate, r.step_maxdev_ns,
          static_cast<unsigned long long>(r.steps), static_cast<unsigned long long>(r.long_steps),
          r.cpu_us_per_s);
      if (!r.to_received_us.empty()) {
        std::printf(
            "  latency (us, p50 / p99 / max) over %zu samples: sample -> datagram received %s; "
            "-> reaching the socket %s; of which sample -> its tick %s (mean %.0f, 1/(2 rate) "
            "%.0f), tick -> reaching the socket %s, -> receive() returned %s; palm channel "
            "sample -> publication (total) p50 %.0f, p99 %.0f\n",
            r.to_received_us.size(), p3(r.to_received_us).c_str(), p3(r.to_arrived_us).c_str(),
            p3(r.wait_us).c_str(), mean(r.wait_us), 0.5e6 / rate, p3(r.tick_to_arrived_us).c_str(),
            p3(r.arrived_to_received_us).c_str(), r.palm_total_p50_us, r.palm_total_p99_us);
      }
      runs.push_back(std::move(r));
    }
  }

  md << "\nRate: outputs through the C API (`sh_tracker_add_output`) to a socket on 127.0.0.1 "
        "read by a thread of this process, "
     << num(seconds, 0) << " s each, from the tracker above (the glove at " << kSimRate_hz
     << " Hz). Ticks/s from `sh_tracker_get_output_status`; datagrams/s as received; missing: "
        "datagrams the time tags' steps say never arrived (a step of k periods, k > 1, misses "
        "k − 1; vmc: the status bundles', one a tick; osc: each hand's, two a tick), a missed "
        "tick or a lost datagram; the time tags' step between consecutive ticks (one period) "
        "against 1/rate; the "
        "output thread's (`sh-output-N`) CPU from its `/proc/self/task/TID/schedstat`.\n\n";
  md_row({"output", "ticks/s", "datagrams/s received", "missed ticks", "send errors", "missing",
          "time-tag step mean (1/rate)", "max deviation", "output thread CPU (of one core)"});
  md_row({"---", "---", "---", "---", "---", "---", "---", "---", "---"});
  for (const RunResult& r : runs) {
    md_row({r.scheme + " at " + num(r.rate_hz, 0) + " Hz", num(r.ticks_per_s, 1),
            num(r.datagrams_per_s, 1), std::to_string(r.missed), std::to_string(r.send_errors),
            std::to_string(r.lost),
            num(r.step_mean_ns * 1e-3, 3) + " µs (" + num(1e6 / r.rate_hz, 3) + ")",
            num(r.step_maxdev_ns, 0) + " ns",
            r.cpu_us_per_s >= 0 ? num(r.cpu_us_per_s / 1e4, 2) + " %" : "—"});
  }

  md << "\nLatency of `osc://` (its segment messages carry `timestamp_ns`, the sample time on "
        "the tracker clock, CLOCK_MONOTONIC), each sample's first datagram, µs p50 / p99 / max. "
        "A sample is stamped by the simulator at its host time; the pipeline makes it readable "
        "within microseconds (the palm channel's `total` p50 from "
        "`sh_tracker_get_channel_statistics`, same run); it then waits for the output's next "
        "tick (uniform in 0 .. 1/rate: the glove's "
     << kSimRate_hz
     << " Hz is below every rate here, so every sample goes out in the first tick after it); "
        "the tick's thread wakes (a timed wait, with the kernel's timer slack), reads both hands, "
        "encodes and sends (tick → socket: from the tick's due time, start + n/rate, to the "
        "kernel's arrival stamp on the receiving socket, "
        "SO_TIMESTAMPNS, taken on loopback during the sender's `sendto`; the second hand's "
        "datagram includes the first's send); the receiving thread then wakes (socket → "
        "received).\n\n";
  md_row({"rate", "samples", "sample → received",
          "of which: sample → publication (palm "
          "total p50)",
          "sample → its tick (mean; 1/(2·rate))", "tick → socket", "socket → received"});
  md_row({"---", "---", "---", "---", "---", "---", "---"});
  for (const RunResult& r : runs) {
    if (r.to_received_us.empty()) continue;
    md_row({num(r.rate_hz, 0) + " Hz", std::to_string(r.to_received_us.size()),
            p3(r.to_received_us), num(r.palm_total_p50_us, 0),
            p3(r.wait_us) + " (" + num(mean(r.wait_us), 0) + "; " + num(0.5e6 / r.rate_hz, 0) + ")",
            p3(r.tick_to_arrived_us), p3(r.arrived_to_received_us)});
  }
  const RunResult& fast = runs.back();
  if (!fast.tick_to_arrived_us.empty()) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "\nAt 1000 Hz the tick's wait is at most 1 ms, and the output's own share — "
                  "the tick thread's wake-up, reading both hands, encoding and sending — is "
                  "%.0f µs p50 (%.0f p99) from the tick's due time to the datagram on the "
                  "receiving socket; encoding alone is %.1f µs a tick (the table above).\n",
                  pct(fast.tick_to_arrived_us, 0.5), pct(fast.tick_to_arrived_us, 0.99),
                  enc[1].ours * 1e-3);
    md << line;
    std::printf("%s", line + 1);
  }
  const std::string load1 = load_average();
  std::printf("load average (1 min) at the start %s, at the end %s, on %u hardware threads\n",
              load0.c_str(), load1.c_str(), std::thread::hardware_concurrency());
  md << "\nThe machine's load average (1 min): " << load0 << " at the start, " << load1
     << " at the end, on " << std::thread::hardware_concurrency()
     << " hardware threads: other processes' load delays the tick thread's and the receiver's "
        "wake-ups (the p99s and the missed ticks).\n";
  std::printf("\n%s", md.str().c_str());
  if (!out.empty()) std::ofstream(out) << md.str();
  return 0;
}
