// The driver's pure codec against the fact sheet's worked byte examples (section 14), plus
// resynchronisation and the sensor clock mapping.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "drivers/yost/clock_mapper.hpp"
#include "drivers/yost/codec.hpp"

using namespace steadyhand::yost;
using Bytes = std::vector<uint8_t>;

namespace {

// Example E: one streamed packet of slot 0x25 with header 0x4F (44 bytes).
const Bytes kPacketE4F = {0x00, 0x00, 0xBC, 0x61, 0x4E, 0xFF, 0x6F, 0x24, 0x3F, 0x00, 0x00,
                          0x00, 0xBE, 0x80, 0x00, 0x00, 0x3E, 0x00, 0x00, 0x00, 0x3D, 0x80,
                          0x00, 0x00, 0xBF, 0x80, 0x00, 0x00, 0x3D, 0x00, 0x00, 0x00, 0x3E,
                          0x80, 0x00, 0x00, 0xBF, 0x00, 0x00, 0x00, 0x3E, 0xC0, 0x00, 0x00};

Bytes packet_with_ts(uint32_t ts) {
  Bytes p = kPacketE4F;
  p[1] = static_cast<uint8_t>(ts >> 24);
  p[2] = static_cast<uint8_t>(ts >> 16);
  p[3] = static_cast<uint8_t>(ts >> 8);
  p[4] = static_cast<uint8_t>(ts);
  return p;
}

}  // namespace

TEST(YostCodec, ExampleA_SerialPlain) {
  EXPECT_EQ(encode_command(kStartPlain, cmd::kSerialNumber), (Bytes{0xF7, 0xED, 0xED}));
  const uint8_t reply[] = {0x12, 0x34, 0x56, 0x78};
  EXPECT_EQ(read_u32_be(reply), 0x12345678u);
}

TEST(YostCodec, ExampleB_SetHeader) {
  EXPECT_EQ(encode_set_header(kStartPlain, 0x43), (Bytes{0xF7, 0xDD, 0, 0, 0, 0x43, 0x20}));
  EXPECT_EQ(encode_set_header(kStartPlain, 0x4F), (Bytes{0xF7, 0xDD, 0, 0, 0, 0x4F, 0x2C}));
  EXPECT_EQ(encode_set_header(kStartPlain, 0x00), (Bytes{0xF7, 0xDD, 0, 0, 0, 0x00, 0xDD}));
  EXPECT_EQ(encode_command(kStartPlain, cmd::kGetHeader), (Bytes{0xF7, 0xDE, 0xDE}));
  const uint8_t back[] = {0, 0, 0, 0x43};
  EXPECT_EQ(read_u32_be(back), 0x43u);
  EXPECT_EQ(hdr::kDriverBits, 0x4Fu);
}

TEST(YostCodec, ExampleC_SerialWithHeader43) {
  EXPECT_EQ(encode_command(kStartHeader, cmd::kSerialNumber), (Bytes{0xF9, 0xED, 0xED}));
  const Bytes reply = {0x00, 0x00, 0x0F, 0x42, 0x40, 0x04, 0x12, 0x34, 0x56, 0x78};
  ASSERT_EQ(header_size(0x43), 6u);
  Header h = parse_header(0x43, reply.data());
  EXPECT_EQ(h.status, 0);
  EXPECT_EQ(h.timestamp_us, 1000000u);
  EXPECT_EQ(h.length, 4);
  EXPECT_EQ(read_u32_be(reply.data() + 6), 0x12345678u);
}

