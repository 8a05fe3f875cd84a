// The demo checked as a person would look at it (issue 18): the pane labels are uncovered and
// their text stays inside them; with a strong gyro bias the uncorrected hand leaves the truth
// while the corrected ones stay on it, large in their panes, measured and inferred segments in
// different colours; a sensor unplugged mid-run turns its segments grey and no others; and a
// window under Xvfb driven with synthetic input (xdotool) connects a Yost sensor, switches to a
// single view and orbits. Dev build only (GL under ASan leaks in Mesa): tests/demo/CMakeLists.txt
// registers it without sanitizers.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/run_process.hpp"
#include "demo_view.hpp"
#include "look_helpers.hpp"

using namespace steadyhand::testing;
using namespace steadyhand::testing::look;
using nlohmann::json;

namespace {

using Rgb = std::array<int, 3>;

Rgb colour_of(const json& label) {
  const json& c = label.at("colour");
  return {c.at(0).get<int>(), c.at(1).get<int>(), c.at(2).get<int>()};
}

bool is(const unsigned char* p, const Rgb& c) {
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
}

}  // namespace

TEST(DemoLook, PaneLabelsAreUncoveredAndTheirColourIsOnlyInsideThem) {
  TempDir dir("look-labels");
  KeepForLooking keep(dir.path(), "look-labels");
  ProcessResult r =
      run_demo_headless("--size 1280x720 --frames 90 --out " + shell_quote(dir.path()) +
                        " 'sim:?motion=demo&realtime=0&duration_s=30&speed=2'");
  ASSERT_EQ(r.exit_code, 0);
  json layout = read_json(dir / "demo.json");
  ASSERT_TRUE(layout.is_object()) << "no demo.json beside demo.png:\n"
                                  << read_text(dir / "demo.json");
  Image img(dir / "demo.png");
  ASSERT_TRUE(img.ok());
  const int W = layout.at("width").get<int>(), H = layout.at("height").get<int>();
  ASSERT_EQ(W, img.w);
  ASSERT_EQ(H, img.h);
  const json& labels = layout.at("labels");
  const json& windows = layout.at("windows");
  const json& panes = layout.at("panes");
  ASSERT_EQ(panes.size(), 3u) << "split view: OFF | PAPER | IMPROVED";
  ASSERT_EQ(labels.size(), panes.size()) << "one label per pane";
  EXPECT_GE(windows.size(), 1u) << "the default run shows its panels";

  std::vector<Rect> label_rects;
  std::set<std::string> modes_labelled;
  for (const json& l : labels) {
    Rect lr = rect_of(l);
    std::string name = l.at("name").get<std::string>(), text = l.at("text").get<std::string>();
    SCOPED_TRACE(name + " '" + text + "' " + lr.str());
    EXPECT_TRUE(lr.inside(W, H)) << "inside the frame";
    EXPECT_GE(lr.h, 18) << "a large label";
    for (const json& w : windows) {
      EXPECT_FALSE(lr.intersects(rect_of(w)))
          << "covered by window '" << w.at("name").get<std::string>() << "' " << rect_of(w).str();
    }
    for (const Rect& other : label_rects) EXPECT_FALSE(lr.intersects(other)) << other.str();
    // Its pane ("pane MODE"): the label says the mode and lies in that pane.
    bool in_pane = false;
    for (const json& p : panes) {
      std::string mode = p.at("mode").get<std::string>();
      if (name != "pane " + mode) continue;
      Rect pr = rect_of(p);
      in_pane = pr.contains(lr.x, lr.y) && pr.contains(lr.x + lr.w - 1, lr.y + lr.h - 1);
      EXPECT_NE(text.find(mode), std::string::npos) << "the label says its mode";
      modes_labelled.insert(mode);
    }
    EXPECT_TRUE(in_pane) << "the label lies in its own pane";
    label_rects.push_back(lr);
  }
  EXPECT_EQ(modes_labelled, (std::set<std::string>{"OFF", "PAPER", "IMPROVED"}));

  // The text's own colour: present inside each label (the text is drawn and not covered), and
  // (almost) nowhere else. A lit 3D scene shades surfaces through many 24-bit colours, so a
  // stray pixel of the hand, the grid or a plot may match a label colour by chance: a handful
  // (<= 20 of the 921,600 pixels) is allowed; label text spilling out of a rect that is too small
  // gives hundreds.
  for (size_t i = 0; i < labels.size(); ++i) {
    const Rgb c = colour_of(labels[i]);
    const Rect& lr = label_rects[i];
    long inside = 0, outside = 0;
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        if (!is(img.at(x, y), c)) continue;
        bool in_any = false;
        for (const Rect& q : label_rects) in_any = in_any || q.contains(x, y);
        if (lr.contains(x, y))
          ++inside;
        else if (!in_any)
          ++outside;
      }
    }
    std::printf("label %s colour (%d,%d,%d): %ld pixels inside its rect, %ld outside all labels\n",
                labels[i].at("name").get<std::string>().c_str(), c[0], c[1], c[2], inside, outside);
    EXPECT_GE(inside, 40) << "the label's text is drawn in its colour inside its rect";
    EXPECT_LE(outside, 20) << "the label's colour outside every label rect";
  }
}

