// The OSC 1.0 codec: byte-identical to the golden VMC datagrams (python-osc's encoder), an
// encode -> decode property over random messages and nested bundles, every truncation and
// corruption of a packet refused with SH_ERROR_FORMAT, writer misuse refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "output/osc.hpp"

using namespace steadyhand;

namespace {

std::vector<uint8_t> golden(const char* name) {
  const char* dir = std::getenv("STEADYHAND_TEST_DATA");
  std::string path = std::string(dir ? dir : "tests/data") + "/natnet/golden/" + name;
  std::ifstream f(path, std::ios::binary);
  EXPECT_TRUE(f.good()) << path;
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

std::vector<uint8_t> bytes(const osc::Writer& w) {
  return std::vector<uint8_t>(w.data(), w.data() + w.size());
}

void bone_message(osc::Writer& w) {
  w.begin_message("/VMC/Ext/Bone/Pos", "sfffffff");
  w.add_string("RightHand");
  for (float v : {-0.25f, 0.f, 0.f, 0.f, 0.f, 0.f, 1.f}) w.add_float32(v);
  w.end_message();
}

sh_result code_of_decode(const std::vector<uint8_t>& p) {
  std::vector<osc::Message> out;
  try {
    osc::decode(p.data(), p.size(), out);
  } catch (const Error& e) {
    return e.code();
  }
  return SH_OK;
}

}  // namespace

TEST(Osc, EncodesTheGoldenBoneMessageByteForByte) {
  osc::Writer w;
  bone_message(w);
  EXPECT_TRUE(w.complete());
  EXPECT_EQ(bytes(w), golden("vmc_bone_pos_righthand.bin"));
}

TEST(Osc, EncodesTheGoldenBundleByteForByte) {
  osc::Writer w;
  w.begin_bundle(osc::kImmediately);
  w.begin_message("/VMC/Ext/OK", "i");
  w.add_int32(1);
  w.end_message();
  bone_message(w);
  w.end_bundle();
  EXPECT_EQ(w.messages(), 2u);
  EXPECT_EQ(bytes(w), golden("vmc_bundle_ok_then_bone.bin"));
}

TEST(Osc, DecodesTheGoldenBundle) {
  auto p = golden("vmc_bundle_ok_then_bone.bin");
  std::vector<osc::Message> m;
  osc::decode(p.data(), p.size(), m);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].address, "/VMC/Ext/OK");
  EXPECT_EQ(m[0].tags, "i");
  EXPECT_EQ(m[0].args[0].i, 1);
  EXPECT_EQ(m[0].timetag, osc::kImmediately);
  EXPECT_EQ(m[0].depth, 1);
  EXPECT_EQ(m[1].address, "/VMC/Ext/Bone/Pos");
  ASSERT_EQ(m[1].args.size(), 8u);
  EXPECT_EQ(m[1].args[0].s, "RightHand");
  EXPECT_EQ(m[1].args[1].f, -0.25f);
  EXPECT_EQ(m[1].args[7].f, 1.0f);
}

TEST(Osc, TimeTagsRoundTripToTheNanosecond) {
  // 2026-12-24 00:00:00 UTC and a fraction.
  const int64_t t = 1797984000LL * 1000000000LL + 123456789;
  const uint64_t tag = osc::timetag_from_unix_ns(t);
  EXPECT_EQ(tag >> 32, 1797984000ull + osc::kNtpUnixOffsetS);
  EXPECT_LE(std::llabs(osc::unix_ns_from_timetag(tag) - t), 1);
  // A 60 Hz period advances the tag by 2^32 / 60 within one unit.
  const uint64_t next = osc::timetag_from_unix_ns(t + 16666667);
  EXPECT_NEAR(double(next - tag), 4294967296.0 / 60, 2.0);
}

