// steadyhand Godot 4 extension: the SteadyhandTracker node and the entry symbol.
// SPDX-License-Identifier: MIT
//
// SteadyhandTracker (a Node) owns one sh_tracker. It is created lazily: constructing the node
// (which the editor does for throwaway instances) opens nothing and starts no thread. Sources
// are opened by start(), or when the node enters the tree in a running game with `autostart`.
// Poses come from the core already in Godot's convention (right-handed, Y up, metres); the
// only conversion here is packing the quaternion and position into a Transform3D
// (pack_transform). Events are polled once per frame (NOTIFICATION_PROCESS) and emitted as
// signals on the main thread; the library's log callback only enqueues.
//
// With `publish_xr_hand_trackers` on (Godot 4.3+, a running game), each frame also hands both
// hands to Godot's XR system as XRHandTracker objects registered with XRServer (godot_xr.cpp),
// so XRHandModifier3D and XRNode3D can be driven by steadyhand like by an OpenXR runtime.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "godot_glue.hpp"
#include "godot_xr.hpp"
#include "steadyhand_doc_xml.inc"  // kSteadyhandDocXml, generated from doc_classes/*.xml

using namespace shgd;

namespace {

constexpr const char* kClassName = "SteadyhandTracker";
constexpr const char* kParentName = "Node";

// Node notifications (values are ABI, stable since 4.0).
constexpr int32_t kNotificationEnterTree = 10;
constexpr int32_t kNotificationExitTree = 11;
constexpr int32_t kNotificationProcess = 17;

// Property hints / usage (ABI values).
constexpr uint32_t kHintNone = 0;
constexpr uint32_t kHintMultilineText = 18;
constexpr uint32_t kUsageDefault = 6;

// ---------------------------------------------------------------------------------------------
// Packing: the one place where a pose becomes a Godot value.
// ---------------------------------------------------------------------------------------------

/// Packs a steadyhand pose (already in Godot's right-handed Y-up convention) into the 12 floats
/// of a Transform3D: the basis as three rows (rows[i][j] = element (i, j) of the rotation matrix
/// M with v' = M v), then the origin. M is the standard rotation matrix of the unit Hamilton
/// quaternion (x, y, z, w), so basis * v equals q v q*. No axis remapping or normalisation
/// happens: the core hands out unit quaternions in the convention asked for. A pose with no
/// orientation yet (all zero) packs to the identity basis so nodes never get a degenerate one.
void pack_transform(const sh_pose& p, float out[12]) {
  float x = p.orientation.x, y = p.orientation.y, z = p.orientation.z, w = p.orientation.w;
  if (x == 0.0f && y == 0.0f && z == 0.0f && w == 0.0f) w = 1.0f;
  out[0] = 1 - 2 * (y * y + z * z);
  out[1] = 2 * (x * y - z * w);
  out[2] = 2 * (x * z + y * w);
  out[3] = 2 * (x * y + z * w);
  out[4] = 1 - 2 * (x * x + z * z);
  out[5] = 2 * (y * z - x * w);
  out[6] = 2 * (x * z - y * w);
  out[7] = 2 * (y * z + x * w);
  out[8] = 1 - 2 * (x * x + y * y);
  out[9] = p.position_m.x;
  out[10] = p.position_m.y;
  out[11] = p.position_m.z;
}

/// The same pose as an XRHandTracker joint transform. Godot's hand trackers (those its OpenXR
/// module publishes, which XRHandModifier3D reads) use the axes of Godot's humanoid skeleton:
/// +Y along the bone toward the fingertip, -Z out of the back of the hand (+X then follows),
/// where steadyhand, like OpenXR, has -Z along the bone and +Y out of the back of the hand.
/// So the basis is the pose's times a fixed rotation (180 degrees about (0, -1, 1)/sqrt 2):
/// new X = -X, new Y = -Z, new Z = -Y (columns); the origin is unchanged.
void pack_xr_joint_transform(const sh_pose& p, float out[12]) {
  float m[12];
  pack_transform(p, m);
  for (int i = 0; i < 3; ++i) {
    out[i * 3 + 0] = -m[i * 3 + 0];
    out[i * 3 + 1] = -m[i * 3 + 2];
    out[i * 3 + 2] = -m[i * 3 + 1];
  }
  out[9] = m[9];
  out[10] = m[10];
  out[11] = m[11];
}

/// steadyhand pose flags to XRHandTracker.HandJointFlags. VALID carries over; TRACKED only
/// while the input is fresh (a STALE pose holds its last value: still valid, no longer
/// tracked). steadyhand has no joint velocities, so the velocity flags are never set.
uint32_t xr_joint_flags(uint32_t f) {
  const bool fresh = (f & SH_POSE_STALE) == 0;
  uint32_t out = 0;
  if (f & SH_POSE_ORIENTATION_VALID) out |= kJointOrientationValid;
  if (f & SH_POSE_POSITION_VALID) out |= kJointPositionValid;
  if (fresh && (f & SH_POSE_ORIENTATION_TRACKED)) out |= kJointOrientationTracked;
  if (fresh && (f & SH_POSE_POSITION_TRACKED)) out |= kJointPositionTracked;
  return out;
}

/// One hand snapshot in XRHandTracker's terms. It has tracking data while a channel is bound
/// to the hand and the palm's orientation is valid and fresh; the "default" pose (the palm)
/// is of high confidence when the palm's orientation and position are both tracked.
void xr_frame(const sh_hand_pose& h, XrHandFrame& f) {
  for (int j = 0; j < kHandJointCount; ++j) {
    pack_xr_joint_transform(h.segments[j], f.joints[j]);
    f.flags[j] = xr_joint_flags(h.segments[j].flags);
  }
  const uint32_t palm = h.segments[SH_SEGMENT_PALM].flags;
  f.has_tracking_data =
      (h.flags & SH_HAND_ACTIVE) && (palm & SH_POSE_ORIENTATION_VALID) && !(palm & SH_POSE_STALE);
  const uint32_t both = kJointOrientationTracked | kJointPositionTracked;
  f.confidence = (f.flags[SH_SEGMENT_PALM] & both) == both ? kConfidenceHigh : kConfidenceLow;
}

// ---------------------------------------------------------------------------------------------
// The instance
// ---------------------------------------------------------------------------------------------

/// Log messages from the library (possibly from driver threads), printed on the main thread.
struct LogQueue {
  std::mutex mutex;
  std::deque<std::pair<sh_log_level, std::string>> items;
  size_t dropped = 0;
};

void SH_CALL log_to_queue(void* user, sh_log_level level, const char* message) {
  auto* q = static_cast<LogQueue*>(user);
  std::lock_guard<std::mutex> lock(q->mutex);
  if (q->items.size() >= 256) {
    ++q->dropped;
    return;
  }
  q->items.emplace_back(level, message ? message : "");
}

struct Tracker {
  GDExtensionObjectPtr object = nullptr;
  sh_tracker* tracker = nullptr;
  std::string sources_text;
  bool sources_dirty = true;
  bool autostart = true;
  bool started_by_tree = false;
  std::vector<sh_source_id> property_sources;  // opened from `sources`
  std::vector<sh_source_id> sources;           // every open source, in order
  std::unique_ptr<LogQueue> log = std::make_unique<LogQueue>();
  bool in_game_tree = false;  // inside the tree of a running game (not the editor)
  bool processing = false;    // set_process(true) was asked for while in the tree

  // XR hand trackers, indexed by sh_hand.
  struct XrHand {
    std::string name;                       // the property
    GDExtensionObjectPtr object = nullptr;  // our registered XRHandTracker (one reference)
    std::string registered_as;              // the name it was registered under
    std::string refused_name;               // a name found taken (reported once, not retried)
  };
  bool publish_xr = false;
  bool xr_unavailable_reported = false;
  bool compare_modes = false;  // SH_TRACKER_COMPARE_MODES at creation
  XrHand xr[2] = {{"/user/steadyhand/left", nullptr, "", ""},
                  {"/user/steadyhand/right", nullptr, "", ""}};

