#include <gtest/gtest.h>

#include "base/error.hpp"
#include "base/uri.hpp"

using namespace steadyhand;

TEST(Uri, ParsesSchemePathAndQuery) {
  Uri u = Uri::parse("yost:/dev/ttyACM0?hand=right&segment=index_proximal");
  EXPECT_EQ(u.scheme, "yost");
  EXPECT_EQ(u.path, "/dev/ttyACM0");
  ASSERT_EQ(u.query.size(), 2u);
  EXPECT_EQ(u.query[1].first, "segment");
  EXPECT_EQ(u.query[1].second, "index_proximal");
}

TEST(Uri, ParsesAuthorityWithPortAndIpv6) {
  Uri u = Uri::parse("natnet://127.0.0.1:1510?mode=unicast");
  EXPECT_TRUE(u.has_authority);
  EXPECT_EQ(u.host, "127.0.0.1");
  ASSERT_TRUE(u.port.has_value());
  EXPECT_EQ(*u.port, 1510);
  Uri v = Uri::parse("natnet://[::1]:1511");
  EXPECT_EQ(v.host, "::1");
  EXPECT_EQ(*v.port, 1511);
  Uri w = Uri::parse("NatNet://host");
  EXPECT_EQ(w.scheme, "natnet");
  EXPECT_FALSE(w.port.has_value());
}

TEST(Uri, PercentDecoding) {
  Uri u = Uri::parse("replay:my%20session.shrec?note=a%26b");
  EXPECT_EQ(u.path, "my session.shrec");
  EXPECT_EQ(u.query[0].second, "a&b");
}

TEST(Uri, MalformedInputIsAnErrorThatSaysWhat) {
  const char* bad[] = {"",
                       "noscheme",
                       ":x",
                       "1abc:x",
                       "sim:?=1",
                       "sim:?a",
                       "sim:?a=1&&b=2",
                       "natnet://:1510",
                       "natnet://h:0",
                       "natnet://h:99999",
                       "natnet://h:12x",
                       "sim:%zz",
                       "sim:%4",
                       "natnet://[::1"};
  for (const char* s : bad) {
    try {
      Uri::parse(s);
      ADD_FAILURE() << "accepted '" << s << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), SH_ERROR_URI) << s;
      EXPECT_NE(std::string(e.what()).find("bad source URI"), std::string::npos);
    }
  }
}

TEST(UriOptions, UnknownKeyIsNamed) {
  Uri u = Uri::parse("sim:?rate_hz=100&colour=red");
  UriOptions o(u);
  EXPECT_DOUBLE_EQ(o.get_double("rate_hz", 1, 1, 1000), 100.0);
  try {
    o.finish();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), SH_ERROR_URI);
    EXPECT_NE(std::string(e.what()).find("'colour'"), std::string::npos);
  }
}

TEST(UriOptions, BadValuesAreNamed) {
  auto expect_bad = [](const char* uri, auto get) {
    Uri u = Uri::parse(uri);
    UriOptions o(u);
    try {
      get(o);
      ADD_FAILURE() << uri;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), SH_ERROR_URI);
      EXPECT_NE(std::string(e.what()).find("key '"), std::string::npos) << e.what();
    }
  };
  expect_bad("sim:?rate_hz=fast", [](UriOptions& o) { o.get_double("rate_hz", 1, 1, 1000); });
  expect_bad("sim:?rate_hz=5000", [](UriOptions& o) { o.get_double("rate_hz", 1, 1, 1000); });
  expect_bad("sim:?seed=1.5", [](UriOptions& o) { o.get_int("seed", 1, 0, 10); });
  expect_bad("sim:?realtime=maybe", [](UriOptions& o) { o.get_bool("realtime", true); });
  expect_bad("sim:?hand=middle", [](UriOptions& o) { o.get_choice("hand", 0, {"left", "right"}); });
  expect_bad("sim:?bias_dps=1,2", [](UriOptions& o) { o.get_doubles("bias_dps", {}, 3); });
  Uri dup = Uri::parse("sim:?seed=1&seed=2");
  UriOptions o(dup);
  o.get_int("seed", 0, 0, 10);
  EXPECT_THROW(o.finish(), Error);
}