namespace {

struct Mask {
  long area = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};

Mask mask_in(const Image& m, const Rect& pane) {
  Mask k;
  for (int y = pane.y; y < pane.y + pane.h; ++y) {
    for (int x = pane.x; x < pane.x + pane.w; ++x) {
      if (!m.white(x, y)) continue;
      ++k.area;
      k.x0 = std::min(k.x0, x);
      k.y0 = std::min(k.y0, y);
      k.x1 = std::max(k.x1, x);
      k.y1 = std::max(k.y1, y);
    }
  }
  return k;
}

/// White in the mask, and in its 2-pixel neighbourhood (away from the silhouette's edge).
bool deep_inside(const Image& m, int x, int y) {
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      int u = x + dx, v = y + dy;
      if (u < 0 || v < 0 || u >= m.w || v >= m.h || !m.white(u, v)) return false;
    }
  }
  return true;
}

/// Two groups of colours by k-means (k = 2): their centres, sizes, the distance between the
/// centres and the median distance of a colour to its group's centre.
struct ColourGroups {
  std::array<std::array<double, 3>, 2> centre{};
  std::array<size_t, 2> size{};
  double distance = 0, spread = 0;
};

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

ColourGroups two_groups(const std::vector<std::array<double, 3>>& v) {
  ColourGroups g;
  std::array<double, 3> mean{};
  for (const auto& c : v)
    for (int k = 0; k < 3; ++k) mean[k] += c[k] / static_cast<double>(v.size());
  auto farthest = [&](const std::array<double, 3>& from) {
    size_t best = 0;
    for (size_t i = 1; i < v.size(); ++i)
      if (dist(v[i], from) > dist(v[best], from)) best = i;
    return v[best];
  };
  g.centre[0] = farthest(mean);
  g.centre[1] = farthest(g.centre[0]);
  std::vector<int> of(v.size(), 0);
  for (int iter = 0; iter < 30; ++iter) {
    std::array<std::array<double, 3>, 2> sum{};
    g.size = {0, 0};
    for (size_t i = 0; i < v.size(); ++i) {
      of[i] = dist(v[i], g.centre[1]) < dist(v[i], g.centre[0]) ? 1 : 0;
      ++g.size[static_cast<size_t>(of[i])];
      for (int k = 0; k < 3; ++k) sum[static_cast<size_t>(of[i])][k] += v[i][k];
    }
    for (size_t j = 0; j < 2; ++j)
      if (g.size[j])
        for (int k = 0; k < 3; ++k) g.centre[j][k] = sum[j][k] / static_cast<double>(g.size[j]);
  }
  std::vector<double> d;
  for (size_t i = 0; i < v.size(); ++i)
    d.push_back(dist(v[i], g.centre[static_cast<size_t>(of[i])]));
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  g.spread = d.empty() ? 0 : d[d.size() / 2];
  g.distance = dist(g.centre[0], g.centre[1]);
  return g;
}

}  // namespace