  // The cube task (docs/cube-task.md), the library's state machine: fed by poll_events (the
  // hand's pose, then every event), read by get_cube_task_state.
  sh_cube_task* cube_task = nullptr;
  sh_hand cube_hand = SH_HAND_RIGHT;

  ~Tracker() {
    sh_cube_task_destroy(cube_task);
    sh_tracker_destroy(tracker);  // stops and joins every thread
  }
};

void fail(const char* what, sh_result r) {
  std::string detail = sh_result_string(r);
  const char* msg = sh_get_last_error_message();
  if (msg && *msg) (detail += " - ") += msg;
  report_error(what, detail.c_str());
}

/// Creates the sh_tracker on first use (no device, no thread: that happens at start()).
sh_tracker* ensure(Tracker& t) {
  if (t.tracker) return t.tracker;
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  desc.convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;  // Godot's convention, applied by the core
  if (t.compare_modes) desc.flags |= SH_TRACKER_COMPARE_MODES;
  desc.log_level = SH_LOG_WARNING;
  desc.log_callback = log_to_queue;
  desc.log_user = t.log.get();
  sh_result r = sh_tracker_create(&desc, &t.tracker);
  if (SH_FAILED(r)) {
    fail("sh_tracker_create", r);
    t.tracker = nullptr;
  }
  return t.tracker;
}

void flush_log(Tracker& t) {
  std::deque<std::pair<sh_log_level, std::string>> items;
  size_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(t.log->mutex);
    items.swap(t.log->items);
    dropped = t.log->dropped;
    t.log->dropped = 0;
  }
  for (auto& [level, msg] : items) {
    if (level >= SH_LOG_ERROR)
      report_error("log", msg.c_str());
    else
      report_warning("log", msg.c_str());
  }
  if (dropped) report_warning("log", (std::to_string(dropped) + " messages dropped").c_str());
}

int64_t add_source(Tracker& t, const std::string& uri) {
  if (!ensure(t)) return -1;
  sh_source_id id = SH_INVALID_ID;
  sh_result r = sh_tracker_add_source(t.tracker, uri.c_str(), &id);
  if (SH_FAILED(r)) {
    fail(("sh_tracker_add_source(\"" + uri + "\")").c_str(), r);
    return -1;
  }
  t.sources.push_back(id);
  return id;
}

void remove_from(std::vector<sh_source_id>& v, sh_source_id id) {
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i] == id) {
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
}

/// Opens the URIs of the `sources` property (whitespace-separated; URIs percent-encode spaces)
/// in place of the ones it opened before.
bool apply_sources_property(Tracker& t) {
  if (!t.sources_dirty) return true;
  if (!ensure(t)) return false;
  for (sh_source_id id : t.property_sources) {
    sh_tracker_remove_source(t.tracker, id);
    remove_from(t.sources, id);
  }
  t.property_sources.clear();
  bool ok = true;
  size_t i = 0;
  const std::string& s = t.sources_text;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    if (j > i) {
      int64_t id = add_source(t, s.substr(i, j - i));
      if (id < 0)
        ok = false;
      else
        t.property_sources.push_back(static_cast<sh_source_id>(id));
    }
    i = j;
  }
  t.sources_dirty = false;
  return ok;
}

bool start(Tracker& t) {
  if (!ensure(t)) return false;
  if (!apply_sources_property(t)) return false;
  if (t.sources.empty()) {
    report_error("start", "no sources: set the `sources` property or call add_source() first");
    return false;
  }
  if (sh_tracker_is_running(t.tracker)) return true;
  sh_result r = sh_tracker_start(t.tracker);
  if (SH_FAILED(r)) {
    fail("sh_tracker_start", r);
    return false;
  }
  return true;
}

bool stop(Tracker& t) {
  if (!t.tracker || !sh_tracker_is_running(t.tracker)) return true;
  sh_result r = sh_tracker_stop(t.tracker);
  if (SH_FAILED(r)) {
    fail("sh_tracker_stop", r);
    return false;
  }
  return true;
}

bool editor_hint() {
  StringName engine_name("Engine");
  GDExtensionObjectPtr engine = gd.global_get_singleton(engine_name.cptr());
  Variant ret;
  if (!call_object(engine, "is_editor_hint", nullptr, 0, &ret)) return false;
  if (gd.variant_get_type(ret.cptr()) != GDEXTENSION_VARIANT_TYPE_BOOL) return false;
  GDExtensionBool b = 0;
  gd.to_bool(P(&b), ret.ptr());
  return b != 0;
}

void emit(Tracker& t, const char* signal, const std::vector<Value>& args) {
  Variant name;
  Variant::make_string_name(name, signal);
  std::vector<std::unique_ptr<Variant>> vals;
  std::vector<const Variant*> argv{&name};
  for (const Value& v : args) {
    vals.push_back(std::make_unique<Variant>());
    gd.variant_destroy(vals.back()->ptr());
    write_variant(vals.back()->ptr(), v);
    argv.push_back(vals.back().get());
  }
  call_object(t.object, "emit_signal", argv.data(), static_cast<int>(argv.size()), nullptr);
}

Value int_value(int64_t i) {
  Value v;
  v.kind = Value::INT;
  v.i = i;
  return v;
}
Value float_value(double f) {
  Value v;
  v.kind = Value::FLOAT;
  v.f = f;
  return v;
}
Value bool_value(bool b) {
  Value v;
  v.kind = Value::BOOL;
  v.b = b;
  return v;
}
Value string_value(const char* s) {
  Value v;
  v.kind = Value::STRING;
  v.s = s;
  return v;
}