// Random messages in random nested bundles, encoded then decoded: the same messages.
TEST(Osc, EncodeThenDecodeIsTheIdentity) {
  std::mt19937 rng(20261224);
  auto rnd = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  const char kTags[] = {'i', 'f', 's', 'h', 'd', 't'};
  struct Want {
    std::string address, tags;
    std::vector<osc::Argument> args;
    std::vector<std::string> strings;
    uint64_t timetag;
  };
  for (int round = 0; round < 2000; ++round) {
    osc::Writer w;
    std::vector<Want> want;
    std::vector<uint64_t> tags_stack;
    const bool bundle = rnd(3) != 0;
    if (bundle) {
      tags_stack.push_back(rng());
      w.begin_bundle(tags_stack.back());
    }
    const int count = bundle ? rnd(6) : 1;
    for (int k = 0; k < count; ++k) {
      if (bundle && rnd(4) == 0 && tags_stack.size() < 4) {
        tags_stack.push_back((uint64_t{rng()} << 32) | rng());
        w.begin_bundle(tags_stack.back());
      }
      Want m;
      m.address = "/";
      for (int c = rnd(20); c > 0; --c) m.address.push_back(static_cast<char>('a' + rnd(26)));
      for (int c = rnd(9); c > 0; --c) m.tags.push_back(kTags[rnd(6)]);
      m.timetag = tags_stack.empty() ? osc::kImmediately : tags_stack.back();
      w.begin_message(m.address, m.tags);
      for (char t : m.tags) {
        osc::Argument a;
        a.tag = t;
        switch (t) {
          case 'i': w.add_int32(a.i = static_cast<int32_t>(rng())); break;
          case 'f': w.add_float32(a.f = static_cast<float>(rng()) * 1e-3f - 2e6f); break;
          case 's': {
            std::string s;
            for (int c = rnd(11); c > 0; --c) s.push_back(static_cast<char>('A' + rnd(26)));
            m.strings.push_back(s);
            w.add_string(s);
            break;
          }
          case 'h': w.add_int64(a.h = static_cast<int64_t>((uint64_t{rng()} << 32) | rng())); break;
          case 'd': w.add_double(a.d = std::ldexp(double(rng()), -7 - rnd(40))); break;
          case 't': w.add_timetag(a.t = (uint64_t{rng()} << 32) | rng()); break;
        }
        m.args.push_back(a);
      }
      w.end_message();
      want.push_back(m);
      if (tags_stack.size() > 1 && rnd(3) == 0) {
        w.end_bundle();
        tags_stack.pop_back();
      }
    }
    while (!tags_stack.empty()) {
      w.end_bundle();
      tags_stack.pop_back();
    }
    ASSERT_TRUE(w.complete());
    ASSERT_EQ(w.size() % 4, 0u);
    std::vector<osc::Message> got;
    osc::decode(w.data(), w.size(), got);
    ASSERT_EQ(got.size(), want.size()) << "round " << round;
    for (size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(got[i].address, want[i].address);
      ASSERT_EQ(got[i].tags, want[i].tags);
      ASSERT_EQ(got[i].timetag, want[i].timetag);
      size_t s = 0;
      for (size_t j = 0; j < want[i].args.size(); ++j) {
        const osc::Argument& a = want[i].args[j];
        const osc::Argument& b = got[i].args[j];
        ASSERT_EQ(a.tag, b.tag);
        switch (a.tag) {
          case 'i': ASSERT_EQ(a.i, b.i); break;
          case 'f': ASSERT_EQ(a.f, b.f); break;
          case 's': ASSERT_EQ(b.s, want[i].strings[s++]); break;
          case 'h': ASSERT_EQ(a.h, b.h); break;
          case 'd': ASSERT_EQ(a.d, b.d); break;
          case 't': ASSERT_EQ(a.t, b.t); break;
        }
      }
    }
  }
}