TEST(YostCodec, ExampleD_StreamingSetup) {
  EXPECT_EQ(encode_set_slots(kStartPlain, {{0x25, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}}),
            (Bytes{0xF7, 0x50, 0x25, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x6E}));
  EXPECT_EQ(encode_set_timing(kStartPlain, 5000, 0xFFFFFFFF, 0),
            (Bytes{0xF7, 0x52, 0x00, 0x00, 0x13, 0x88, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0, 0xE9}));
  EXPECT_EQ(encode_set_slots(kStartPlain, {{0x25, 0x00, 0xFA, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}}),
            (Bytes{0xF7, 0x50, 0x25, 0x00, 0xFA, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x6A}));
  EXPECT_EQ(encode_set_slots(kStartPlain, {{0x40, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}}),
            (Bytes{0xF7, 0x50, 0x40, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x89}));
  EXPECT_EQ(encode_set_timing(kStartPlain, 10000, 0xFFFFFFFF, 0),
            (Bytes{0xF7, 0x52, 0x00, 0x00, 0x27, 0x10, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0, 0x85}));
  EXPECT_EQ(encode_set_timing(kStartPlain, 0, 0xFFFFFFFF, 0),
            (Bytes{0xF7, 0x52, 0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0, 0x4E}));
  EXPECT_EQ(encode_command(kStartHeader, cmd::kStartStreaming), (Bytes{0xF9, 0x55, 0x55}));
  // The start reply with header 0x4F: status, ts, echo 0x55, checksum 0, length 0.
  FrameDecoder d(0x4F);
  d.expect_reply(cmd::kStartStreaming, 0);
  const Bytes start_reply = {0x00, 0x00, 0xBC, 0x4D, 0xC6, 0x55, 0x00, 0x00};
  d.push(start_reply.data(), start_reply.size());
  const Frame* f = d.next();
  ASSERT_NE(f, nullptr);
  EXPECT_FALSE(f->streamed());
  EXPECT_EQ(f->header.echo, 0x55);
  EXPECT_EQ(f->header.timestamp_us, 0x00BC4DC6u);
  EXPECT_EQ(f->size, 0u);
  EXPECT_EQ(d.stats().resyncs, 0u);
}

TEST(YostCodec, ExampleE_StreamedPacket43) {
  const Bytes p43 = {0x00, 0x00, 0xBC, 0x61, 0x4E, 0x24, 0x3F, 0x00, 0x00, 0x00, 0xBE,
                     0x80, 0x00, 0x00, 0x3E, 0x00, 0x00, 0x00, 0x3D, 0x80, 0x00, 0x00,
                     0xBF, 0x80, 0x00, 0x00, 0x3D, 0x00, 0x00, 0x00, 0x3E, 0x80, 0x00,
                     0x00, 0xBF, 0x00, 0x00, 0x00, 0x3E, 0xC0, 0x00, 0x00};
  ASSERT_EQ(p43.size(), 42u);
  Header h = parse_header(0x43, p43.data());
  EXPECT_EQ(h.timestamp_us, 12345678u);
  EXPECT_EQ(h.length, 36);
  Components c = parse_components(p43.data() + 6);
  EXPECT_EQ(c.gyro, Eigen::Vector3f(0.5f, -0.25f, 0.125f));
  EXPECT_EQ(c.accel, Eigen::Vector3f(0.0625f, -1.0f, 0.03125f));
  EXPECT_EQ(c.mag, Eigen::Vector3f(0.25f, -0.5f, 0.375f));
  EXPECT_EQ(checksum(p43.data() + 6, 36), 0x6F);
}

TEST(YostCodec, ExampleE_StreamedPacket4FThroughDecoder) {
  FrameDecoder d(0x4F);
  d.set_stream_length(36);
  d.push(kPacketE4F.data(), kPacketE4F.size());
  const Frame* f = d.next();
  ASSERT_NE(f, nullptr);
  EXPECT_TRUE(f->streamed());
  EXPECT_EQ(f->header.timestamp_us, 12345678u);
  EXPECT_EQ(f->header.checksum, 0x6F);
  Components c = parse_components(f->data.data());
  EXPECT_EQ(c.gyro, Eigen::Vector3f(0.5f, -0.25f, 0.125f));
  EXPECT_EQ(c.mag, Eigen::Vector3f(0.25f, -0.5f, 0.375f));
  EXPECT_EQ(d.next(), nullptr);
  EXPECT_EQ(d.stats().stream_frames, 1u);
  EXPECT_EQ(d.stats().dropped_bytes, 0u);
}