TEST(DemoLook, WithAStrongGyroBiasOnlyTheUncorrectedHandLeavesTheTruth) {
  // 60 s of a moving hand with a 2 deg/s bias on every gyro, 30x real time.
  TempDir dir("look-iou");
  KeepForLooking keep(dir.path(), "look-iou");
  ProcessResult r = run_demo_headless(
      "--masks --size 1280x720 --until finished --frames 100000 --out " + shell_quote(dir.path()) +
      " 'sim:?motion=slow_rotation&bias_dps=2&realtime=0&duration_s=60&speed=30'");
  ASSERT_EQ(r.exit_code, 0);
  json layout = read_json(dir / "demo.json");
  ASSERT_TRUE(layout.is_object()) << "no demo.json";
  const json& panes = layout.at("panes");
  ASSERT_EQ(panes.size(), 3u);
  std::map<std::string, double> iou;
  for (const json& p : panes) {
    const std::string mode = p.at("mode").get<std::string>();
    SCOPED_TRACE(mode);
    const Rect pane = rect_of(p);
    Image hand(dir / ("demo_mask_" + mode + "_hand.png")),
        truth(dir / ("demo_mask_" + mode + "_truth.png"));
    ASSERT_TRUE(hand.ok() && truth.ok()) << "masks of pane " << mode;
    ASSERT_EQ(hand.w, layout.at("width").get<int>());
    long both = 0, either = 0;
    for (int y = pane.y; y < pane.y + pane.h; ++y) {
      for (int x = pane.x; x < pane.x + pane.w; ++x) {
        bool a = hand.white(x, y), b = truth.white(x, y);
        both += a && b;
        either += a || b;
      }
    }
    Mask hm = mask_in(hand, pane), tm = mask_in(truth, pane);
    ASSERT_GT(hm.area, 0) << "the hand is drawn in its pane";
    ASSERT_GT(tm.area, 0) << "the truth hand is drawn in its pane";
    iou[mode] = static_cast<double>(both) / static_cast<double>(either);
    const int bbox_h = hm.y1 - hm.y0 + 1;
    std::printf(
        "%-8s IoU(hand, truth) %.3f; hand %ld px, bounding box %dx%d in a %dx%d pane; "
        "error %s deg\n",
        mode.c_str(), iou[mode], hm.area, hm.x1 - hm.x0 + 1, hm.y1 - hm.y0 + 1, pane.w, pane.h,
        p.at("error_deg").dump().c_str());
    EXPECT_GE(bbox_h, pane.h / 4) << "the hand's bounding box is >= 25 % of the pane's height";
  }
  ASSERT_EQ(iou.size(), 3u);
  EXPECT_LT(iou["OFF"], 0.5) << "120 deg of gyro drift: the uncorrected hand is elsewhere";
  EXPECT_GT(iou["PAPER"], 0.8);
  EXPECT_GT(iou["IMPROVED"], 0.8);

  // Measured and inferred segments differ in colour. The glove measures the palm and two index
  // segments; the other fingers are inferred, drawn in another colour. Lighting multiplies a
  // surface's colour, so each pixel is taken as its colour over its brightest channel (shading
  // cancels out): the hand's pixels then fall in two tight groups, far apart.
  Image shot(dir / "demo.png"), mask(dir / "demo_mask_IMPROVED_hand.png");
  ASSERT_TRUE(shot.ok() && mask.ok());
  Rect pane;
  for (const json& p : panes)
    if (p.at("mode") == "IMPROVED") pane = rect_of(p);
  std::vector<std::array<double, 3>> px;
  for (int y = pane.y; y < pane.y + pane.h; ++y) {
    for (int x = pane.x; x < pane.x + pane.w; ++x) {
      if (!deep_inside(mask, x, y)) continue;
      const unsigned char* c = shot.at(x, y);
      double m = std::max({c[0], c[1], c[2]});
      if (m < 40) continue;  // too dark to tell a colour
      px.push_back({c[0] / m, c[1] / m, c[2] / m});
    }
  }
  ASSERT_GT(px.size(), 200u) << "pixels inside the hand's silhouette";
  ColourGroups g = two_groups(px);
  std::printf(
      "hand colours (over the brightest channel): %zu px in groups (%.2f %.2f %.2f) x %zu "
      "and (%.2f %.2f %.2f) x %zu, %.3f apart, median spread %.3f\n",
      px.size(), g.centre[0][0], g.centre[0][1], g.centre[0][2], g.size[0], g.centre[1][0],
      g.centre[1][1], g.centre[1][2], g.size[1], g.distance, g.spread);
  // Each group >= 10 % of the pixels: the inferred fingers are a good part of the hand, and a
  // few highlights, edges or truth-wireframe pixels must not pass for a second colour.
  EXPECT_GE(g.size[0], px.size() / 10);
  EXPECT_GE(g.size[1], px.size() / 10);
  EXPECT_GT(g.distance, 0.1) << "two distinct colours";
  EXPECT_LT(g.spread, g.distance / 4) << "two tight groups, not one spread of shades";
}