/// Drains the event queue: flex and source events become signals; errors go to the log.
int64_t poll_events(Tracker& t) {
  if (!t.tracker) return 0;
  flush_log(t);
  int64_t n = 0;
  if (t.cube_task) {  // the pose first, then this frame's events (docs/cube-task.md)
    sh_hand_pose h;
    if (sh_tracker_get_hand_pose(t.tracker, t.cube_hand, &h) == SH_OK)
      sh_cube_task_update(t.cube_task, &h);
  }
  sh_event e;
  while (sh_tracker_poll_event(t.tracker, &e) == SH_OK) {
    ++n;
    if (t.cube_task) sh_cube_task_handle_event(t.cube_task, &e);
    switch (e.type) {
      case SH_EVENT_FLEX_BEGIN:
        emit(t, "flex_began", {int_value(e.hand), float_value(e.value)});
        break;
      case SH_EVENT_FLEX_END:
        emit(t, "flex_ended", {int_value(e.hand), float_value(e.value)});
        break;
      case SH_EVENT_SOURCE_CONNECTED: emit(t, "source_connected", {int_value(e.source)}); break;
      case SH_EVENT_SOURCE_DISCONNECTED:
        emit(t, "source_disconnected", {int_value(e.source)});
        break;
      case SH_EVENT_SOURCE_FINISHED: emit(t, "source_finished", {int_value(e.source)}); break;
      case SH_EVENT_SOURCE_ERROR: {
        sh_source_status st{};
        st.struct_size = sizeof st;
        std::string detail = sh_result_string(e.result);
        if (sh_tracker_get_source_status(t.tracker, e.source, &st) == SH_OK && st.last_error[0])
          (detail += " - ") += st.last_error;
        report_error(("source " + std::to_string(e.source)).c_str(), detail.c_str());
        break;
      }
      case SH_EVENT_CALIBRATION_DONE: emit(t, "calibration_done", {int_value(e.hand)}); break;
      default: break;
    }
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// XR hand trackers
// ---------------------------------------------------------------------------------------------

void withdraw_xr(Tracker& t) {
  for (auto& x : t.xr) {
    xr_unregister_hand_tracker(x.object);
    x.registered_as.clear();
    x.refused_name.clear();
  }
}

/// Once per frame: registers, updates or removes the two hand trackers as the properties and
/// the node's place say. Each hand is written from one sh_tracker_get_hand_pose snapshot.
void sync_xr(Tracker& t) {
  if (!t.publish_xr || !t.in_game_tree) {
    withdraw_xr(t);
    return;
  }
  std::string why;
  if (!xr_hand_trackers_available(why)) {
    if (!t.xr_unavailable_reported)
      report_error("publish_xr_hand_trackers",
                   ("XR hand trackers are unavailable: " + why + "; nothing is published").c_str());
    t.xr_unavailable_reported = true;
    return;
  }
  for (int hand = 0; hand < 2; ++hand) {
    Tracker::XrHand& x = t.xr[hand];
    if (x.object && x.registered_as != x.name) {  // renamed: leave the old name
      xr_unregister_hand_tracker(x.object);
      x.registered_as.clear();
    }
    if (!x.object) {
      if (x.name.empty() || x.name == x.refused_name) continue;
      const int64_t godot_hand = hand == SH_HAND_LEFT ? kTrackerHandLeft : kTrackerHandRight;
      XrRegister r = xr_register_hand_tracker(x.name, godot_hand, x.object);
      if (r == XrRegister::NAME_TAKEN) {
        report_error("publish_xr_hand_trackers",
                     ("XRServer already has a tracker named \"" + x.name +
                      "\"; it is left alone and the " + (hand == SH_HAND_LEFT ? "left" : "right") +
                      " hand is not published (choose another name)")
                         .c_str());
        x.refused_name = x.name;
        continue;
      }
      if (r != XrRegister::OK) continue;
      x.registered_as = x.name;
      x.refused_name.clear();
    }
    sh_hand_pose h;
    std::memset(&h, 0, sizeof h);
    if (t.tracker && SH_FAILED(sh_tracker_get_hand_pose(t.tracker, static_cast<sh_hand>(hand), &h)))
      std::memset(&h, 0, sizeof h);
    XrHandFrame f;
    xr_frame(h, f);
    xr_update_hand_tracker(x.object, f);
  }
}

void enable_processing(Tracker& t) {
  if (t.processing) return;
  Variant on;
  Variant::make_bool(on, true);
  const Variant* args[] = {&on};
  call_object(t.object, "set_process", args, 1, nullptr);
  t.processing = true;
}

// ---------------------------------------------------------------------------------------------
// Methods: a table of plain C++ functions, exposed through one generic call and ptrcall path.
// ---------------------------------------------------------------------------------------------

enum class ArgType { INT, BOOL, STRING };
enum class RetType { NONE, BOOL, INT, FLOAT, STRING, TRANSFORM3D, DICTIONARY, ARRAY };

struct Args {
  int64_t i[3] = {};
  bool b[3] = {};
  std::string s[3];
};

using Impl = void (*)(Tracker&, const Args&, Value&, Dictionary*, Array*);

struct MethodDef {
  const char* name;
  RetType ret;
  std::vector<std::pair<const char*, ArgType>> args;
  bool is_const;
  Impl impl;
};

bool check_hand(int64_t hand, const char* what) {
  if (hand == SH_HAND_LEFT || hand == SH_HAND_RIGHT) return true;
  report_error(
      what, ("hand " + std::to_string(hand) + " is not HAND_LEFT (0) or HAND_RIGHT (1)").c_str());
  return false;
}

/// Reads one segment pose; on a bad argument the C API's own message is reported.
bool read_pose(Tracker& t, int64_t hand, int64_t segment, sh_pose& pose, const char* what) {
  std::memset(&pose, 0, sizeof pose);
  if (!ensure(t)) return false;
  if (hand < INT32_MIN || hand > INT32_MAX || segment < INT32_MIN || segment > INT32_MAX) {
    report_error(what, "hand or segment out of range");
    return false;
  }
  sh_result r = sh_tracker_get_segment_pose(t.tracker, static_cast<sh_hand>(hand),
                                            static_cast<sh_segment>(segment), &pose);
  if (SH_FAILED(r)) {
    fail(what, r);
    std::memset(&pose, 0, sizeof pose);
    return false;
  }
  return true;
}

/// A hand as get_hand_pose gives it: segment index -> Transform3D.
void hand_dictionary(const sh_hand_pose& h, Dictionary& d) {
  for (int64_t s = 0; s < SH_SEGMENT_COUNT; ++s) {
    Value v;
    v.kind = Value::TRANSFORM3D;
    pack_transform(h.segments[s], v.xform);
    d.set(s, v);
  }
}

void serial_port_dictionary(const sh_serial_port_info& p, Dictionary& d) {
  d.set("path", string_value(p.path));
  d.set("description", string_value(p.description));
  d.set("serial_number", string_value(p.serial_number));
  d.set("usb_vid", int_value(p.usb_vid));
  d.set("usb_pid", int_value(p.usb_pid));
  d.set("is_usb", bool_value(p.flags & SH_SERIAL_PORT_USB));
  d.set("is_yost", bool_value(p.flags & SH_SERIAL_PORT_YOST));
  d.set("is_yost_v3", bool_value(p.flags & SH_SERIAL_PORT_YOST_V3));
}

/// The machine's serial ports now (the two-call idiom; a port appearing in between is retried).
std::vector<sh_serial_port_info> serial_port_list() {
  std::vector<sh_serial_port_info> list;
  uint32_t n = 0;
  sh_result r = sh_enumerate_serial_ports(0, &n, nullptr);
  while (r == SH_ERROR_SIZE_INSUFFICIENT) {
    list.assign(n, sh_serial_port_info{});
    for (auto& p : list) p.struct_size = sizeof p;
    const uint32_t capacity = n;
    r = sh_enumerate_serial_ports(capacity, &n, list.data());
    if (r == SH_OK) list.resize(n < capacity ? n : capacity);
  }
  if (SH_FAILED(r)) {
    fail("sh_enumerate_serial_ports", r);
    list.clear();
  }
  return list;
}

void status_dictionary(const sh_source_status& s, Dictionary& d) {
  d.set("id", int_value(s.id));
  d.set("uri", string_value(s.uri));
  d.set("state", int_value(s.state));
  const char* state_name = sh_source_state_name(s.state);
  d.set("state_name", string_value(state_name ? state_name : "unknown"));
  d.set("connected", bool_value(s.state == SH_SOURCE_CONNECTED));
  d.set("channel_count", int_value(s.channel_count));
  d.set("sample_rate_hz", float_value(s.sample_rate_hz));
  d.set("packets", int_value(static_cast<int64_t>(s.packets)));
  d.set("errors", int_value(static_cast<int64_t>(s.errors)));
  d.set("checksum_errors", int_value(static_cast<int64_t>(s.checksum_errors)));
  d.set("resyncs", int_value(static_cast<int64_t>(s.resyncs)));
  d.set("dropped_bytes", int_value(static_cast<int64_t>(s.dropped_bytes)));
  d.set("dropped_frames", int_value(static_cast<int64_t>(s.dropped_frames)));
  d.set("malformed_packets", int_value(static_cast<int64_t>(s.malformed_packets)));
  d.set("reconnects", int_value(static_cast<int64_t>(s.reconnects)));
  d.set("last_sample_ns", int_value(s.last_sample_ns));
  d.set("device", string_value(s.device));
  d.set("firmware", string_value(s.firmware));
  d.set("last_error", string_value(s.last_error));
}

void latency_entries(const char* stage, const sh_latency_stats& l, Dictionary& d) {
  const std::string s(stage);
  d.set((s + "_count").c_str(), int_value(static_cast<int64_t>(l.count)));
  d.set((s + "_last_ns").c_str(), int_value(l.last_ns));
  d.set((s + "_p50_ns").c_str(), int_value(l.p50_ns));
  d.set((s + "_p99_ns").c_str(), int_value(l.p99_ns));
  d.set((s + "_max_ns").c_str(), int_value(l.max_ns));
}

void output_status_dictionary(const sh_output_status& s, Dictionary& d) {
  d.set("id", int_value(s.id));
  d.set("uri", string_value(s.uri));
  d.set("rate_hz", float_value(s.rate_hz));
  d.set("ticks", int_value(static_cast<int64_t>(s.ticks)));
  d.set("missed_ticks", int_value(static_cast<int64_t>(s.missed_ticks)));
  d.set("messages", int_value(static_cast<int64_t>(s.messages)));
  d.set("datagrams", int_value(static_cast<int64_t>(s.datagrams)));
  d.set("bytes", int_value(static_cast<int64_t>(s.bytes)));
  d.set("send_errors", int_value(static_cast<int64_t>(s.send_errors)));
  d.set("started_ns", int_value(s.started_ns));
  d.set("last_send_ns", int_value(s.last_send_ns));
  d.set("last_result", int_value(s.last_result));
  d.set("last_error", string_value(s.last_error));
}

Value cube_transform(const sh_vec3& centre) {
  Value v;
  v.kind = Value::TRANSFORM3D;  // identity basis: only the centre
  v.xform[9] = centre.x;
  v.xform[10] = centre.y;
  v.xform[11] = centre.z;
  return v;
}

void cube_state_dictionary(const sh_cube_task_state& s, Dictionary& d) {
  d.set("phase", int_value(s.phase));
  d.set("red_cube", int_value(s.red_cube));
  const char* name = sh_cube_name(s.red_cube);
  d.set("cube_name", string_value(name ? name : ""));
  d.set("trial", int_value(s.trial));
  d.set("trials", int_value(s.trials));
  d.set("trials_done", int_value(s.trials_done));
  d.set("acquisitions", int_value(s.acquisitions));
  d.set("flex_events", int_value(s.flex_events));
  d.set("touching", bool_value(s.flags & SH_CUBE_TOUCHING));
  d.set("flexed", bool_value(s.flags & SH_CUBE_FLEXED));
  d.set("cube_role", int_value(s.cube_role));
  d.set("cube_visible", bool_value(s.cube_role != SH_CUBE_ROLE_NONE));
  d.set("cube_transform", cube_transform(s.cube_centre_m));
  d.set("cube_edge_m", float_value(s.cube_edge_m));
  d.set("origin_transform", cube_transform(s.origin_m));
  d.set("last_time_s", float_value(s.last_time_s));
  d.set("last_acquired_ns", int_value(s.last_acquired_ns));
  d.set("prompt", string_value(s.prompt));
}

void cube_summary_dictionary(const sh_cube_summary& s, Dictionary& d) {
  d.set("trials", int_value(s.trials));
  for (int c = 0; c <= SH_CUBE_RED_COUNT; ++c) {
    const sh_cube_stat& st = c < SH_CUBE_RED_COUNT ? s.cube[c] : s.total;
    const std::string col = c < SH_CUBE_RED_COUNT ? sh_cube_name(c) : "total";
    d.set((col + "_n").c_str(), int_value(st.n));
    d.set((col + "_mean_s").c_str(), float_value(st.mean_s));
    d.set((col + "_sd_s").c_str(), float_value(st.sd_s));
    d.set((col + "_min_s").c_str(), float_value(st.min_s));
    d.set((col + "_max_s").c_str(), float_value(st.max_s));
  }
}

bool cube_task_of(const Tracker& t, const char* what) {
  if (t.cube_task) return true;
  report_error(what, "no cube task: call start_cube_task() first");
  return false;
}

void statistics_dictionary(const sh_channel_info& c, const sh_channel_statistics& s,
                           Dictionary& d) {
  d.set("id", int_value(c.id));
  d.set("name", string_value(c.name));
  d.set("hand", int_value(c.hand));
  d.set("segment", int_value(c.segment));
  d.set("samples", int_value(static_cast<int64_t>(s.samples)));
  d.set("sequence_gaps", int_value(static_cast<int64_t>(s.sequence_gaps)));
  d.set("last_sample_ns", int_value(s.last_sample_ns));
  d.set("last_published_ns", int_value(s.last_published_ns));
  latency_entries("transport_wait", s.transport_wait, d);
  latency_entries("decode", s.decode, d);
  latency_entries("filter", s.filter, d);
  latency_entries("solve", s.solve, d);
  latency_entries("publish", s.publish, d);
  latency_entries("total", s.total, d);
}

/// The tracker's channels now (SH_MAX_CHANNELS at most).
std::vector<sh_channel_info> channel_list(const Tracker& t) {
  std::vector<sh_channel_info> list(SH_MAX_CHANNELS);
  for (auto& c : list) c.struct_size = sizeof c;
  uint32_t n = 0;
  sh_result r = sh_tracker_enumerate_channels(t.tracker, SH_MAX_CHANNELS, &n, list.data());
  if (SH_FAILED(r)) {
    fail("sh_tracker_enumerate_channels", r);
    n = 0;
  }
  list.resize(n);
  return list;
}

const std::vector<MethodDef>& methods() {
  static const std::vector<MethodDef> table = {
      {"set_sources",
       RetType::NONE,
       {{"uris", ArgType::STRING}},
       false,
       [](Tracker& t, const Args& a, Value&, Dictionary*, Array*) {
         t.sources_text = a.s[0];
         t.sources_dirty = true;
       }},
      {"get_sources",
       RetType::STRING,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = string_value(t.sources_text.c_str());
       }},
      {"set_autostart",
       RetType::NONE,
       {{"enabled", ArgType::BOOL}},
       false,
       [](Tracker& t, const Args& a, Value&, Dictionary*, Array*) { t.autostart = a.b[0]; }},
      {"get_autostart",
       RetType::BOOL,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) { r = bool_value(t.autostart); }},
      {"set_publish_xr_hand_trackers",
       RetType::NONE,
       {{"enabled", ArgType::BOOL}},
       false,
       [](Tracker& t, const Args& a, Value&, Dictionary*, Array*) {
         t.publish_xr = a.b[0];
         if (t.publish_xr && t.in_game_tree) enable_processing(t);
       }},
      {"get_publish_xr_hand_trackers",
       RetType::BOOL,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = bool_value(t.publish_xr);
       }},
      {"set_xr_left_hand_tracker_name",
       RetType::NONE,
       {{"name", ArgType::STRING}},
       false,
       [](Tracker& t, const Args& a, Value&, Dictionary*, Array*) {
         t.xr[SH_HAND_LEFT].name = a.s[0];
       }},
      {"get_xr_left_hand_tracker_name",
       RetType::STRING,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = string_value(t.xr[SH_HAND_LEFT].name.c_str());
       }},
      {"set_xr_right_hand_tracker_name",
       RetType::NONE,
       {{"name", ArgType::STRING}},
       false,
       [](Tracker& t, const Args& a, Value&, Dictionary*, Array*) {
         t.xr[SH_HAND_RIGHT].name = a.s[0];
       }},
      {"get_xr_right_hand_tracker_name",
       RetType::STRING,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = string_value(t.xr[SH_HAND_RIGHT].name.c_str());
       }},
      {"add_source",
       RetType::INT,
       {{"uri", ArgType::STRING}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = int_value(add_source(t, a.s[0]));
       }},
      {"remove_source",
       RetType::BOOL,
       {{"source_id", ArgType::INT}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = bool_value(false);
         if (!ensure(t)) return;
         sh_result res = sh_tracker_remove_source(t.tracker, static_cast<sh_source_id>(a.i[0]));
         if (SH_FAILED(res)) return fail("sh_tracker_remove_source", res);
         remove_from(t.sources, static_cast<sh_source_id>(a.i[0]));
         remove_from(t.property_sources, static_cast<sh_source_id>(a.i[0]));
         r = bool_value(true);
       }},
      {"start",
       RetType::BOOL,
       {},
       false,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) { r = bool_value(start(t)); }},
      {"stop",
       RetType::BOOL,
       {},
       false,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) { r = bool_value(stop(t)); }},
      {"is_running",
       RetType::BOOL,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = bool_value(t.tracker && sh_tracker_is_running(t.tracker));
       }},
      {"calibrate",
       RetType::BOOL,
       {{"hand", ArgType::INT}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = bool_value(false);
         if (!check_hand(a.i[0], "calibrate") || !ensure(t)) return;
         sh_result res = sh_tracker_calibrate_flat_hand(t.tracker, static_cast<sh_hand>(a.i[0]), 1);
         if (SH_FAILED(res)) return fail("sh_tracker_calibrate_flat_hand", res);
         r = bool_value(true);
       }},
      {"reset_calibration",
       RetType::BOOL,
       {{"hand", ArgType::INT}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = bool_value(false);
         if (!check_hand(a.i[0], "reset_calibration") || !ensure(t)) return;
         sh_result res = sh_tracker_reset_calibration(t.tracker, static_cast<sh_hand>(a.i[0]));
         if (SH_FAILED(res)) return fail("sh_tracker_reset_calibration", res);
         r = bool_value(true);
       }},
      {"get_segment_pose",
       RetType::TRANSFORM3D,
       {{"hand", ArgType::INT}, {"segment", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         sh_pose p;
         read_pose(t, a.i[0], a.i[1], p, "sh_tracker_get_segment_pose");
         r.kind = Value::TRANSFORM3D;
         pack_transform(p, r.xform);
       }},
      {"get_segment_flags",
       RetType::INT,
       {{"hand", ArgType::INT}, {"segment", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         sh_pose p;
         read_pose(t, a.i[0], a.i[1], p, "sh_tracker_get_segment_pose");
         r = int_value(p.flags);
       }},
      {"get_hand_pose",
       RetType::DICTIONARY,
       {{"hand", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         sh_hand_pose h;
         std::memset(&h, 0, sizeof h);
         if (ensure(t) && check_hand(a.i[0], "get_hand_pose")) {
           sh_result res = sh_tracker_get_hand_pose(t.tracker, static_cast<sh_hand>(a.i[0]), &h);
           if (SH_FAILED(res)) {
             fail("sh_tracker_get_hand_pose", res);
             std::memset(&h, 0, sizeof h);
           }
         }
         hand_dictionary(h, *d);
       }},
      {"get_hand_pose_in_mode",
       RetType::DICTIONARY,
       {{"hand", ArgType::INT}, {"mode", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         sh_hand_pose h;
         std::memset(&h, 0, sizeof h);
         if (ensure(t) && check_hand(a.i[0], "get_hand_pose_in_mode")) {
           // The mode goes to the library as given: it refuses an unknown one with a message.
           const auto mode = static_cast<sh_filter_mode>(
               a.i[1] < INT32_MIN || a.i[1] > INT32_MAX ? -1 : static_cast<int32_t>(a.i[1]));
           sh_result res =
               sh_tracker_get_hand_pose_in_mode(t.tracker, static_cast<sh_hand>(a.i[0]), mode, &h);
           if (SH_FAILED(res)) {
             fail("sh_tracker_get_hand_pose_in_mode", res);
             std::memset(&h, 0, sizeof h);
           }
         }
         hand_dictionary(h, *d);
       }},
      {"get_hand_truth",
       RetType::DICTIONARY,
       {{"hand", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         // Empty when there is no truth: no truth known (a live source) is the ordinary
         // answer, not an error; a bad hand prints one.
         if (!ensure(t) || !check_hand(a.i[0], "get_hand_truth")) return;
         sh_hand_pose h;
         sh_result res = sh_tracker_get_hand_truth(t.tracker, static_cast<sh_hand>(a.i[0]), &h);
         if (res == SH_ERROR_NOT_READY) return;
         if (SH_FAILED(res)) return fail("sh_tracker_get_hand_truth", res);
         hand_dictionary(h, *d);
       }},
      {"enumerate_serial_ports",
       RetType::ARRAY,
       {},
       true,
       [](Tracker&, const Args&, Value&, Dictionary*, Array* out) {
         for (const sh_serial_port_info& p : serial_port_list()) {
           Dictionary d;
           serial_port_dictionary(p, d);
           out->append(d);
         }
       }},
      {"set_compare_modes",
       RetType::NONE,
       {{"enabled", ArgType::BOOL}},
       false,
       [](Tracker& t, const Args& a, Value&, Dictionary*, Array*) {
         if (t.tracker && a.b[0] != t.compare_modes) {
           report_error("compare_modes",
                        "takes effect when the tracker is created: set it before the first "
                        "add_source(), start() or read; unchanged");
           return;
         }
         t.compare_modes = a.b[0];
       }},
      {"get_compare_modes",
       RetType::BOOL,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = bool_value(t.compare_modes);
       }},
      {"get_hand_state",
       RetType::DICTIONARY,
       {{"hand", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         sh_hand_pose h;
         std::memset(&h, 0, sizeof h);
         if (ensure(t) && check_hand(a.i[0], "get_hand_state")) {
           sh_result res = sh_tracker_get_hand_pose(t.tracker, static_cast<sh_hand>(a.i[0]), &h);
           if (SH_FAILED(res)) {
             fail("sh_tracker_get_hand_pose", res);
             std::memset(&h, 0, sizeof h);
           }
         }
         d->set("active", bool_value(h.flags & SH_HAND_ACTIVE));
         d->set("index_flexed", bool_value(h.flags & SH_HAND_INDEX_FLEXED));
         d->set("index_flexion_rad", float_value(h.index_flexion_rad));
         d->set("timestamp_ns", int_value(h.timestamp_ns));
       }},
      {"get_source_count",
       RetType::INT,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = int_value(static_cast<int64_t>(t.sources.size()));
       }},
      {"get_source_id",
       RetType::INT,
       {{"index", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = int_value(-1);
         if (a.i[0] < 0 || static_cast<uint64_t>(a.i[0]) >= t.sources.size()) {
           report_error("get_source_id", ("index " + std::to_string(a.i[0]) + " out of range, " +
                                          std::to_string(t.sources.size()) + " sources")
                                             .c_str());
           return;
         }
         r = int_value(t.sources[static_cast<size_t>(a.i[0])]);
       }},
      {"get_source_status",
       RetType::DICTIONARY,
       {{"source_id", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         if (!ensure(t)) return;
         sh_source_status s{};
         s.struct_size = sizeof s;
         sh_result res =
             sh_tracker_get_source_status(t.tracker, static_cast<sh_source_id>(a.i[0]), &s);
         if (SH_FAILED(res)) return fail("sh_tracker_get_source_status", res);
         status_dictionary(s, *d);
       }},
      {"get_channel_count",
       RetType::INT,
       {},
       true,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = int_value(ensure(t) ? static_cast<int64_t>(channel_list(t).size()) : 0);
       }},
      {"get_channel_statistics",
       RetType::DICTIONARY,
       {{"index", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         if (!ensure(t)) return;
         const std::vector<sh_channel_info> list = channel_list(t);
         if (a.i[0] < 0 || static_cast<uint64_t>(a.i[0]) >= list.size()) {
           report_error("get_channel_statistics",
                        ("index " + std::to_string(a.i[0]) + " out of range, " +
                         std::to_string(list.size()) + " channels")
                            .c_str());
           return;
         }
         const sh_channel_info& c = list[static_cast<size_t>(a.i[0])];
         sh_channel_statistics s{};
         s.struct_size = sizeof s;
         sh_result res = sh_tracker_get_channel_statistics(t.tracker, c.id, &s);
         if (SH_FAILED(res)) return fail("sh_tracker_get_channel_statistics", res);
         statistics_dictionary(c, s, *d);
       }},
      {"add_output",
       RetType::INT,
       {{"uri", ArgType::STRING}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = int_value(-1);
         if (!ensure(t)) return;
         sh_output_id id = SH_INVALID_ID;
         sh_result res = sh_tracker_add_output(t.tracker, a.s[0].c_str(), &id);
         if (SH_FAILED(res))
           return fail(("sh_tracker_add_output(\"" + a.s[0] + "\")").c_str(), res);
         r = int_value(id);
       }},
      {"remove_output",
       RetType::BOOL,
       {{"output_id", ArgType::INT}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = bool_value(false);
         if (!ensure(t)) return;
         sh_result res = sh_tracker_remove_output(t.tracker, static_cast<sh_output_id>(a.i[0]));
         if (SH_FAILED(res)) return fail("sh_tracker_remove_output", res);
         r = bool_value(true);
       }},
      {"get_output_status",
       RetType::DICTIONARY,
       {{"output_id", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         if (!ensure(t)) return;
         sh_output_status s{};
         s.struct_size = sizeof s;
         sh_result res =
             sh_tracker_get_output_status(t.tracker, static_cast<sh_output_id>(a.i[0]), &s);
         if (SH_FAILED(res)) return fail("sh_tracker_get_output_status", res);
         output_status_dictionary(s, *d);
       }},
      {"start_cube_task",
       RetType::BOOL,
       {{"hand", ArgType::INT}, {"trials", ArgType::INT}, {"subject_id", ArgType::STRING}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = bool_value(false);
         if (!check_hand(a.i[0], "start_cube_task")) return;
         sh_cube_task_desc d;
         sh_cube_task_desc_init(&d);
         d.hand = static_cast<sh_hand>(a.i[0]);
         d.trials = a.i[1] < 0 || a.i[1] > SH_CUBE_MAX_TRIALS ? 0u : static_cast<uint32_t>(a.i[1]);
         d.convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;  // the node's (Godot's) convention
         std::snprintf(d.subject_id, sizeof d.subject_id, "%s", a.s[2].c_str());
         sh_cube_task* task = nullptr;
         sh_result res = sh_cube_task_create(&d, &task);
         if (SH_FAILED(res)) return fail("sh_cube_task_create", res);
         sh_cube_task_destroy(t.cube_task);  // a new task replaces the last
         t.cube_task = task;
         t.cube_hand = d.hand;
         r = bool_value(true);
       }},
      {"stop_cube_task",
       RetType::NONE,
       {},
       false,
       [](Tracker& t, const Args&, Value&, Dictionary*, Array*) {
         sh_cube_task_destroy(t.cube_task);
         t.cube_task = nullptr;
       }},
      {"get_cube_task_state",
       RetType::DICTIONARY,
       {},
       true,
       [](Tracker& t, const Args&, Value&, Dictionary* d, Array*) {
         if (!cube_task_of(t, "get_cube_task_state")) return;
         sh_cube_task_state s{};
         s.struct_size = sizeof s;
         sh_result res = sh_cube_task_get_state(t.cube_task, &s);
         if (SH_FAILED(res)) return fail("sh_cube_task_get_state", res);
         cube_state_dictionary(s, *d);
       }},
      {"get_cube_task_trial",
       RetType::DICTIONARY,
       {{"index", ArgType::INT}},
       true,
       [](Tracker& t, const Args& a, Value&, Dictionary* d, Array*) {
         if (!cube_task_of(t, "get_cube_task_trial")) return;
         sh_cube_trial tr{};
         tr.struct_size = sizeof tr;
         const uint32_t index =
             a.i[0] < 0 || a.i[0] > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(a.i[0]);
         sh_result res = sh_cube_task_get_trial(t.cube_task, index, &tr);
         if (SH_FAILED(res)) return fail("sh_cube_task_get_trial", res);
         d->set("trial", int_value(tr.trial));
         for (int c = 0; c < SH_CUBE_RED_COUNT; ++c)
           d->set((std::string(sh_cube_name(c)) + "_s").c_str(), float_value(tr.time_s[c]));
         d->set("total_s", float_value(tr.total_s));
         d->set("started_ns", int_value(tr.started_ns));
         d->set("finished_ns", int_value(tr.finished_ns));
       }},
      {"get_cube_task_summary",
       RetType::DICTIONARY,
       {},
       true,
       [](Tracker& t, const Args&, Value&, Dictionary* d, Array*) {
         if (!cube_task_of(t, "get_cube_task_summary")) return;
         sh_cube_summary s{};
         s.struct_size = sizeof s;
         sh_result res = sh_cube_task_get_summary(t.cube_task, &s);
         if (SH_FAILED(res)) return fail("sh_cube_task_get_summary", res);
         cube_summary_dictionary(s, *d);
       }},
      {"write_cube_task_csv",
       RetType::BOOL,
       {{"results_path", ArgType::STRING}, {"table1_path", ArgType::STRING}},
       false,
       [](Tracker& t, const Args& a, Value& r, Dictionary*, Array*) {
         r = bool_value(false);
         if (!cube_task_of(t, "write_cube_task_csv")) return;
         sh_result res =
             sh_cube_task_write_csv(t.cube_task, a.s[0].empty() ? nullptr : a.s[0].c_str(),
                                    a.s[1].empty() ? nullptr : a.s[1].c_str());
         if (SH_FAILED(res)) return fail("sh_cube_task_write_csv", res);
         r = bool_value(true);
       }},
      {"poll_events",
       RetType::INT,
       {},
       false,
       [](Tracker& t, const Args&, Value& r, Dictionary*, Array*) {
         r = int_value(poll_events(t));
       }},
      {"get_version",
       RetType::STRING,
       {},
       true,
       [](Tracker&, const Args&, Value& r, Dictionary*, Array*) {
         r = string_value(sh_get_version_string());
       }},
  };
  return table;
}

GDExtensionVariantType variant_type(ArgType a) {
  switch (a) {
    case ArgType::INT: return GDEXTENSION_VARIANT_TYPE_INT;
    case ArgType::BOOL: return GDEXTENSION_VARIANT_TYPE_BOOL;
    case ArgType::STRING: return GDEXTENSION_VARIANT_TYPE_STRING;
  }
  return GDEXTENSION_VARIANT_TYPE_NIL;
}

GDExtensionVariantType variant_type(RetType r) {
  switch (r) {
    case RetType::NONE: return GDEXTENSION_VARIANT_TYPE_NIL;
    case RetType::BOOL: return GDEXTENSION_VARIANT_TYPE_BOOL;
    case RetType::INT: return GDEXTENSION_VARIANT_TYPE_INT;
    case RetType::FLOAT: return GDEXTENSION_VARIANT_TYPE_FLOAT;
    case RetType::STRING: return GDEXTENSION_VARIANT_TYPE_STRING;
    case RetType::TRANSFORM3D: return GDEXTENSION_VARIANT_TYPE_TRANSFORM3D;
    case RetType::DICTIONARY: return GDEXTENSION_VARIANT_TYPE_DICTIONARY;
    case RetType::ARRAY: return GDEXTENSION_VARIANT_TYPE_ARRAY;
  }
  return GDEXTENSION_VARIANT_TYPE_NIL;
}

void method_ptrcall(void* userdata, GDExtensionClassInstancePtr instance,
                    const GDExtensionConstTypePtr* p_args, GDExtensionTypePtr r_ret) {
  const MethodDef& m = *static_cast<const MethodDef*>(userdata);
  if (!instance) return;
  Tracker& t = *reinterpret_cast<Tracker*>(instance);
  Args a;
  for (size_t i = 0; i < m.args.size(); ++i) {
    switch (m.args[i].second) {
      case ArgType::INT: a.i[i] = *static_cast<const int64_t*>(P(p_args[i])); break;
      case ArgType::BOOL: a.b[i] = *static_cast<const GDExtensionBool*>(P(p_args[i])) != 0; break;
      case ArgType::STRING: a.s[i] = to_utf8(P(p_args[i])); break;
    }
  }
  Value r;
  if (m.ret == RetType::DICTIONARY) {
    Dictionary d;
    m.impl(t, a, r, &d, nullptr);
    if (r_ret) d.assign_to(r_ret);
    return;
  }
  if (m.ret == RetType::ARRAY) {
    Array arr;
    m.impl(t, a, r, nullptr, &arr);
    if (r_ret) arr.assign_to(r_ret);
    return;
  }
  m.impl(t, a, r, nullptr, nullptr);
  if (!r_ret) return;
  switch (m.ret) {
    case RetType::NONE:
    case RetType::DICTIONARY:
    case RetType::ARRAY: break;
    case RetType::BOOL: *static_cast<GDExtensionBool*>(P(r_ret)) = r.b ? 1 : 0; break;
    case RetType::INT: *static_cast<int64_t*>(P(r_ret)) = r.i; break;
    case RetType::FLOAT: *static_cast<double*>(P(r_ret)) = r.f; break;
    case RetType::STRING: assign_string(P(r_ret), r.s); break;
    case RetType::TRANSFORM3D: std::memcpy(r_ret, r.xform, sizeof r.xform); break;
  }
}

void method_call(void* userdata, GDExtensionClassInstancePtr instance,
                 const GDExtensionConstVariantPtr* p_args, GDExtensionInt argc,
                 GDExtensionVariantPtr r_return, GDExtensionCallError* r_error) {
  const MethodDef& m = *static_cast<const MethodDef*>(userdata);
  if (!instance) {
    r_error->error = GDEXTENSION_CALL_ERROR_INSTANCE_IS_NULL;
    return;
  }
  const auto n = static_cast<GDExtensionInt>(m.args.size());
  if (argc < n || argc > n) {
    r_error->error = argc < n ? GDEXTENSION_CALL_ERROR_TOO_FEW_ARGUMENTS
                              : GDEXTENSION_CALL_ERROR_TOO_MANY_ARGUMENTS;
    r_error->expected = static_cast<int32_t>(n);
    return;
  }
  Args a;
  for (size_t i = 0; i < m.args.size(); ++i) {
    auto v = const_cast<GDExtensionVariantPtr>(p_args[i]);  // the converters take non-const
    GDExtensionVariantType type = gd.variant_get_type(v);
    GDExtensionVariantType want = variant_type(m.args[i].second);
    bool ok = type == want || (want == GDEXTENSION_VARIANT_TYPE_STRING &&
                               type == GDEXTENSION_VARIANT_TYPE_STRING_NAME);
    if (!ok) {
      r_error->error = GDEXTENSION_CALL_ERROR_INVALID_ARGUMENT;
      r_error->argument = static_cast<int32_t>(i);
      r_error->expected = want;
      return;
    }
    switch (m.args[i].second) {
      case ArgType::INT: gd.to_int(P(&a.i[i]), v); break;
      case ArgType::BOOL: {
        GDExtensionBool b = 0;
        gd.to_bool(P(&b), v);
        a.b[i] = b != 0;
        break;
      }
      case ArgType::STRING: {
        String s;
        gd.string_destroy(s.ptr());
        gd.to_string(s.ptr(), v);
        a.s[i] = to_utf8(s.ptr());
        break;
      }
    }
  }
  Tracker& t = *reinterpret_cast<Tracker*>(instance);
  Value r;
  if (m.ret == RetType::DICTIONARY) {
    Dictionary d;
    m.impl(t, a, r, &d, nullptr);
    gd.variant_destroy(r_return);
    d.write_variant(P(r_return));
    return;
  }
  if (m.ret == RetType::ARRAY) {
    Array arr;
    m.impl(t, a, r, nullptr, &arr);
    gd.variant_destroy(r_return);
    arr.write_variant(P(r_return));
    return;
  }
  m.impl(t, a, r, nullptr, nullptr);
  if (m.ret == RetType::NONE) return;
  gd.variant_destroy(r_return);  // NIL owns nothing; keeps the slot rule explicit
  write_variant(P(r_return), r);
}

// ---------------------------------------------------------------------------------------------
// Class callbacks
// ---------------------------------------------------------------------------------------------

struct ClassNames {
  StringName class_name{kClassName};
  StringName parent_name{kParentName};
};
ClassNames* g_names = nullptr;
bool g_registered = false;

GDExtensionObjectPtr create_instance(void*) {
  GDExtensionObjectPtr obj = gd.classdb_construct_object(g_names->parent_name.cptr());
  auto* t = new Tracker;  // cheap: no sh_tracker, no device, no thread
  t->object = obj;
  gd.object_set_instance(obj, g_names->class_name.cptr(),
                         reinterpret_cast<GDExtensionClassInstancePtr>(t));
  return obj;
}

void free_instance(void*, GDExtensionClassInstancePtr instance) {
  auto* t = reinterpret_cast<Tracker*>(instance);
  withdraw_xr(*t);  // nothing left registered (the tree exit has normally done it)
  delete t;         // destroys the sh_tracker (joins its threads)
}

void notification(GDExtensionClassInstancePtr instance, int32_t what, GDExtensionBool) {
  if (!instance) return;
  Tracker& t = *reinterpret_cast<Tracker*>(instance);
  switch (what) {
    case kNotificationEnterTree: {
      if (editor_hint()) return;  // the editor's scene never opens devices nor publishes
      t.in_game_tree = true;      // publish_xr_hand_trackers may still be set from _ready()
      t.processing = false;
      if (t.autostart || t.publish_xr) enable_processing(t);
      if (t.autostart) t.started_by_tree = start(t);
      break;
    }
    case kNotificationExitTree:
      withdraw_xr(t);
      t.in_game_tree = false;
      t.processing = false;
      if (t.started_by_tree) {
        stop(t);
        poll_events(t);
        t.started_by_tree = false;
      }
      break;
    case kNotificationProcess:
      poll_events(t);
      sync_xr(t);
      break;
    default: break;
  }
}

// ---------------------------------------------------------------------------------------------
// Registration
// ---------------------------------------------------------------------------------------------

std::string upper(const char* s) {
  std::string out;
  for (; *s; ++s) out += static_cast<char>(std::toupper(static_cast<unsigned char>(*s)));
  return out;
}

void register_method(const MethodDef& m) {
  StringName name(m.name);
  StringName empty_name;
  String empty_hint;
  std::vector<std::unique_ptr<StringName>> arg_names;
  std::vector<GDExtensionPropertyInfo> arg_info;
  std::vector<GDExtensionClassMethodArgumentMetadata> arg_meta;
  for (const auto& [arg_name, type] : m.args) {
    arg_names.push_back(std::make_unique<StringName>(arg_name));
    arg_info.push_back({variant_type(type), arg_names.back()->ptr(), empty_name.ptr(), kHintNone,
                        empty_hint.ptr(), kUsageDefault});
    arg_meta.push_back(type == ArgType::INT ? GDEXTENSION_METHOD_ARGUMENT_METADATA_INT_IS_INT64
                                            : GDEXTENSION_METHOD_ARGUMENT_METADATA_NONE);
  }
  GDExtensionPropertyInfo ret{variant_type(m.ret), empty_name.ptr(), empty_name.ptr(),
                              kHintNone,           empty_hint.ptr(), kUsageDefault};
  GDExtensionClassMethodInfo info{};
  info.name = name.ptr();
  info.method_userdata = const_cast<MethodDef*>(&m);
  info.call_func = method_call;
  info.ptrcall_func = method_ptrcall;
  info.method_flags =
      GDEXTENSION_METHOD_FLAGS_DEFAULT | (m.is_const ? GDEXTENSION_METHOD_FLAG_CONST : 0);
  info.has_return_value = m.ret != RetType::NONE;
  info.return_value_info = &ret;
  info.return_value_metadata = m.ret == RetType::INT
                                   ? GDEXTENSION_METHOD_ARGUMENT_METADATA_INT_IS_INT64
                                   : GDEXTENSION_METHOD_ARGUMENT_METADATA_NONE;
  info.argument_count = static_cast<uint32_t>(m.args.size());
  info.arguments_info = arg_info.data();
  info.arguments_metadata = arg_meta.data();
  gd.classdb_register_extension_class_method(gd.library, g_names->class_name.cptr(), &info);
}

void register_property(const char* prop, GDExtensionVariantType type, uint32_t hint,
                       const char* setter, const char* getter) {
  StringName name(prop), empty_name, set_name(setter), get_name(getter);
  String hint_string;
  GDExtensionPropertyInfo info{type, name.ptr(),        empty_name.ptr(),
                               hint, hint_string.ptr(), kUsageDefault};
  gd.classdb_register_extension_class_property(gd.library, g_names->class_name.cptr(), &info,
                                               set_name.cptr(), get_name.cptr());
}

void register_constant(const char* enum_name, const std::string& name, int64_t value,
                       bool bitfield = false) {
  StringName e(enum_name), n(name.c_str());
  gd.classdb_register_extension_class_integer_constant(gd.library, g_names->class_name.cptr(),
                                                       e.cptr(), n.cptr(), value, bitfield ? 1 : 0);
}

void register_signal(const char* signal,
                     std::vector<std::pair<const char*, GDExtensionVariantType>> args) {
  StringName name(signal), empty_name;
  String empty_hint;
  std::vector<std::unique_ptr<StringName>> names;
  std::vector<GDExtensionPropertyInfo> info;
  for (const auto& [arg, type] : args) {
    names.push_back(std::make_unique<StringName>(arg));
    info.push_back(
        {type, names.back()->ptr(), empty_name.ptr(), kHintNone, empty_hint.ptr(), kUsageDefault});
  }
  gd.classdb_register_extension_class_signal(gd.library, g_names->class_name.cptr(), name.cptr(),
                                             info.data(), static_cast<GDExtensionInt>(info.size()));
}

/// Every correction mode (all of them, so no mode is chosen here) as a class constant.
std::vector<std::pair<std::string, int64_t>> filter_mode_constants() {
  const sh_filter_mode all[] = {SH_FILTER_MODE_OFF, SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED};
  const char* names[] = {"FILTER_MODE_OFF", "FILTER_MODE_PAPER", "FILTER_MODE_IMPROVED"};
  std::vector<std::pair<std::string, int64_t>> out;
  for (size_t m = 0; m < 3; ++m) out.emplace_back(names[m], all[m]);
  return out;
}

void register_class() {
  g_names = new ClassNames;
  GDExtensionClassCreationInfo2 info{};
  info.is_virtual = 0;
  info.is_abstract = 0;
  info.is_exposed = 1;
  info.notification_func = notification;
  info.create_instance_func = create_instance;
  info.free_instance_func = free_instance;
  gd.classdb_register_extension_class2(gd.library, g_names->class_name.cptr(),
                                       g_names->parent_name.cptr(), &info);
  for (const MethodDef& m : methods()) register_method(m);
  register_property("sources", GDEXTENSION_VARIANT_TYPE_STRING, kHintMultilineText, "set_sources",
                    "get_sources");
  register_property("autostart", GDEXTENSION_VARIANT_TYPE_BOOL, kHintNone, "set_autostart",
                    "get_autostart");
  register_property("publish_xr_hand_trackers", GDEXTENSION_VARIANT_TYPE_BOOL, kHintNone,
                    "set_publish_xr_hand_trackers", "get_publish_xr_hand_trackers");
  register_property("compare_modes", GDEXTENSION_VARIANT_TYPE_BOOL, kHintNone, "set_compare_modes",
                    "get_compare_modes");
  register_property("xr_left_hand_tracker_name", GDEXTENSION_VARIANT_TYPE_STRING, kHintNone,
                    "set_xr_left_hand_tracker_name", "get_xr_left_hand_tracker_name");
  register_property("xr_right_hand_tracker_name", GDEXTENSION_VARIANT_TYPE_STRING, kHintNone,
                    "set_xr_right_hand_tracker_name", "get_xr_right_hand_tracker_name");
  register_constant("Hand", "HAND_LEFT", SH_HAND_LEFT);
  register_constant("Hand", "HAND_RIGHT", SH_HAND_RIGHT);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s)
    register_constant("Segment", "SEGMENT_" + upper(sh_segment_name(static_cast<sh_segment>(s))),
                      s);
  register_constant("", "SEGMENT_COUNT", SH_SEGMENT_COUNT);
  register_constant("SourceState", "SOURCE_STOPPED", SH_SOURCE_STOPPED);
  register_constant("SourceState", "SOURCE_CONNECTING", SH_SOURCE_CONNECTING);
  register_constant("SourceState", "SOURCE_CONNECTED", SH_SOURCE_CONNECTED);
  register_constant("SourceState", "SOURCE_DISCONNECTED", SH_SOURCE_DISCONNECTED);
  register_constant("SourceState", "SOURCE_FAILED", SH_SOURCE_FAILED);
  register_constant("SourceState", "SOURCE_FINISHED", SH_SOURCE_FINISHED);
  // The correction modes, by the library's names, for get_hand_pose_in_mode.
  for (const auto& [name, value] : filter_mode_constants())
    register_constant("FilterMode", name, value);
  register_constant("PoseFlags", "POSE_ORIENTATION_VALID", SH_POSE_ORIENTATION_VALID, true);
  register_constant("PoseFlags", "POSE_POSITION_VALID", SH_POSE_POSITION_VALID, true);
  register_constant("PoseFlags", "POSE_ORIENTATION_TRACKED", SH_POSE_ORIENTATION_TRACKED, true);
  register_constant("PoseFlags", "POSE_POSITION_TRACKED", SH_POSE_POSITION_TRACKED, true);
  register_constant("PoseFlags", "POSE_INFERRED", SH_POSE_INFERRED, true);
  register_constant("PoseFlags", "POSE_STALE", SH_POSE_STALE, true);
  const auto I = GDEXTENSION_VARIANT_TYPE_INT, F = GDEXTENSION_VARIANT_TYPE_FLOAT;
  register_signal("flex_began", {{"hand", I}, {"flexion_rad", F}});
  register_signal("flex_ended", {{"hand", I}, {"flexion_rad", F}});
  register_signal("source_connected", {{"source_id", I}});
  register_signal("source_disconnected", {{"source_id", I}});
  register_signal("source_finished", {{"source_id", I}});
  register_signal("calibration_done", {{"hand", I}});
  g_registered = true;
}

void unregister_class() {
  if (!g_registered) return;
  gd.classdb_unregister_extension_class(gd.library, g_names->class_name.cptr());
  delete g_names;
  g_names = nullptr;
  g_registered = false;
}

GDExtensionInterfaceGetProcAddress g_get_proc_address = nullptr;

void initialize(void*, GDExtensionInitializationLevel level) {
  if (level == GDEXTENSION_INITIALIZATION_SCENE && !g_registered) register_class();
  if (level == GDEXTENSION_INITIALIZATION_EDITOR) {
    load_editor_interface(g_get_proc_address);
    if (gd.editor_help_load_xml)
      gd.editor_help_load_xml(kSteadyhandDocXml,
                              static_cast<GDExtensionInt>(std::strlen(kSteadyhandDocXml)));
  }
}

void deinitialize(void*, GDExtensionInitializationLevel level) {
  if (level == GDEXTENSION_INITIALIZATION_SCENE) {
    unregister_class();
    xr_reset();
  }
}

}  // namespace

// The one symbol the extension exports (Linux: exports.map keeps it alone; Windows: the only
// dllexport, so the linker exports nothing else).
#ifdef _WIN32
#  define SH_GODOT_ENTRY __declspec(dllexport)
#else
#  define SH_GODOT_ENTRY __attribute__((visibility("default")))
#endif

extern "C" SH_GODOT_ENTRY GDExtensionBool steadyhand_gdext_init(
    GDExtensionInterfaceGetProcAddress get_proc_address, GDExtensionClassLibraryPtr library,
    GDExtensionInitialization* r_initialization) {
  if (!get_proc_address || !r_initialization) return 0;
  g_get_proc_address = get_proc_address;
  if (!load_interface(get_proc_address, library)) return 0;
  r_initialization->minimum_initialization_level = GDEXTENSION_INITIALIZATION_SCENE;
  r_initialization->userdata = nullptr;
  r_initialization->initialize = initialize;
  r_initialization->deinitialize = deinitialize;
  return 1;
}