TEST(YostCodec, ExampleF_StopFilterTare) {
  EXPECT_EQ(encode_command(kStartPlain, cmd::kStopStreaming), (Bytes{0xF7, 0x56, 0x56}));
  EXPECT_EQ(encode_set_filter_mode(kStartPlain, 0), (Bytes{0xF7, 0x7B, 0x00, 0x7B}));
  EXPECT_EQ(encode_set_filter_mode(kStartPlain, 1), (Bytes{0xF7, 0x7B, 0x01, 0x7C}));
  EXPECT_EQ(encode_command(kStartPlain, 0x60), (Bytes{0xF7, 0x60, 0x60}));
  EXPECT_EQ(encode_command(kStartPlain, 0x74, {0x00}), (Bytes{0xF7, 0x74, 0x00, 0x74}));
  EXPECT_EQ(encode_set_timestamp(kStartPlain, 0), (Bytes{0xF7, 0x5F, 0, 0, 0, 0, 0x5F}));
  EXPECT_EQ(encode_command(kStartPlain, 0xE8), (Bytes{0xF7, 0xE8, 0xE8}));
  EXPECT_EQ(encode_command(kStartPlain, 0xE7, {0x00, 0x0E, 0x10, 0x00}),
            (Bytes{0xF7, 0xE7, 0x00, 0x0E, 0x10, 0x00, 0x05}));
}

TEST(YostCodec, ExampleG_WirelessChecksumRule) {
  // The checksum covers everything after the start byte (logical id included).
  const uint8_t a[] = {0x02, 0xED};
  EXPECT_EQ(checksum(a, 2), 0xEF);
  const uint8_t b[] = {0x05, 0x6A, 0x02};
  EXPECT_EQ(checksum(b, 3), 0x71);
  const uint8_t c[] = {0x09, 0x77, 0, 0, 0, 0, 0xBF, 0x80, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(checksum(c, sizeof c), 0xBF);
}

TEST(YostCodec, ExampleH_IdentityQuaternion) {
  const uint8_t q[] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x3F, 0x80, 0, 0};
  auto v = parse_quaternion(q);
  EXPECT_EQ(v[0], 0.0f);
  EXPECT_EQ(v[1], 0.0f);
  EXPECT_EQ(v[2], 0.0f);
  EXPECT_EQ(v[3], 1.0f);
}

TEST(YostCodec, HeaderSizes) {
  EXPECT_EQ(header_size(0x43), 6u);
  EXPECT_EQ(header_size(0x47), 7u);
  EXPECT_EQ(header_size(0x4F), 8u);
  EXPECT_EQ(header_size(0x57), 8u);
  EXPECT_EQ(header_size(0x7F), 13u);
  EXPECT_EQ(header_size(0), 0u);
}

TEST(YostCodec, IdentityStrings) {
  auto v = parse_firmware_version("25Apr2013A00");
  ASSERT_TRUE(v);
  EXPECT_EQ(v->date_key(), 20130425);
  EXPECT_TRUE(parse_firmware_version("01Jan2016E00"));
  EXPECT_FALSE(parse_firmware_version("TSS 1.0     "));
  EXPECT_FALSE(parse_firmware_version("01Foo2016E00"));
  EXPECT_FALSE(parse_firmware_version("3.0.5"));
  std::string hw = "TSS-USB";
  hw.resize(32, ' ');
  EXPECT_EQ(parse_hardware_family(hw).value_or(""), "USB");
  std::string hh = "TSS-USB-HH              rev 1.0 ";
  EXPECT_EQ(parse_hardware_family(hh).value_or(""), "USB-HH");
  EXPECT_FALSE(parse_hardware_family("YL-USB"));
}

TEST(YostCodec, ChunkBoundariesDoNotMatter) {
  Bytes stream;
  for (uint32_t i = 0; i < 50; ++i) {
    Bytes p = packet_with_ts(1000u + 5000u * i);
    stream.insert(stream.end(), p.begin(), p.end());
  }
  for (size_t chunk : {1u, 3u, 7u, 44u, 45u, 1000u}) {
    FrameDecoder d(0x4F);
    d.set_stream_length(36);
    uint32_t n = 0;
    for (size_t at = 0; at < stream.size(); at += chunk) {
      d.push(stream.data() + at, std::min(chunk, stream.size() - at));
      while (const Frame* f = d.next()) {
        EXPECT_EQ(f->header.timestamp_us, 1000u + 5000u * n);
        ++n;
      }
    }
    EXPECT_EQ(n, 50u) << "chunk " << chunk;
    EXPECT_EQ(d.stats().resyncs, 0u);
  }
}