// ---- the window, driven as a person would ---------------------------------------------------

namespace {

bool have(const char* tool) {
  return run_process(std::string("command -v ") + tool + " >/dev/null 2>&1").exit_code == 0;
}

/// Runs xdotool with `args` on display `display`; its output.
std::string xdo(const std::string& display, const std::string& args) {
  ProcessResult r = run_process("DISPLAY=" + display + " timeout 10 xdotool " + args + " 2>&1");
  return r.out;
}

const json* find_named(const json& list, const std::string& name) {
  if (!list.is_array()) return nullptr;
  for (const json& w : list)
    if (w.value("name", "") == name) return &w;
  return nullptr;
}

const json* source_with(const json& layout, const std::string& path) {
  if (!layout.is_object() || !layout.contains("sources")) return nullptr;
  for (const json& s : layout.at("sources"))
    if (s.value("uri", "").find(path) != std::string::npos) return &s;
  return nullptr;
}

/// The pseudo-terminal of sensor `index` of a Yost emulator writing to `log` (waits up to 10 s
/// for the line naming it); empty if none.
std::string emulated_port(const std::string& log, int index) {
  std::string pty;
  wait_for(10, [&] {
    const std::string text = read_text(log);
    const std::string tag = "sensor " + std::to_string(index) + ": ";
    const size_t at = text.find(tag);
    if (at == std::string::npos) return false;
    const size_t from = at + tag.size(), to = text.find_first_of(" \n", from);
    if (to == std::string::npos) return false;
    pty = text.substr(from, to - from);
    return true;
  });
  return pty;
}

/// Fraction of pixels of `region` (minus the `skip` rectangles) that differ by > 40 in a channel.
double changed(const Image& a, const Image& b, const Rect& region, const std::vector<Rect>& skip) {
  long n = 0, d = 0;
  for (int y = region.y; y < region.y + region.h; ++y) {
    for (int x = region.x; x < region.x + region.w; ++x) {
      bool skipped = false;
      for (const Rect& s : skip) skipped = skipped || s.contains(x, y);
      if (skipped) continue;
      ++n;
      const unsigned char *p = a.at(x, y), *q = b.at(x, y);
      if (std::abs(p[0] - q[0]) > 40 || std::abs(p[1] - q[1]) > 40 || std::abs(p[2] - q[2]) > 40)
        ++d;
    }
  }
  return n ? static_cast<double>(d) / static_cast<double>(n) : 0.0;
}

}  // namespace