TEST(Osc, EveryTruncationIsAFormatError) {
  for (const char* name : {"vmc_bone_pos_righthand.bin", "vmc_bundle_ok_then_bone.bin"}) {
    auto p = golden(name);
    for (size_t n = 0; n < p.size(); ++n) {
      std::vector<uint8_t> cut(p.begin(), p.begin() + static_cast<long>(n));
      // A bundle cut at an element boundary is a shorter, valid bundle.
      sh_result r = code_of_decode(cut);
      if (r == SH_OK) {
        EXPECT_EQ(std::string(name), "vmc_bundle_ok_then_bone.bin");
        EXPECT_TRUE(n == 16 || n == 40) << n;
      } else {
        EXPECT_EQ(r, SH_ERROR_FORMAT) << name << " cut at " << n;
      }
    }
  }
}

TEST(Osc, CorruptPacketsAreFormatErrorsNamingTheFault) {
  auto msg = golden("vmc_bone_pos_righthand.bin");
  auto bundle = golden("vmc_bundle_ok_then_bone.bin");
  auto expect_fault = [](std::vector<uint8_t> p, const char* fault) {
    std::vector<osc::Message> out;
    try {
      osc::decode(p.data(), p.size(), out);
      ADD_FAILURE() << "decoded: " << fault;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), SH_ERROR_FORMAT);
      EXPECT_NE(std::string(e.what()).find(fault), std::string::npos) << e.what();
    }
  };
  auto p = msg;
  p[0] = 'V';
  expect_fault(p, "does not start with '/'");
  p = msg;
  p[0x14] = 'x';
  expect_fault(p, "does not start with ','");
  p = msg;
  p[0x15] = 'Q';
  expect_fault(p, "unknown type tag 'Q'");
  p = msg;
  for (size_t i = 0; i < p.size(); ++i) p[i] = p[i] ? p[i] : 'z';  // no NUL anywhere
  expect_fault(p, "without its NUL");
  p = bundle;
  p[16 + 3] = 0x15;  // the first element's size: not a multiple of 4
  expect_fault(p, "not a positive multiple of 4");
  p = bundle;
  p[16 + 3] = 0x7c;  // past the end
  expect_fault(p, "truncated bundle element");
  p = msg;
  p.insert(p.end(), {0, 0, 0, 0});
  expect_fault(p, "bytes after the last argument");
  // Bundles nested deeper than the limit.
  std::vector<uint8_t> deep = msg;
  for (int d = 0; d <= osc::kMaxBundleDepth; ++d) {
    std::vector<uint8_t> b = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
    const uint32_t n = static_cast<uint32_t>(deep.size());
    b.insert(b.end(), {uint8_t(n >> 24), uint8_t(n >> 16), uint8_t(n >> 8), uint8_t(n)});
    b.insert(b.end(), deep.begin(), deep.end());
    deep = b;
  }
  expect_fault(deep, "nested too deep");
}

TEST(Osc, WriterMisuseIsRefused) {
  auto misuse = [](auto f) {
    osc::Writer w;
    try {
      f(w);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), SH_ERROR_INTERNAL);
    }
  };
  misuse([](osc::Writer& w) { w.begin_message("no-slash", ""); });
  misuse([](osc::Writer& w) { w.begin_message("/a", "x"); });
  misuse([](osc::Writer& w) {
    w.begin_message("/a", "i");
    w.add_float32(1);
  });
  misuse([](osc::Writer& w) {
    w.begin_message("/a", "i");
    w.end_message();
  });
  misuse([](osc::Writer& w) {
    w.begin_message("/a", "");
    w.end_message();
    w.begin_message("/b", "");  // a packet holds one message
  });
  misuse([](osc::Writer& w) { w.end_bundle(); });
  misuse([](osc::Writer& w) {
    w.begin_bundle(1);
    w.begin_message("/a", "i");
    w.end_bundle();
  });
  // Cleared, the writer is reusable.
  osc::Writer w;
  w.begin_message("/a", "");
  w.end_message();
  w.clear();
  bone_message(w);
  EXPECT_EQ(bytes(w), golden("vmc_bone_pos_righthand.bin"));
}