TEST(YostCodec, ResyncAfterGarbageCountsExactly) {
  std::mt19937 rng(7);
  Bytes stream;
  uint64_t garbage = 0;
  for (uint32_t i = 0; i < 40; ++i) {
    Bytes p = packet_with_ts(5000u * i);
    stream.insert(stream.end(), p.begin(), p.end());
    if (i % 10 == 5) {
      size_t n = 1 + rng() % 30;
      for (size_t k = 0; k < n; ++k) stream.push_back(static_cast<uint8_t>(rng() % 0xF0));
      garbage += n;
    }
  }
  // Leading garbage (a stale tail of a previous session) too.
  Bytes lead = {0x3E, 0x80, 0x00, 0x00, 0xBF};
  stream.insert(stream.begin(), lead.begin(), lead.end());
  garbage += lead.size();
  FrameDecoder d(0x4F);
  d.set_stream_length(36);
  d.push(stream.data(), stream.size());
  int n = 0;
  while (d.next()) ++n;
  EXPECT_EQ(n, 40);
  EXPECT_EQ(d.stats().resyncs, 5u);
  EXPECT_EQ(d.stats().framing_errors, 5u);
  EXPECT_EQ(d.stats().checksum_errors, 0u);
  EXPECT_EQ(d.stats().dropped_bytes, garbage);
}

TEST(YostCodec, BadChecksumLosesOnePacket) {
  Bytes stream;
  for (uint32_t i = 0; i < 10; ++i) {
    Bytes p = packet_with_ts(5000u * i);
    if (i == 4) p[20] ^= 0x01;  // one data bit flipped
    stream.insert(stream.end(), p.begin(), p.end());
  }
  FrameDecoder d(0x4F);
  d.set_stream_length(36);
  d.push(stream.data(), stream.size());
  std::vector<uint32_t> ts;
  while (const Frame* f = d.next()) ts.push_back(f->header.timestamp_us);
  ASSERT_EQ(ts.size(), 9u);
  EXPECT_EQ(ts[4], 25000u);  // packet 4 is gone, 5 follows
  EXPECT_EQ(d.stats().checksum_errors, 1u);
  EXPECT_EQ(d.stats().resyncs, 1u);
  EXPECT_EQ(d.stats().framing_errors, 0u);
  EXPECT_EQ(d.stats().dropped_bytes, 44u);
}

TEST(YostCodec, DroppedByteLosesOnePacket) {
  Bytes stream;
  for (uint32_t i = 0; i < 10; ++i) {
    Bytes p = packet_with_ts(5000u * i);
    if (i == 6) p.erase(p.begin() + 8);  // a non-zero data byte (0x3F) vanishes
    stream.insert(stream.end(), p.begin(), p.end());
  }
  FrameDecoder d(0x4F);
  d.set_stream_length(36);
  d.push(stream.data(), stream.size());
  int n = 0;
  while (d.next()) ++n;
  EXPECT_EQ(n, 9);
  EXPECT_EQ(d.stats().checksum_errors, 1u);
  EXPECT_EQ(d.stats().resyncs, 1u);
  EXPECT_EQ(d.stats().dropped_bytes, 43u);
}

TEST(YostCodec, DroppedZeroByteIsInvisibleToTheSum) {
  // Known limit of the one-byte checksum: a lost 0x00 data byte is replaced by the next
  // packet's status byte (also 0x00), so that packet passes with shifted data and the next
  // one is lost to a framing resync instead. Still one packet lost per fault.
  Bytes stream;
  for (uint32_t i = 0; i < 10; ++i) {
    Bytes p = packet_with_ts(5000u * i);
    if (i == 6) p.erase(p.begin() + 9);  // a 0x00 data byte
    stream.insert(stream.end(), p.begin(), p.end());
  }
  FrameDecoder d(0x4F);
  d.set_stream_length(36);
  d.push(stream.data(), stream.size());
  int n = 0;
  while (d.next()) ++n;
  EXPECT_EQ(n, 9);
  EXPECT_EQ(d.stats().checksum_errors, 0u);
  EXPECT_EQ(d.stats().framing_errors, 1u);
}