TEST(DemoLook, AWindowUnderXvfbConnectsAYostSensorTypedInAndOrbitsOnADrag) {
  if (!have("Xvfb") || !have("xdotool"))
    GTEST_SKIP() << "Xvfb or xdotool not installed (Debian: apt-get install xvfb xdotool)";
  TempDir dir("look-window");
  KeepForLooking keep(dir.path(), "look-window");
  // Xvfb picks a free display itself and writes its number to our pipe.
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  Child xvfb({"Xvfb", "-displayfd", "3", "-screen", "0", "1280x800x24", "-nolisten", "tcp"},
             dir / "xvfb.log", {}, fds[1], 3);
  close(fds[1]);
  ASSERT_TRUE(xvfb.started());
  std::string number;
  {
    fcntl(fds[0], F_SETFL, O_NONBLOCK);
    wait_for(10, [&] {
      char c;
      while (read(fds[0], &c, 1) == 1) {
        if (c == '\n') return true;
        number += c;
      }
      return false;
    });
    close(fds[0]);
  }
  ASSERT_FALSE(number.empty()) << "Xvfb did not start:\n" << read_text(dir / "xvfb.log");
  const std::string display = ":" + number;

  // The Yost 3-Space emulator on a pseudo-terminal: one sensor, lying still.
  Child emu(
      {SH_CLI_EXE, "emulate", "yost", "--sensors", "1", "--motion", "static", "--duration", "60"},
      dir / "emulator.log");
  const std::string pty = emulated_port(dir / "emulator.log", 0);
  ASSERT_FALSE(pty.empty()) << read_text(dir / "emulator.log");

  // The demo in a window; a still simulated left hand so that the picture changes only when we
  // act (the demo always opens a source; the Yost sensor will be the right hand's palm).
  const std::string file = dir / "layout.json";
  Child demo({SH_DEMO_EXE, "--size", "1280x720", "--layout-out", file, "--out", dir / "out",
              "sim:?motion=static&hand=left&marker=0"},
             dir / "demo.log", {"DISPLAY=" + display});
  json layout;
  ASSERT_TRUE(wait_for(30,
                       [&] {
                         layout = read_json(file);
                         return (layout.is_object() && layout.contains("widgets")) ||
                                !demo.running();
                       }) &&
              demo.running())
      << "no layout file " << file << "\n"
      << read_text(dir / "demo.log");
  std::string win = xdo(display, "search --sync --limit 1 --name 'steadyhand'");
  win = win.substr(0, win.find('\n'));
  ASSERT_FALSE(win.empty()) << "no demo window on " << display;
  auto click = [&](const std::string& widget) {
    json l = read_json(file);
    const json* w =
        l.is_object() && l.contains("widgets") ? find_named(l["widgets"], widget) : nullptr;
    if (!w) return false;
    Rect r = rect_of(*w);
    xdo(display, "mousemove --window " + win + " " + std::to_string(r.x + r.w / 2) + " " +
                     std::to_string(r.y + r.h / 2) + " sleep 0.1 click 1 sleep 0.1");
    return true;
  };

  // Type the pty's path into the port field and connect.
  ASSERT_TRUE(click("port path")) << layout.dump();
  xdo(display, "key --window " + win + " ctrl+a BackSpace");
  xdo(display, "type --window " + win + " --delay 30 " + shell_quote(pty));
  ASSERT_TRUE(click("connect"));
  long samples = -1;
  bool connected = wait_for(15, [&] {
    const json l = read_json(file);
    const json* s = source_with(l, pty);
    if (!s || s->value("state", "") != "CONNECTED") return false;
    samples = s->value("samples", -1L);
    return samples > 0;
  });
  ASSERT_TRUE(connected) << "the typed port did not connect; layout: " << read_text(file) << "\n"
                         << read_text(dir / "demo.log");
  long later = samples;
  EXPECT_TRUE(wait_for(5,
                       [&] {
                         const json l = read_json(file);
                         const json* s = source_with(l, pty);
                         later = s ? s->value("samples", -1L) : -1;
                         return later > samples;
                       }))
      << "samples stay at " << samples;
  std::printf("yost source %s: CONNECTED, samples %ld then %ld\n", pty.c_str(), samples, later);

  // "single view".
  auto view_now = [&] {
    json l = read_json(file);
    return l.is_object() ? l.value("view", "") : std::string();
  };
  const std::string view0 = view_now();
  ASSERT_TRUE(click("single view"));
  std::string view1 = view0;
  EXPECT_TRUE(wait_for(5,
                       [&] {
                         view1 = view_now();
                         return !view1.empty() && view1 != view0;
                       }))
      << "the view stays '" << view0 << "'";
  std::printf("view: %s -> %s\n", view0.c_str(), view1.c_str());

  // Orbit: drag across the pane; the picture changes much more than it does by itself.
  auto shot = [&](const std::string& name) {
    // After two rewrites of FILE.png (every ~0.3 s) the frame shows what was done before.
    for (int k = 0; k < 2; ++k) {
      std::error_code ec;
      auto before = std::filesystem::last_write_time(file + ".png", ec);
      wait_for(5, [&] {
        std::error_code e2;
        auto now = std::filesystem::last_write_time(file + ".png", e2);
        return !e2 && now != before;
      });
    }
    std::string copy = dir / name;
    run_process("cp " + shell_quote(file + ".png") + " " + shell_quote(copy));
    return copy;
  };
  Image a(shot("a.png")), b(shot("b.png"));
  ASSERT_TRUE(a.ok() && b.ok()) << "no " << file << ".png";
  json l = read_json(file);
  ASSERT_TRUE(l.is_object() && !l.at("panes").empty());
  Rect pane = rect_of(l.at("panes").at(0));
  std::vector<Rect> skip;
  for (const json& w : l.at("windows")) skip.push_back(rect_of(w));
  for (const json& w : l.at("labels")) skip.push_back(rect_of(w));
  // A point of the pane under no window to start the drag from.
  int sx = pane.x + pane.w / 2, sy = pane.y + pane.h / 2;
  for (int k = 0; k < 40; ++k) {
    bool covered = false;
    for (const Rect& s : skip) covered = covered || s.contains(sx, sy);
    if (!covered) break;
    sx = pane.x + (k * 37) % pane.w;
    sy = pane.y + pane.h / 3 + (k * 53) % (pane.h / 2);
  }
  std::string drag = "mousemove --window " + win + " " + std::to_string(sx) + " " +
                     std::to_string(sy) + " sleep 0.1 mousedown 1";
  for (int i = 1; i <= 15; ++i)
    drag += " sleep 0.05 mousemove --window " + win + " " + std::to_string(sx + 20 * i) + " " +
            std::to_string(sy + 4 * i);
  drag += " sleep 0.1 mouseup 1";
  xdo(display, drag);
  Image c(shot("c.png"));
  ASSERT_TRUE(c.ok());
  double still = changed(a, b, pane, skip), dragged = changed(b, c, pane, skip);
  std::printf("pane pixels changed: %.2f %% by themselves, %.2f %% after the drag\n", 100 * still,
              100 * dragged);
  EXPECT_GT(dragged, 0.02) << "the drag orbits the camera";
  EXPECT_GT(dragged, 3 * still);
  demo.stop();
  emu.stop();
  xvfb.stop();
}

TEST(DemoLook, BothHandsAreDrawnWhenBothAreTracked) {
  // The same still glove, one hand and then both, through the same fixed camera: the second
  // run draws a second hand (and its truth) beside the first.
  auto silhouettes = [](const std::string& hands, Mask* hand, Mask* truth) {
    TempDir dir("look-hands-" + hands);
    KeepForLooking keep(dir.path(), "look-hands-" + hands);
    ProcessResult r = run_demo_headless(
        "--masks --view improved --camera 0,40,0.9,0,1,-0.45 --size 640x480 --until finished "
        "--frames 2000 --out " +
        shell_quote(dir.path()) + " 'sim:?hands=" + hands +
        "&motion=static&realtime=0&duration_s=2&seed=3'");
    ASSERT_EQ(r.exit_code, 0);
    json layout = read_json(dir / "demo.json");
    ASSERT_TRUE(layout.is_object()) << "no demo.json";
    ASSERT_EQ(layout.at("panes").size(), 1u);
    Rect pane = rect_of(layout.at("panes")[0]);
    Image h(dir / "demo_mask_IMPROVED_hand.png"), t(dir / "demo_mask_IMPROVED_truth.png");
    ASSERT_TRUE(h.ok() && t.ok());
    *hand = mask_in(h, pane);
    *truth = mask_in(t, pane);
    std::printf("hands=%s: hand %ld px over x %d..%d, truth %ld px\n", hands.c_str(), hand->area,
                hand->x0, hand->x1, truth->area);
  };
  Mask one, one_truth, both, both_truth;
  silhouettes("one", &one, &one_truth);
  silhouettes("both", &both, &both_truth);
  ASSERT_GT(one.area, 0);
  EXPECT_GT(static_cast<double>(both.area), 1.6 * static_cast<double>(one.area))
      << "a second hand is drawn";
  EXPECT_GT(static_cast<double>(both_truth.area), 1.6 * static_cast<double>(one_truth.area))
      << "and its truth";
  EXPECT_GT(both.x1 - both.x0, (one.x1 - one.x0) * 3 / 2) << "side by side";
}