TEST(YostCodec, ReplyAmidStreamAndFailureReply) {
  FrameDecoder d(0x4F);
  d.set_stream_length(36);
  d.expect_reply(cmd::kSerialNumber, 4);
  Bytes s = packet_with_ts(1);
  const Bytes reply = {0x00, 0, 0, 0, 9, 0xED, 0x14, 0x04, 0x01, 0x02, 0x03, 0x0E};
  s.insert(s.end(), reply.begin(), reply.end());
  const Bytes fail = {0x01, 0, 0, 0, 9, 0xED, 0x00, 0x00};
  Bytes p2 = packet_with_ts(2);
  s.insert(s.end(), p2.begin(), p2.end());
  FrameDecoder d2 = d;
  d.push(s.data(), s.size());
  const Frame* f = d.next();
  ASSERT_TRUE(f && f->streamed());
  f = d.next();
  ASSERT_TRUE(f && !f->streamed());
  EXPECT_EQ(f->header.echo, 0xED);
  EXPECT_EQ(read_u32_be(f->data.data()), 0x0102030Eu);
  f = d.next();
  ASSERT_TRUE(f && f->streamed());
  EXPECT_EQ(d.stats().resyncs, 0u);
  // A failure header (status 1, length 0) is a frame too.
  d2.push(fail.data(), fail.size());
  f = d2.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->header.status, 1);
  // An echo nobody waits for is rejected.
  FrameDecoder d3(0x4F);
  d3.push(reply.data(), reply.size());
  EXPECT_EQ(d3.next(), nullptr);
}

TEST(YostClockMapper, KeepsSensorSpacingAndNeverRunsAhead) {
  ClockMapper m;
  const int64_t host0 = 1'000'000'000'000;
  std::mt19937 rng(3);
  int64_t prev = 0;
  for (int i = 0; i < 2000; ++i) {
    uint32_t us = 100u + 5000u * static_cast<uint32_t>(i);
    int64_t sample_host = host0 + int64_t{5'000'000} * i;
    int64_t latency = 80'000 + static_cast<int64_t>(rng() % 3'000'000);  // 0.08 .. 3 ms
    int64_t t = m.map(us, sample_host + latency);
    EXPECT_LE(t, sample_host + latency);
    if (i > 500) {  // converged: the minimum latency is found, spacing is the sensor's
      EXPECT_NEAR(static_cast<double>(t - prev), 5e6, 100e3);  // drift creep, then a new floor
      EXPECT_NEAR(static_cast<double>(t - sample_host), 80'000.0, 200'000.0);
    }
    prev = t;
  }
}

TEST(YostClockMapper, UnwrapsAcrossU32Wrap) {
  ClockMapper m;
  const int64_t host0 = 5'000'000'000;
  uint32_t us = 0xFFFFFFFFu - 12'000;  // 12 ms before the wrap
  int64_t prev = m.map(us, host0);
  for (int i = 1; i <= 10; ++i) {
    us += 5000;  // wraps modulo 2^32
    int64_t t = m.map(us, host0 + int64_t{5'000'000} * i + 100'000);
    EXPECT_NEAR(static_cast<double>(t - prev), 5e6, 300.0) << i;  // 50 ppm creep at most
    prev = t;
  }
  EXPECT_EQ(m.wraps(), 1u);
  EXPECT_EQ(m.jumps(), 0u);
  EXPECT_EQ(m.unwrapped_us(), int64_t{0xFFFFFFFF} - 12'000 + 50'000);
}

TEST(YostClockMapper, BackwardJumpRestarts) {
  ClockMapper m;
  m.map(10'000'000, 1'000'000'000);
  m.map(10'005'000, 1'005'000'000);
  int64_t t = m.map(1000, 1'010'000'000);  // sensor reset
  EXPECT_EQ(t, 1'010'000'000);
  EXPECT_EQ(m.jumps(), 1u);
}

TEST(YostClockMapper, BatchedArrivalsNeverGoBackwards) {
  // Packets read in one chunk share an arrival time; the first ones of a connection often
  // come as a batch. Mapped times must still increase.
  ClockMapper m;
  const int64_t a = 2'000'000'000;
  int64_t prev = m.map(1000, a);
  for (uint32_t k = 1; k < 5; ++k) {
    int64_t t = m.map(1000 + 5000 * k, a);  // same arrival
    EXPECT_GT(t, prev);
    EXPECT_LE(t, a + 4000);
    prev = t;
  }
  int64_t t = m.map(1000 + 5000 * 5, a + 5'100'000);
  EXPECT_GT(t, prev);
  EXPECT_LE(t, a + 5'100'000);
}