TEST(DemoLook, AnUnpluggedSensorsSegmentsTurnGreyAndTheOthersKeepTheirColours) {
  // Two Yost emulators, still: the palm on one, the index proximal on the other. Once both
  // stream, the index's emulator is stopped (its pseudo-terminal goes away, as a sensor
  // unplugged); the demo runs until a segment of the hand is stale and draws that frame.
  TempDir dir("look-stale");
  KeepForLooking keep(dir.path(), "look-stale");
  Child palm_emu(
      {SH_CLI_EXE, "emulate", "yost", "--sensors", "1", "--motion", "static", "--duration", "120"},
      dir / "palm_emulator.log");
  Child index_emu(
      {SH_CLI_EXE, "emulate", "yost", "--sensors", "2", "--motion", "static", "--duration", "120"},
      dir / "index_emulator.log");
  const std::string palm_pty = emulated_port(dir / "palm_emulator.log", 0);
  const std::string index_pty = emulated_port(dir / "index_emulator.log", 1);
  ASSERT_FALSE(palm_pty.empty()) << read_text(dir / "palm_emulator.log");
  ASSERT_FALSE(index_pty.empty()) << read_text(dir / "index_emulator.log");

  const std::string file = dir / "layout.json", out = dir / "out";
  Child demo({"env",
              "-u",
              "DISPLAY",
              SH_DEMO_EXE,
              "--headless",
              "--no-panels",
              "--no-ghost",
              "--no-grid",
              "--view",
              "on",
              "--masks",
              "--size",
              "640x480",
              "--until",
              "stale",
              "--frames",
              "1000000",
              "--layout-out",
              file,
              "--out",
              out,
              "yost:" + palm_pty + "?segment=palm",
              "yost:" + index_pty + "?segment=index_proximal"},
             dir / "demo.log");
  auto streaming = [&](const json& l, const std::string& pty) {
    const json* s = source_with(l, pty);
    return s && s->value("state", "") == "CONNECTED" && s->value("samples", -1L) > 20;
  };
  ASSERT_TRUE(wait_for(30,
                       [&] {
                         const json l = read_json(file);
                         return (streaming(l, palm_pty) && streaming(l, index_pty)) ||
                                !demo.running();
                       }) &&
              demo.running())
      << "both sensors streaming, nothing stale yet; layout: " << read_text(file) << "\n"
      << read_text(dir / "demo.log");
  index_emu.stop();
  ASSERT_TRUE(wait_for(30, [&] { return !demo.running(); }))
      << "the demo saw no stale segment after the index sensor went away:\n"
      << read_text(dir / "demo.log");
  palm_emu.stop();

  // What the tracker said: the index's segments stale, not the palm.
  const std::string log = read_text(dir / "demo.log");
  const size_t at = log.find("stale segments ");
  ASSERT_NE(at, std::string::npos) << log;
  const std::string stale = log.substr(at, log.find('\n', at) - at) + " ";
  std::printf("%s\n", stale.c_str());
  EXPECT_NE(stale.find(" index_proximal "), std::string::npos) << stale;
  EXPECT_EQ(stale.find(" palm "), std::string::npos) << stale;

  // What the frame shows: inside the hand's silhouette, the stale segments grey (blue its
  // brightest channel, red and green alike: the renderer's 0.50, 0.50, 0.52) and the rest warm
  // (skin or pale skin: red the brightest, blue well under it). Colour over the brightest
  // channel, so that shading cancels out.
  Image shot(out + "/demo.png"), mask(out + "/demo_mask_IMPROVED_hand.png");
  ASSERT_TRUE(shot.ok() && mask.ok()) << read_text(dir / "demo.log");
  long grey = 0, warm = 0, total = 0;
  for (int y = 0; y < shot.h; ++y) {
    for (int x = 0; x < shot.w; ++x) {
      if (!deep_inside(mask, x, y)) continue;
      const unsigned char* c = shot.at(x, y);
      const double m = std::max({c[0], c[1], c[2]});
      if (m < 40) continue;  // too dark to tell a colour
      ++total;
      const double r = c[0] / m, g = c[1] / m, b = c[2] / m;
      if (b >= r && std::abs(r - g) < 0.03) ++grey;
      if (r >= g && r >= b && r - b > 0.08) ++warm;
    }
  }
  std::printf("hand pixels %ld: %ld grey, %ld warm\n", total, grey, warm);
  ASSERT_GT(total, 2000) << "the hand is drawn large";
  EXPECT_GT(grey, total / 40) << "the stale index finger is drawn grey";
  EXPECT_GT(warm, total / 2) << "the palm and the other fingers keep their colours";
  EXPECT_GT(grey + warm, total * 9 / 10) << "no third colour";
}
