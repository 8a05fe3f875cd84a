// Loads the installed steadyhand GDExtension the way Godot does (parse the addon's
// .gdextension, pick the library for this platform, dlopen, call the entry symbol with a
// get_proc_address, run the level callbacks) against a fake engine, then drives the
// registered class through its ptrcall and call paths and compares with the C API.
#ifdef _WIN32
#  include <windows.h>
#else
#  include <dlfcn.h>
#endif

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"
#include "fake_godot.hpp"
#include "steadyhand/steadyhand.h"

using fakegd::engine;
using fakegd::Var;

// The boundary structs the binding passes to and from the C API have the documented layout.
#define SH_ABI_SIZE(type, bytes) static_assert(sizeof(type) == (bytes), #type " size");
#define SH_ABI_FIELD(type, field, off) \
  static_assert(offsetof(type, field) == (off), #type "." #field);
#include "api/abi_layout.h"
#undef SH_ABI_SIZE
#undef SH_ABI_FIELD

namespace {

std::string addon_dir() {
  const char* d = std::getenv("STEADYHAND_GODOT_ADDON");
  return d ? d : "";
}

/// [section] -> key -> raw value, from a Godot ConfigFile.
std::map<std::string, std::map<std::string, std::string>> read_config(const std::string& path) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::ifstream f(path);
  std::string line, section;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == ';') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t\r") + 1);
      return s;
    };
    out[section][trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return out;
}
std::string unquote(const std::string& s) {
  return s.size() >= 2 && s.front() == '"' ? s.substr(1, s.size() - 2) : s;
}

void unload_library(void* handle) {
#ifdef _WIN32
  FreeLibrary(static_cast<HMODULE>(handle));
#else
  dlclose(handle);
#endif
}

struct Loaded {
  void* handle = nullptr;
  GDExtensionInitialization init{};
  bool ok = false;
};

/// dlopen + entry, as Godot's loader does it. `minor` picks the engine version played.
Loaded load(uint32_t minor) {
  engine.minor = minor;
  engine.reset();
  Loaded l;
  auto cfg = read_config(addon_dir() + "/steadyhand.gdextension");
  std::string entry = unquote(cfg["configuration"]["entry_symbol"]);
#ifdef _WIN32
  // LoadLibraryEx with the library's folder searched for its dependencies, as Godot does.
  std::string lib = addon_dir() + "/" + unquote(cfg["libraries"]["windows.single.x86_64"]);
  for (char& c : lib)
    if (c == '/') c = '\\';
  l.handle = static_cast<void*>(LoadLibraryExA(
      lib.c_str(), nullptr, LOAD_LIBRARY_SEARCH_DLL_LOAD_DIR | LOAD_LIBRARY_SEARCH_DEFAULT_DIRS));
  EXPECT_NE(l.handle, nullptr) << lib << ": error " << GetLastError();
  if (!l.handle) return l;
  FARPROC sym = GetProcAddress(static_cast<HMODULE>(l.handle), entry.c_str());
  GDExtensionInitializationFunction fn = nullptr;
  std::memcpy(&fn, &sym, sizeof fn);
#else
  std::string lib = addon_dir() + "/" + unquote(cfg["libraries"]["linux.single.x86_64"]);
  l.handle = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
  EXPECT_NE(l.handle, nullptr) << dlerror();
  if (!l.handle) return l;
  auto fn = reinterpret_cast<GDExtensionInitializationFunction>(dlsym(l.handle, entry.c_str()));
#endif
  EXPECT_NE(fn, nullptr) << "entry symbol " << entry << " not found";
  if (!fn) return l;
  static int library_token;
  l.ok =
      fn(fakegd::get_proc_address,
         static_cast<GDExtensionClassLibraryPtr>(static_cast<void*>(&library_token)), &l.init) != 0;
  return l;
}

void init_levels(Loaded& l, int top) {
  for (int lv = 0; lv <= top; ++lv)
    l.init.initialize(l.init.userdata, static_cast<GDExtensionInitializationLevel>(lv));
}
void deinit_levels(Loaded& l, int top) {
  for (int lv = top; lv >= 0; --lv)
    l.init.deinitialize(l.init.userdata, static_cast<GDExtensionInitializationLevel>(lv));
  unload_library(l.handle);
}

struct Instance {
  fakegd::Object* obj = nullptr;
  GDExtensionClassInstancePtr inst = nullptr;
};

Instance create() {
  auto* o = static_cast<fakegd::Object*>(
      static_cast<void*>(engine.creation.create_instance_func(engine.creation.class_userdata)));
  return {o, o->instance};
}
void destroy(Instance& i) {
  engine.creation.free_instance_func(engine.creation.class_userdata, i.inst);
  delete i.obj;
  i = {};
}
void notify(Instance& i, int32_t what) { engine.creation.notification_func(i.inst, what, 0); }

const fakegd::Method& method(const std::string& name) {
  auto it = engine.methods.find(name);
  if (it == engine.methods.end()) throw std::runtime_error("method not registered: " + name);
  return it->second;
}

// ptrcall helpers: ints travel as int64, bools as uint8, Strings as live String slots.
int64_t ptr_int(Instance& i, const std::string& m, std::vector<int64_t> args = {}) {
  std::vector<GDExtensionConstTypePtr> a;
  for (auto& x : args) a.push_back(static_cast<GDExtensionConstTypePtr>(static_cast<void*>(&x)));
  int64_t r = -999;
  method(m).info.ptrcall_func(method(m).info.method_userdata, i.inst, a.data(),
                              static_cast<GDExtensionTypePtr>(static_cast<void*>(&r)));
  return r;
}
bool ptr_bool(Instance& i, const std::string& m, std::vector<int64_t> args = {}) {
  std::vector<GDExtensionConstTypePtr> a;
  for (auto& x : args) a.push_back(static_cast<GDExtensionConstTypePtr>(static_cast<void*>(&x)));
  uint8_t r = 77;
  method(m).info.ptrcall_func(method(m).info.method_userdata, i.inst, a.data(),
                              static_cast<GDExtensionTypePtr>(static_cast<void*>(&r)));
  EXPECT_LE(r, 1);
  return r != 0;
}
void ptr_string_arg(Instance& i, const std::string& m, const std::string& s, void* ret) {
  alignas(8) unsigned char slot[8];
  fakegd::string_new(slot, s);
  GDExtensionConstTypePtr a[1] = {static_cast<GDExtensionConstTypePtr>(static_cast<void*>(slot))};
  method(m).info.ptrcall_func(method(m).info.method_userdata, i.inst, a,
                              static_cast<GDExtensionTypePtr>(ret));
  fakegd::string_free(slot);
}
std::string ptr_string_ret(Instance& i, const std::string& m) {
  alignas(8) unsigned char slot[8];
  fakegd::string_new(slot, "");  // a live String, as the engine hands it
  method(m).info.ptrcall_func(method(m).info.method_userdata, i.inst, nullptr,
                              static_cast<GDExtensionTypePtr>(static_cast<void*>(slot)));
  std::string s = fakegd::string_get(slot);
  fakegd::string_free(slot);
  return s;
}
std::array<float, 12> ptr_transform(Instance& i, int64_t hand, int64_t seg) {
  int64_t a0 = hand, a1 = seg;
  GDExtensionConstTypePtr a[2] = {static_cast<GDExtensionConstTypePtr>(static_cast<void*>(&a0)),
                                  static_cast<GDExtensionConstTypePtr>(static_cast<void*>(&a1))};
  std::array<float, 12> r;
  r.fill(-7.0f);
  const auto& m = method("get_segment_pose");
  m.info.ptrcall_func(m.info.method_userdata, i.inst, a,
                      static_cast<GDExtensionTypePtr>(static_cast<void*>(r.data())));
  return r;
}

/// call_func with Variants; returns the result Variant (caller frees) and the CallError.
Var call(Instance& i, const std::string& m, std::vector<Var> args,
         GDExtensionCallError* err_out = nullptr) {
  std::vector<GDExtensionConstVariantPtr> a;
  for (auto& v : args) a.push_back(static_cast<GDExtensionConstVariantPtr>(static_cast<void*>(&v)));
  Var r;
  fakegd::var_nil(&r);
  GDExtensionCallError err{GDEXTENSION_CALL_OK, 0, 0};
  method(m).info.call_func(method(m).info.method_userdata, i.inst, a.data(),
                           static_cast<GDExtensionInt>(a.size()),
                           static_cast<GDExtensionVariantPtr>(static_cast<void*>(&r)), &err);
  for (auto& v : args) fakegd::var_free(&v);
  if (err_out)
    *err_out = err;
  else
    EXPECT_EQ(err.error, GDEXTENSION_CALL_OK) << m;
  return r;
}
Var vint(int64_t x) {
  Var v;
  fakegd::var_int(&v, x);
  return v;
}
Var vbool(bool b) {
  Var v;
  fakegd::var_bool(&v, b);
  return v;
}

/// Rotates v by the unit quaternion q (v' = q v q*), written independently of the binding.
std::array<double, 3> rotate(const sh_quat& q, std::array<double, 3> v) {
  double qx = q.x, qy = q.y, qz = q.z, qw = q.w;
  double tx = 2 * (qy * v[2] - qz * v[1]), ty = 2 * (qz * v[0] - qx * v[2]),
         tz = 2 * (qx * v[1] - qy * v[0]);
  return {v[0] + qw * tx + (qy * tz - qz * ty), v[1] + qw * ty + (qz * tx - qx * tz),
          v[2] + qw * tz + (qx * ty - qy * tx)};
}

/// Checks a packed Transform3D against a C API pose: origin = position, basis * e_j (column
/// j, i.e. rows[i][j]) = q e_j q*.
void expect_matches(const float* t, const sh_pose& p, const std::string& what) {
  for (int j = 0; j < 3; ++j) {
    std::array<double, 3> e{0, 0, 0};
    e[j] = 1;
    auto r = rotate(p.orientation, e);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(t[i * 3 + j], r[i], 1e-5) << what << " basis " << i << j;
  }
  EXPECT_FLOAT_EQ(t[9], p.position_m.x) << what;
  EXPECT_FLOAT_EQ(t[10], p.position_m.y) << what;
  EXPECT_FLOAT_EQ(t[11], p.position_m.z) << what;
}

bool contains(const std::vector<std::string>& v, const std::string& needle) {
  for (auto& s : v)
    if (s.find(needle) != std::string::npos) return true;
  return false;
}

/// Polls the node's source `id` through its status Dictionary (call path, no frames) until it
/// has finished, for at most 60 s; its last state (-1 when the Dictionary has none).
int64_t wait_until_finished(Instance& i, int64_t id) {
  int64_t state = -1;
  for (int n = 0; n < 6000 && state != SH_SOURCE_FINISHED; ++n) {
    Var r = call(i, "get_source_status", {vint(id)});
    const Var* st = fakegd::dict_find(static_cast<fakegd::Dict*>(r.p), std::string("state"));
    state = st ? st->i : -1;
    fakegd::var_free(&r);
    if (state != SH_SOURCE_FINISHED) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return state;
}

class GodotHost : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(addon_dir().empty()) << "STEADYHAND_GODOT_ADDON is not set";
    lib = load(3);
    ASSERT_TRUE(lib.ok) << "entry returned false; errors: "
                        << (engine.errors.empty() ? "" : engine.errors[0]);
    init_levels(lib, 2);
    ASSERT_EQ(engine.registered, 1);
  }
  void TearDown() override {
    if (lib.handle) deinit_levels(lib, 2);
  }
  Loaded lib;
};

TEST_F(GodotHost, RegistersTheTrackerNodeClass) {
  EXPECT_EQ(engine.class_name, "SteadyhandTracker");
  EXPECT_EQ(engine.parent_name, "Node");
  EXPECT_EQ(engine.creation.is_exposed, 1);
  EXPECT_NE(engine.creation.create_instance_func, nullptr);
  EXPECT_NE(engine.creation.free_instance_func, nullptr);
  EXPECT_EQ(engine.creation.recreate_instance_func, nullptr);  // not reloadable, as declared
  EXPECT_EQ(lib.init.minimum_initialization_level, GDEXTENSION_INITIALIZATION_SCENE);
  EXPECT_TRUE(engine.unknown_names.empty()) << engine.unknown_names[0];
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];

  struct Want {
    const char* name;
    GDExtensionVariantType ret;
    std::vector<GDExtensionVariantType> args;
    bool is_const;
  };
  const auto I = GDEXTENSION_VARIANT_TYPE_INT, B = GDEXTENSION_VARIANT_TYPE_BOOL,
             S = GDEXTENSION_VARIANT_TYPE_STRING, D = GDEXTENSION_VARIANT_TYPE_DICTIONARY,
             X = GDEXTENSION_VARIANT_TYPE_TRANSFORM3D, N = GDEXTENSION_VARIANT_TYPE_NIL,
             A = GDEXTENSION_VARIANT_TYPE_ARRAY;
  std::vector<Want> want = {{"get_segment_pose", X, {I, I}, true},
                            {"get_hand_pose", D, {I}, true},
                            {"get_hand_pose_in_mode", D, {I, I}, true},
                            {"get_hand_truth", D, {I}, true},
                            {"enumerate_serial_ports", A, {}, true},
                            {"set_compare_modes", N, {B}, false},
                            {"get_compare_modes", B, {}, true},
                            {"get_segment_flags", I, {I, I}, true},
                            {"get_hand_state", D, {I}, true},
                            {"start", B, {}, false},
                            {"stop", B, {}, false},
                            {"is_running", B, {}, true},
                            {"calibrate", B, {I}, false},
                            {"reset_calibration", B, {I}, false},
                            {"add_source", I, {S}, false},
                            {"remove_source", B, {I}, false},
                            {"get_source_status", D, {I}, true},
                            {"get_source_count", I, {}, true},
                            {"get_source_id", I, {I}, true},
                            {"get_channel_count", I, {}, true},
                            {"get_channel_statistics", D, {I}, true},
                            {"add_output", I, {S}, false},
                            {"remove_output", B, {I}, false},
                            {"get_output_status", D, {I}, true},
                            {"start_cube_task", B, {I, I, S}, false},
                            {"stop_cube_task", N, {}, false},
                            {"get_cube_task_state", D, {}, true},
                            {"get_cube_task_trial", D, {I}, true},
                            {"get_cube_task_summary", D, {}, true},
                            {"write_cube_task_csv", B, {S, S}, false},
                            {"poll_events", I, {}, false},
                            {"set_sources", N, {S}, false},
                            {"get_sources", S, {}, true},
                            {"set_autostart", N, {B}, false},
                            {"get_autostart", B, {}, true},
                            {"set_publish_xr_hand_trackers", N, {B}, false},
                            {"get_publish_xr_hand_trackers", B, {}, true},
                            {"set_xr_left_hand_tracker_name", N, {S}, false},
                            {"get_xr_left_hand_tracker_name", S, {}, true},
                            {"set_xr_right_hand_tracker_name", N, {S}, false},
                            {"get_xr_right_hand_tracker_name", S, {}, true},
                            {"get_version", S, {}, true}};
  for (const Want& w : want) {
    SCOPED_TRACE(w.name);
    ASSERT_EQ(engine.methods.count(w.name), 1u);
    const auto& m = engine.methods[w.name];
    EXPECT_EQ(m.return_type, w.ret);
    EXPECT_EQ(m.info.has_return_value, w.ret != N);
    EXPECT_EQ(m.arg_types, w.args);
    EXPECT_EQ((m.info.method_flags & GDEXTENSION_METHOD_FLAG_CONST) != 0, w.is_const);
  }
  EXPECT_EQ(engine.methods["get_segment_pose"].arg_names,
            (std::vector<std::string>{"hand", "segment"}));

  EXPECT_EQ(engine.properties["sources"].type, GDEXTENSION_VARIANT_TYPE_STRING);
  EXPECT_EQ(engine.properties["sources"].setter, "set_sources");
  EXPECT_EQ(engine.properties["sources"].getter, "get_sources");
  EXPECT_EQ(engine.properties["autostart"].getter, "get_autostart");
  EXPECT_EQ(engine.properties["publish_xr_hand_trackers"].type, GDEXTENSION_VARIANT_TYPE_BOOL);
  EXPECT_EQ(engine.properties["compare_modes"].type, GDEXTENSION_VARIANT_TYPE_BOOL);
  EXPECT_EQ(engine.properties["compare_modes"].setter, "set_compare_modes");
  EXPECT_EQ(engine.properties["compare_modes"].getter, "get_compare_modes");
  EXPECT_EQ(engine.properties["xr_left_hand_tracker_name"].type, GDEXTENSION_VARIANT_TYPE_STRING);
  EXPECT_EQ(engine.properties["xr_right_hand_tracker_name"].setter,
            "set_xr_right_hand_tracker_name");
  for (auto& [name, p] : engine.properties) {
    EXPECT_EQ(engine.methods.count(p.setter), 1u) << name;
    EXPECT_EQ(engine.methods.count(p.getter), 1u) << name;
  }

  // Every segment of the C API is a class constant named after its OpenXR name.
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    std::string n = "SEGMENT_";
    for (const char* c = sh_segment_name(static_cast<sh_segment>(s)); *c; ++c)
      n += static_cast<char>(std::toupper(static_cast<unsigned char>(*c)));
    ASSERT_EQ(engine.constants.count(n), 1u) << n;
    EXPECT_EQ(engine.constants[n].value, s);
    EXPECT_EQ(engine.constants[n].enum_name, "Segment");
  }
  EXPECT_EQ(engine.constants["SEGMENT_INDEX_TIP"].value, SH_SEGMENT_INDEX_TIP);
  EXPECT_EQ(engine.constants["HAND_RIGHT"].value, SH_HAND_RIGHT);
  EXPECT_EQ(engine.constants["HAND_LEFT"].enum_name, "Hand");
  EXPECT_EQ(engine.constants["SOURCE_FINISHED"].value, SH_SOURCE_FINISHED);
  EXPECT_TRUE(engine.constants["POSE_STALE"].bitfield);
  // The correction modes, for get_hand_pose_in_mode, with the C API's values.
  EXPECT_EQ(engine.constants["FILTER_MODE_OFF"].value, SH_FILTER_MODE_OFF);
  EXPECT_EQ(engine.constants["FILTER_MODE_PAPER"].value, SH_FILTER_MODE_PAPER);
  EXPECT_EQ(engine.constants["FILTER_MODE_IMPROVED"].value, SH_FILTER_MODE_IMPROVED);
  EXPECT_EQ(engine.constants["FILTER_MODE_PAPER"].enum_name, "FilterMode");
  EXPECT_FALSE(engine.constants["FILTER_MODE_PAPER"].bitfield);

  using Sig = std::vector<std::pair<std::string, GDExtensionVariantType>>;
  EXPECT_EQ(engine.signals["flex_began"],
            (Sig{{"hand", I}, {"flexion_rad", GDEXTENSION_VARIANT_TYPE_FLOAT}}));
  EXPECT_EQ(engine.signals["flex_ended"],
            (Sig{{"hand", I}, {"flexion_rad", GDEXTENSION_VARIANT_TYPE_FLOAT}}));
  EXPECT_EQ(engine.signals["source_connected"], (Sig{{"source_id", I}}));
  EXPECT_EQ(engine.signals["source_disconnected"], (Sig{{"source_id", I}}));
}

TEST_F(GodotHost, ConstructionAndTheEditorOpenNothing) {
  int before = steadyhand::testing::thread_count();
  Instance i = create();
  EXPECT_EQ(i.obj->class_name, "Node");
  EXPECT_EQ(i.obj->instance_class, "SteadyhandTracker");
  EXPECT_FALSE(ptr_bool(i, "is_running"));
  EXPECT_TRUE(ptr_bool(i, "get_autostart"));  // the editor reads property defaults
  EXPECT_EQ(ptr_string_ret(i, "get_sources"), "");
  unsigned char unused[8];
  ptr_string_arg(i, "set_sources", "sim:?motion=static", unused);
  engine.editor_hint = true;  // the node inside the editor's edited scene
  notify(i, 10);              // ENTER_TREE
  EXPECT_FALSE(ptr_bool(i, "is_running"));
  EXPECT_EQ(steadyhand::testing::thread_count(), before);
  notify(i, 11);
  destroy(i);
  engine.editor_hint = false;
}

TEST_F(GodotHost, PosesMatchTheCApiThroughPtrcallAndCall) {
  const std::string uri = "sim:?motion=demo&realtime=0&duration_s=6&seed=4";
  Instance i = create();
  unsigned char unused[8];
  ptr_string_arg(i, "set_sources", uri, unused);
  notify(i, 10);  // ENTER_TREE in a running game: starts
  EXPECT_TRUE(ptr_bool(i, "is_running"));
  ASSERT_EQ(i.obj->set_process_calls, std::vector<bool>{true});
  ASSERT_EQ(ptr_int(i, "get_source_count"), 1);
  int64_t id = ptr_int(i, "get_source_id", {0});

  // The same source through the C API directly.
  sh_tracker* t = steadyhand::testing::make_tracker();
  sh_source_id cid = 0;
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &cid), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(steadyhand::testing::wait_for_state(t, cid, SH_SOURCE_FINISHED));

  // Wait for the extension's source through its status Dictionary (call path).
  int64_t state = -1;
  for (int n = 0; n < 6000 && state != SH_SOURCE_FINISHED; ++n) {
    Var r = call(i, "get_source_status", {vint(id)});
    ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
    auto* d = static_cast<fakegd::Dict*>(r.p);
    const Var* s = fakegd::dict_find(d, std::string("state"));
    ASSERT_NE(s, nullptr);
    state = s->i;
    const Var* u = fakegd::dict_find(d, std::string("uri"));
    EXPECT_EQ(*static_cast<std::string*>(u->p), uri);
    fakegd::var_free(&r);
    if (state != SH_SOURCE_FINISHED) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(state, SH_SOURCE_FINISHED);

  // The channels' statistics, as the C API gives them for the same recording-free run.
  uint32_t n_channels = 0;
  ASSERT_EQ(sh_tracker_enumerate_channels(t, 0, &n_channels, nullptr), SH_ERROR_SIZE_INSUFFICIENT);
  ASSERT_EQ(ptr_int(i, "get_channel_count"), static_cast<int64_t>(n_channels));
  {
    sh_channel_info first{};
    first.struct_size = sizeof first;
    uint32_t one = 0;
    sh_tracker_enumerate_channels(t, 1, &one, &first);
    sh_channel_statistics cs{};
    cs.struct_size = sizeof cs;
    ASSERT_EQ(sh_tracker_get_channel_statistics(t, first.id, &cs), SH_OK);
    Var r = call(i, "get_channel_statistics", {vint(0)});
    ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
    auto* d = static_cast<fakegd::Dict*>(r.p);
    auto entry = [&](const char* key) {
      const Var* v = fakegd::dict_find(d, std::string(key));
      EXPECT_NE(v, nullptr) << key;
      return v ? v->i : -1;
    };
    EXPECT_GT(cs.samples, 0u);
    EXPECT_EQ(entry("samples"), static_cast<int64_t>(cs.samples));
    EXPECT_EQ(entry("filter_count"), static_cast<int64_t>(cs.filter.count));
    EXPECT_EQ(entry("total_count"), 0);  // simulated time: no host-clock latency
    EXPECT_EQ(entry("segment"), static_cast<int64_t>(first.segment));
    fakegd::var_free(&r);
  }

  // The whole hand in one Dictionary (ptrcall: a live Dictionary slot).
  alignas(8) unsigned char dslot[8];
  *reinterpret_cast<fakegd::Dict**>(dslot) = new fakegd::Dict;
  {
    int64_t hand = SH_HAND_RIGHT;
    GDExtensionConstTypePtr a[1] = {
        static_cast<GDExtensionConstTypePtr>(static_cast<void*>(&hand))};
    const auto& m = method("get_hand_pose");
    m.info.ptrcall_func(m.info.method_userdata, i.inst, a,
                        static_cast<GDExtensionTypePtr>(static_cast<void*>(dslot)));
  }
  fakegd::Dict* hand_dict = fakegd::dict_of(dslot);
  ASSERT_EQ(hand_dict->entries.size(), static_cast<size_t>(SH_SEGMENT_COUNT));

  int valid = 0;
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    std::string what = sh_segment_name(static_cast<sh_segment>(s));
    sh_pose p{};
    ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, static_cast<sh_segment>(s), &p), SH_OK);
    if (p.flags & SH_POSE_ORIENTATION_VALID) ++valid;
    auto viaptr = ptr_transform(i, SH_HAND_RIGHT, s);
    expect_matches(viaptr.data(), p, what + " (ptrcall)");
    Var r = call(i, "get_segment_pose", {vint(SH_HAND_RIGHT), vint(s)});
    ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_TRANSFORM3D);
    expect_matches(static_cast<std::array<float, 12>*>(r.p)->data(), p, what + " (call)");
    fakegd::var_free(&r);
    const Var* hv = fakegd::dict_find(hand_dict, static_cast<int64_t>(s));
    ASSERT_NE(hv, nullptr);
    ASSERT_EQ(hv->type, GDEXTENSION_VARIANT_TYPE_TRANSFORM3D);
    expect_matches(static_cast<std::array<float, 12>*>(hv->p)->data(), p, what + " (hand)");
    EXPECT_EQ(ptr_int(i, "get_segment_flags", {SH_HAND_RIGHT, s}) & SH_POSE_ORIENTATION_VALID,
              p.flags & SH_POSE_ORIENTATION_VALID);
  }
  EXPECT_EQ(valid, SH_SEGMENT_COUNT);  // the glove drives the whole hand
  fakegd::dict_free(dslot);

  // The hand moved away from the identity: the comparison was not trivially true.
  sh_pose palm{};
  sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &palm);
  EXPECT_GT(std::fabs(palm.position_m.y), 0.5f);
  sh_tracker_destroy(t);

  notify(i, 11);  // EXIT_TREE stops what entering the tree started
  EXPECT_FALSE(ptr_bool(i, "is_running"));
  destroy(i);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
}

// A pose output through the node: started, counted, removed; a bad URI is reported.
TEST_F(GodotHost, PoseOutputsThroughTheNode) {
  Instance i = create();
  int64_t src = -1;
  ptr_string_arg(i, "add_source", "sim:?rate_hz=200", &src);
  ASSERT_GE(src, 0);
  ASSERT_TRUE(ptr_bool(i, "start"));
  int64_t out = -1;
  ptr_string_arg(i, "add_output", "osc://127.0.0.1:9?rate_hz=200", &out);
  ASSERT_GE(out, 1) << (engine.errors.empty() ? "" : engine.errors.back());
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  Var r = call(i, "get_output_status", {vint(out)});
  ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  auto* d = static_cast<fakegd::Dict*>(r.p);
  const Var* ticks = fakegd::dict_find(d, std::string("ticks"));
  const Var* uri = fakegd::dict_find(d, std::string("uri"));
  ASSERT_NE(ticks, nullptr);
  ASSERT_NE(uri, nullptr);
  EXPECT_GT(ticks->i, 0);
  EXPECT_EQ(*static_cast<std::string*>(uri->p), "osc://127.0.0.1:9?rate_hz=200");
  fakegd::var_free(&r);
  Var removed = call(i, "remove_output", {vint(out)});
  EXPECT_EQ(removed.type, GDEXTENSION_VARIANT_TYPE_BOOL);
  EXPECT_TRUE(removed.b);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
  int64_t bad = 0;
  ptr_string_arg(i, "add_output", "vmc://127.0.0.1:9?colour=red", &bad);
  EXPECT_EQ(bad, -1);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("colour"), std::string::npos) << engine.errors[0];
  engine.errors.clear();
  destroy(i);
}

// The cube task through the node, as demo/cube_task.tscn drives it: the library's task on the
// simulated participant (sim:?motion=cube_task, here in simulated time), fed by the node's
// frames, read as Dictionaries until every trial is done.
TEST_F(GodotHost, CubeTaskRunsInTheLibraryUntilEveryTrialIsDone) {
  Instance i = create();
  // Before a task: an error, an empty Dictionary.
  Var none = call(i, "get_cube_task_state", {});
  ASSERT_EQ(none.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  EXPECT_TRUE(static_cast<fakegd::Dict*>(none.p)->entries.empty());
  fakegd::var_free(&none);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("start_cube_task"), std::string::npos) << engine.errors[0];
  engine.errors.clear();
  // A bad trial count: false and the library's message.
  auto start_task = [&](int64_t hand, int64_t trials) {
    Var s;
    fakegd::var_string(&s, "G1");
    Var r = call(i, "start_cube_task", {vint(hand), vint(trials), s});
    EXPECT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_BOOL);
    bool ok = r.b != 0;
    fakegd::var_free(&r);
    return ok;
  };
  EXPECT_FALSE(start_task(SH_HAND_RIGHT, 0));
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("trials"), std::string::npos) << engine.errors[0];
  engine.errors.clear();

  int64_t src = -1;
  ptr_string_arg(i, "add_source", "sim:?motion=cube_task&realtime=0&duration_s=60&speed=10&seed=3",
                 &src);
  ASSERT_GE(src, 0) << (engine.errors.empty() ? "" : engine.errors.back());
  ASSERT_TRUE(start_task(SH_HAND_RIGHT, 2));
  ASSERT_TRUE(ptr_bool(i, "start"));
  auto entry = [](const Var& d, const char* key) {
    const Var* v = fakegd::dict_find(static_cast<fakegd::Dict*>(d.p), std::string(key));
    EXPECT_NE(v, nullptr) << key;
    return v ? *v : Var{};
  };
  int64_t phase = 0;
  bool saw_blue = false, saw_red = false;
  for (int n = 0; n < 30000 && phase != SH_CUBE_PHASE_DONE; ++n) {
    notify(i, 17);  // a frame: the node feeds the task
    Var st = call(i, "get_cube_task_state", {});
    ASSERT_EQ(st.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
    phase = entry(st, "phase").i;
    int64_t role = entry(st, "cube_role").i;
    saw_blue |= role == SH_CUBE_ROLE_START;
    saw_red |= role == SH_CUBE_ROLE_TARGET;
    EXPECT_EQ(entry(st, "cube_transform").type, GDEXTENSION_VARIANT_TYPE_TRANSFORM3D);
    fakegd::var_free(&st);
    if (phase != SH_CUBE_PHASE_DONE) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(phase, SH_CUBE_PHASE_DONE);
  EXPECT_TRUE(saw_blue && saw_red);
  Var st = call(i, "get_cube_task_state", {});
  EXPECT_EQ(entry(st, "trials_done").i, 2);
  EXPECT_EQ(entry(st, "acquisitions").i, 12);
  Var prompt = entry(st, "prompt");
  ASSERT_EQ(prompt.type, GDEXTENSION_VARIANT_TYPE_STRING);
  EXPECT_EQ(static_cast<std::string*>(prompt.p)->rfind("Done: 2 trials", 0), 0u);
  fakegd::var_free(&st);
  Var tr = call(i, "get_cube_task_trial", {vint(1)});
  EXPECT_EQ(entry(tr, "trial").i, 2);
  double total = entry(tr, "total_s").f;
  EXPECT_GT(total, 5.0);
  fakegd::var_free(&tr);
  Var sum = call(i, "get_cube_task_summary", {});
  EXPECT_EQ(entry(sum, "trials").i, 2);
  EXPECT_EQ(entry(sum, "total_n").i, 2);
  EXPECT_GT(entry(sum, "front_mean_s").f, 1.0);
  EXPECT_GE(entry(sum, "total_max_s").f, total);
  fakegd::var_free(&sum);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
  EXPECT_TRUE(ptr_bool(i, "stop"));
  destroy(i);
}

// One node shows every correction mode (compare_modes): each mode's hand is, transform for
// transform, the hand a C API tracker of that mode alone gives on the same samples.
TEST_F(GodotHost, CompareModesShowEachModeAsATrackerOfThatMode) {
  const std::string uri = "sim:?realtime=0&duration_s=20&bias_dps=2&motion=demo&seed=4";
  Instance i = create();
  EXPECT_FALSE(ptr_bool(i, "get_compare_modes"));  // off by default
  Var none = call(i, "set_compare_modes", {vbool(true)});
  fakegd::var_free(&none);
  EXPECT_TRUE(ptr_bool(i, "get_compare_modes"));
  int64_t id = -1;
  ptr_string_arg(i, "add_source", uri, &id);
  ASSERT_GE(id, 0);
  ASSERT_TRUE(ptr_bool(i, "start"));
  ASSERT_EQ(wait_until_finished(i, id), SH_SOURCE_FINISHED);
  // Too late to change once the tracker exists: an error, and the property says so.
  Var late = call(i, "set_compare_modes", {vbool(false)});
  fakegd::var_free(&late);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("compare_modes"), std::string::npos) << engine.errors[0];
  engine.errors.clear();
  EXPECT_TRUE(ptr_bool(i, "get_compare_modes"));

  Var own = call(i, "get_hand_pose", {vint(SH_HAND_RIGHT)});
  ASSERT_EQ(own.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  sh_tracker_desc defaults;
  sh_tracker_desc_init(&defaults);
  for (const char* name : {"FILTER_MODE_OFF", "FILTER_MODE_PAPER", "FILTER_MODE_IMPROVED"}) {
    SCOPED_TRACE(name);
    const int64_t mode = engine.constants[name].value;
    sh_tracker* alone = steadyhand::testing::make_tracker(SH_CONVENTION_RIGHT_HANDED_Y_UP,
                                                          static_cast<sh_filter_mode>(mode));
    sh_source_id cid = 0;
    ASSERT_EQ(sh_tracker_add_source(alone, uri.c_str(), &cid), SH_OK);
    ASSERT_EQ(sh_tracker_start(alone), SH_OK);
    ASSERT_TRUE(steadyhand::testing::wait_for_state(alone, cid, SH_SOURCE_FINISHED));
    sh_hand_pose h{};
    ASSERT_EQ(sh_tracker_get_hand_pose(alone, SH_HAND_RIGHT, &h), SH_OK);
    ASSERT_TRUE(h.flags & SH_HAND_ACTIVE);
    Var r = call(i, "get_hand_pose_in_mode", {vint(SH_HAND_RIGHT), vint(mode)});
    ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
    auto* d = static_cast<fakegd::Dict*>(r.p);
    ASSERT_EQ(d->entries.size(), static_cast<size_t>(SH_SEGMENT_COUNT));
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
      const Var* v = fakegd::dict_find(d, static_cast<int64_t>(s));
      ASSERT_NE(v, nullptr);
      ASSERT_EQ(v->type, GDEXTENSION_VARIANT_TYPE_TRANSFORM3D);
      const float* got = static_cast<std::array<float, 12>*>(v->p)->data();
      expect_matches(got, h.segments[s], sh_segment_name(static_cast<sh_segment>(s)));
      if (mode == defaults.filter_mode) {  // the node's own mode: get_hand_pose's hand
        const Var* o =
            fakegd::dict_find(static_cast<fakegd::Dict*>(own.p), static_cast<int64_t>(s));
        EXPECT_EQ(std::memcmp(got, static_cast<std::array<float, 12>*>(o->p)->data(), 48), 0);
      }
    }
    fakegd::var_free(&r);
    sh_tracker_destroy(alone);
  }
  fakegd::var_free(&own);
  // A mode that does not exist: the library's message, identity transforms.
  Var bad = call(i, "get_hand_pose_in_mode", {vint(SH_HAND_RIGHT), vint(7)});
  const Var* palm = fakegd::dict_find(static_cast<fakegd::Dict*>(bad.p), int64_t{SH_SEGMENT_PALM});
  ASSERT_NE(palm, nullptr);
  EXPECT_FLOAT_EQ((*static_cast<std::array<float, 12>*>(palm->p))[0], 1.0f);
  fakegd::var_free(&bad);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("SH_ERROR_INVALID_ARGUMENT"), std::string::npos)
      << engine.errors[0];
  engine.errors.clear();
  destroy(i);
}

// Without compare_modes the other corrected mode is refused with the library's reason.
TEST_F(GodotHost, WithoutCompareModesTheOtherCorrectedModeIsAnError) {
  Instance i = create();
  sh_tracker_desc defaults;
  sh_tracker_desc_init(&defaults);
  const int64_t paper = engine.constants["FILTER_MODE_PAPER"].value,
                improved = engine.constants["FILTER_MODE_IMPROVED"].value;
  const int64_t other = defaults.filter_mode == improved ? paper : improved;
  Var r = call(i, "get_hand_pose_in_mode", {vint(SH_HAND_RIGHT), vint(other)});
  ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  EXPECT_EQ(static_cast<fakegd::Dict*>(r.p)->entries.size(), static_cast<size_t>(SH_SEGMENT_COUNT));
  fakegd::var_free(&r);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("SH_TRACKER_COMPARE_MODES"), std::string::npos)
      << engine.errors[0];
  engine.errors.clear();
  Var off = call(i, "get_hand_pose_in_mode",
                 {vint(SH_HAND_RIGHT), vint(engine.constants["FILTER_MODE_OFF"].value)});
  fakegd::var_free(&off);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];  // OFF always runs
  Var hand = call(i, "get_hand_pose_in_mode", {vint(3), vint(other)});
  fakegd::var_free(&hand);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("HAND_LEFT"), std::string::npos) << engine.errors[0];
  engine.errors.clear();
  destroy(i);
}

// The simulator's truth of a hand through the node: the C API's hand truth, segment for
// segment; empty, without an error, where no truth is known; a bad hand is an error.
TEST_F(GodotHost, HandTruthIsTheCApisAndEmptyWithoutOne) {
  const std::string uri = "sim:?realtime=0&duration_s=4&motion=flex&seed=2";
  Instance i = create();
  Var before = call(i, "get_hand_truth", {vint(SH_HAND_RIGHT)});
  ASSERT_EQ(before.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  EXPECT_TRUE(static_cast<fakegd::Dict*>(before.p)->entries.empty());  // no source yet
  fakegd::var_free(&before);
  int64_t id = -1;
  ptr_string_arg(i, "add_source", uri, &id);
  ASSERT_GE(id, 0);
  ASSERT_TRUE(ptr_bool(i, "start"));
  ASSERT_EQ(wait_until_finished(i, id), SH_SOURCE_FINISHED);
  sh_tracker* alone = steadyhand::testing::make_tracker(SH_CONVENTION_RIGHT_HANDED_Y_UP);
  sh_source_id cid = 0;
  ASSERT_EQ(sh_tracker_add_source(alone, uri.c_str(), &cid), SH_OK);
  ASSERT_EQ(sh_tracker_start(alone), SH_OK);
  ASSERT_TRUE(steadyhand::testing::wait_for_state(alone, cid, SH_SOURCE_FINISHED));
  sh_hand_pose h{};
  ASSERT_EQ(sh_tracker_get_hand_truth(alone, SH_HAND_RIGHT, &h), SH_OK);
  sh_tracker_destroy(alone);
  Var r = call(i, "get_hand_truth", {vint(SH_HAND_RIGHT)});
  ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  auto* d = static_cast<fakegd::Dict*>(r.p);
  ASSERT_EQ(d->entries.size(), static_cast<size_t>(SH_SEGMENT_COUNT));
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    const Var* v = fakegd::dict_find(d, static_cast<int64_t>(s));
    ASSERT_NE(v, nullptr);
    ASSERT_EQ(v->type, GDEXTENSION_VARIANT_TYPE_TRANSFORM3D);
    expect_matches(static_cast<std::array<float, 12>*>(v->p)->data(), h.segments[s],
                   sh_segment_name(static_cast<sh_segment>(s)));
  }
  fakegd::var_free(&r);
  Var left = call(i, "get_hand_truth", {vint(SH_HAND_LEFT)});
  EXPECT_TRUE(static_cast<fakegd::Dict*>(left.p)->entries.empty());
  fakegd::var_free(&left);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
  Var bad = call(i, "get_hand_truth", {vint(3)});
  EXPECT_TRUE(static_cast<fakegd::Dict*>(bad.p)->entries.empty());
  fakegd::var_free(&bad);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find("HAND_LEFT"), std::string::npos) << engine.errors[0];
  engine.errors.clear();
  destroy(i);
}

// The machine's serial ports through the node, entry for entry the C API's, by both paths.
TEST_F(GodotHost, SerialPortsAreTheCApisList) {
  Instance i = create();
  uint32_t n = 0;
  sh_result counted = sh_enumerate_serial_ports(0, &n, nullptr);
  ASSERT_TRUE(counted == SH_OK || counted == SH_ERROR_SIZE_INSUFFICIENT) << counted;
  std::vector<sh_serial_port_info> ports(n + 4);
  for (auto& p : ports) p.struct_size = sizeof p;
  ASSERT_EQ(sh_enumerate_serial_ports(static_cast<uint32_t>(ports.size()), &n, ports.data()),
            SH_OK);
  ports.resize(n);

  auto check = [&](const fakegd::Arr* a, const char* path) {
    SCOPED_TRACE(path);
    ASSERT_EQ(a->items.size(), ports.size());
    for (size_t k = 0; k < ports.size(); ++k) {
      const Var& e = a->items[k];
      ASSERT_EQ(e.type, GDEXTENSION_VARIANT_TYPE_DICTIONARY);
      auto* d = static_cast<const fakegd::Dict*>(e.p);
      auto text = [&](const char* key) {
        const Var* v = fakegd::dict_find(d, std::string(key));
        EXPECT_NE(v, nullptr) << key;
        return v ? *static_cast<std::string*>(v->p) : std::string("?");
      };
      auto num = [&](const char* key) {
        const Var* v = fakegd::dict_find(d, std::string(key));
        EXPECT_NE(v, nullptr) << key;
        return v ? (v->type == GDEXTENSION_VARIANT_TYPE_BOOL ? int64_t{v->b} : v->i) : -1;
      };
      EXPECT_EQ(text("path"), ports[k].path);
      EXPECT_EQ(text("description"), ports[k].description);
      EXPECT_EQ(text("serial_number"), ports[k].serial_number);
      EXPECT_EQ(num("usb_vid"), ports[k].usb_vid);
      EXPECT_EQ(num("usb_pid"), ports[k].usb_pid);
      EXPECT_EQ(num("is_usb"), (ports[k].flags & SH_SERIAL_PORT_USB) ? 1 : 0);
      EXPECT_EQ(num("is_yost"), (ports[k].flags & SH_SERIAL_PORT_YOST) ? 1 : 0);
      EXPECT_EQ(num("is_yost_v3"), (ports[k].flags & SH_SERIAL_PORT_YOST_V3) ? 1 : 0);
    }
  };
  Var r = call(i, "enumerate_serial_ports", {});
  ASSERT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_ARRAY);
  check(static_cast<fakegd::Arr*>(r.p), "call");
  fakegd::var_free(&r);

  alignas(8) unsigned char slot[8];
  fakegd::array_new(slot);  // a live Array, as the engine hands a ptrcall return
  const auto& m = method("enumerate_serial_ports");
  m.info.ptrcall_func(m.info.method_userdata, i.inst, nullptr,
                      static_cast<GDExtensionTypePtr>(static_cast<void*>(slot)));
  check(fakegd::array_of(slot), "ptrcall");
  fakegd::array_free(slot);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
  std::printf("%zu serial ports\n", ports.size());
  destroy(i);
}

TEST_F(GodotHost, EventsBecomeSignalsOncePerFrame) {
  Instance i = create();
  int64_t id = -1;
  ptr_string_arg(i, "add_source", "sim:?motion=flex&realtime=0&duration_s=12", &id);
  ASSERT_GE(id, 0) << (engine.errors.empty() ? "" : engine.errors.back());
  ASSERT_TRUE(ptr_bool(i, "start"));
  // Frames: each NOTIFICATION_PROCESS drains the queue.
  bool finished = false;
  for (int n = 0; n < 6000 && !finished; ++n) {
    notify(i, 17);
    for (auto& e : engine.emitted) finished |= e.signal == "source_finished";
    if (!finished) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(finished);
  int began = 0, ended = 0, connected = 0;
  for (auto& e : engine.emitted) {
    if (e.signal == "flex_began") {
      ++began;
      EXPECT_EQ(e.args[0], SH_HAND_RIGHT);
      EXPECT_GT(e.args[1], 1.0);
    }
    if (e.signal == "flex_ended") {
      ++ended;
      EXPECT_LT(e.args[1], 0.7);
    }
    if (e.signal == "source_connected") {
      ++connected;
      EXPECT_EQ(e.args[0], static_cast<double>(id));
    }
  }
  EXPECT_GE(began, 2);  // a flex every 4 s after 2 s still, 12 s long
  EXPECT_GE(ended, 2);
  EXPECT_EQ(connected, 1);
  EXPECT_TRUE(ptr_bool(i, "stop"));
  destroy(i);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
}

TEST_F(GodotHost, ErrorsReachGodotWithTheNativeMessage) {
  Instance i = create();
  // A bad URI: -1 and the library's own message in Godot's error output.
  sh_tracker* t = steadyhand::testing::make_tracker();
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=nope", nullptr), SH_ERROR_URI);
  std::string native = sh_get_last_error_message();
  sh_tracker_destroy(t);
  ASSERT_FALSE(native.empty());
  int64_t id = 0;
  ptr_string_arg(i, "add_source", "sim:?motion=nope", &id);
  EXPECT_EQ(id, -1);
  ASSERT_EQ(engine.errors.size(), 1u);
  EXPECT_NE(engine.errors[0].find(native), std::string::npos) << engine.errors[0];
  EXPECT_NE(engine.errors[0].find("SH_ERROR_URI"), std::string::npos) << engine.errors[0];

  // Out-of-range arguments: an error, an identity transform, no crash.
  engine.errors.clear();
  auto x = ptr_transform(i, 5, 0);
  EXPECT_EQ(x, (std::array<float, 12>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(engine.errors.size(), 1u);
  engine.errors.clear();
  ptr_transform(i, SH_HAND_RIGHT, 26);
  EXPECT_TRUE(contains(engine.errors, "SH_ERROR_INVALID_ARGUMENT"));

  // Starting with no sources says why.
  engine.errors.clear();
  EXPECT_FALSE(ptr_bool(i, "start"));
  EXPECT_TRUE(contains(engine.errors, "no sources"));
  // Calibrating a stopped tracker: the library's state error.
  engine.errors.clear();
  EXPECT_FALSE(ptr_bool(i, "calibrate", {SH_HAND_RIGHT}));
  EXPECT_TRUE(contains(engine.errors, "SH_ERROR_INVALID_STATE"));

  // Dynamic calls with wrong types or counts fill CallError, as the engine expects.
  GDExtensionCallError err;
  Var s;
  fakegd::var_string(&s, "right");
  Var r = call(i, "get_segment_pose", {vint(1), s}, &err);
  EXPECT_EQ(err.error, GDEXTENSION_CALL_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(err.argument, 1);
  EXPECT_EQ(err.expected, GDEXTENSION_VARIANT_TYPE_INT);
  fakegd::var_free(&r);
  r = call(i, "get_segment_pose", {vint(1)}, &err);
  EXPECT_EQ(err.error, GDEXTENSION_CALL_ERROR_TOO_FEW_ARGUMENTS);
  EXPECT_EQ(err.expected, 2);
  fakegd::var_free(&r);
  r = call(i, "start", {vint(1)}, &err);
  EXPECT_EQ(err.error, GDEXTENSION_CALL_ERROR_TOO_MANY_ARGUMENTS);
  fakegd::var_free(&r);
  // A String argument through call() arrives intact.
  Var u;
  fakegd::var_string(&u, "sim:?motion=static");
  r = call(i, "add_source", {u});
  EXPECT_EQ(r.type, GDEXTENSION_VARIANT_TYPE_INT);
  EXPECT_GE(r.i, 0);
  fakegd::var_free(&r);
  r = call(i, "get_version", {});
  EXPECT_EQ(*static_cast<std::string*>(r.p), sh_get_version_string());
  fakegd::var_free(&r);
  destroy(i);
}

// --- XR hand trackers ---------------------------------------------------------------------

void ptr_set_bool(Instance& i, const std::string& m, bool b) {
  uint8_t x = b ? 1 : 0;
  GDExtensionConstTypePtr a[1] = {static_cast<GDExtensionConstTypePtr>(static_cast<void*>(&x))};
  method(m).info.ptrcall_func(method(m).info.method_userdata, i.inst, a, nullptr);
}
void set_string(Instance& i, const std::string& m, const std::string& s) {
  unsigned char unused[8];
  ptr_string_arg(i, m, s, unused);
}
void frame(Instance& i) { notify(i, 17); }  // NOTIFICATION_PROCESS

/// Runs frames until the instance's first source has finished (simulated time: fast).
void run_until_finished(Instance& i) {
  int64_t id = ptr_int(i, "get_source_id", {0});
  int64_t state = -1;
  for (int n = 0; n < 6000 && state != SH_SOURCE_FINISHED; ++n) {
    frame(i);
    Var r = call(i, "get_source_status", {vint(id)});
    const Var* st = fakegd::dict_find(static_cast<fakegd::Dict*>(r.p), std::string("state"));
    state = st ? st->i : -1;
    fakegd::var_free(&r);
    if (state != SH_SOURCE_FINISHED) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(state, SH_SOURCE_FINISHED);
}

/// The registered tracker of `name`, which must be one the extension made.
fakegd::Object* registered(const std::string& name) {
  auto it = engine.xr_trackers.find(name);
  return it == engine.xr_trackers.end() ? nullptr : it->second;
}

/// steadyhand flags -> XRHandTracker.HandJointFlags, written out from the two tables.
int64_t expected_godot_flags(int64_t f) {
  const bool stale = f & SH_POSE_STALE;
  return ((f & SH_POSE_ORIENTATION_VALID) ? 1 : 0) |              // ORIENTATION_VALID
         ((f & SH_POSE_ORIENTATION_TRACKED) && !stale ? 2 : 0) |  // ORIENTATION_TRACKED
         ((f & SH_POSE_POSITION_VALID) ? 4 : 0) |                 // POSITION_VALID
         ((f & SH_POSE_POSITION_TRACKED) && !stale ? 8 : 0);      // POSITION_TRACKED
}

/// The node's get_hand_pose Dictionary, as the test's own value (caller frees the slot).
fakegd::Dict* hand_pose(Instance& i, int64_t hand, unsigned char* slot) {
  *reinterpret_cast<fakegd::Dict**>(slot) = new fakegd::Dict;
  GDExtensionConstTypePtr a[1] = {static_cast<GDExtensionConstTypePtr>(static_cast<void*>(&hand))};
  const auto& m = method("get_hand_pose");
  m.info.ptrcall_func(m.info.method_userdata, i.inst, a,
                      static_cast<GDExtensionTypePtr>(static_cast<void*>(slot)));
  return fakegd::dict_of(slot);
}

const std::string kBothHands = "sim:?hands=both&motion=demo&realtime=0&duration_s=2&seed=3";

TEST_F(GodotHost, XrHandTrackersAreOffByDefault) {
  Instance i = create();
  EXPECT_FALSE(ptr_bool(i, "get_publish_xr_hand_trackers"));
  EXPECT_EQ(ptr_string_ret(i, "get_xr_left_hand_tracker_name"), "/user/steadyhand/left");
  EXPECT_EQ(ptr_string_ret(i, "get_xr_right_hand_tracker_name"), "/user/steadyhand/right");
  set_string(i, "set_sources", kBothHands);
  notify(i, 10);
  run_until_finished(i);
  frame(i);
  EXPECT_TRUE(engine.xr_calls.empty());
  EXPECT_TRUE(engine.bind_lookups.empty());
  EXPECT_TRUE(engine.xr_objects.empty());
  notify(i, 11);
  destroy(i);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
}

TEST_F(GodotHost, XrHandTrackersPublishBothHandsEveryFrameFromOneSnapshot) {
  Instance i = create();
  set_string(i, "set_sources", kBothHands);
  ptr_set_bool(i, "set_publish_xr_hand_trackers", true);
  EXPECT_TRUE(ptr_bool(i, "get_publish_xr_hand_trackers"));
  EXPECT_TRUE(engine.xr_calls.empty());  // nothing before a frame in the tree
  notify(i, 10);
  ASSERT_EQ(i.obj->set_process_calls, std::vector<bool>{true});
  run_until_finished(i);
  ASSERT_TRUE(engine.errors.empty()) << engine.errors[0];

  // Every pinned bind was found (a wrong hash would have been refused).
  ASSERT_FALSE(engine.bind_lookups.empty());
  for (auto& l : engine.bind_lookups) EXPECT_TRUE(l.found) << l.cls << "." << l.method;

  fakegd::Object* left = registered("/user/steadyhand/left");
  fakegd::Object* right = registered("/user/steadyhand/right");
  ASSERT_NE(left, nullptr);
  ASSERT_NE(right, nullptr);
  EXPECT_EQ(engine.xr_trackers.size(), 2u);
  EXPECT_EQ(engine.calls("add_tracker").size(), 2u);  // once, not per frame
  EXPECT_EQ(engine.calls("get_tracker").size(), 2u);  // the name checks
  for (const auto& [o, hand] : {std::pair<fakegd::Object*, int64_t>{left, 1}, {right, 2}}) {
    EXPECT_EQ(o->class_name, "XRHandTracker");
    EXPECT_EQ(o->tracker_hand, hand);       // TRACKER_HAND_LEFT / RIGHT
    EXPECT_EQ(o->hand_tracking_source, 1);  // HAND_TRACKING_SOURCE_UNOBSTRUCTED
    EXPECT_EQ(o->refcount, 2);              // ours and XRServer's
    auto names = engine.calls("set_tracker_name", o);
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(names[0]->args[0].kind, fakegd::XrValue::STRING_NAME);
    EXPECT_EQ(engine.calls("init_ref", o).size(), 1u);
  }
  EXPECT_EQ(engine.calls("add_tracker")[0]->args[0].o, left);

  // One frame on the finished (frozen) source: what it writes, per hand.
  engine.xr_calls.clear();
  frame(i);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
  EXPECT_TRUE(engine.calls("add_tracker").empty());
  for (int64_t hand : {SH_HAND_LEFT, SH_HAND_RIGHT}) {
    SCOPED_TRACE(hand == SH_HAND_LEFT ? "left" : "right");
    fakegd::Object* o = hand == SH_HAND_LEFT ? left : right;
    auto xforms = engine.calls("set_hand_joint_transform", o);
    auto flags = engine.calls("set_hand_joint_flags", o);
    auto has_data = engine.calls("set_has_tracking_data", o);
    auto pose = engine.calls("set_pose", o);
    ASSERT_EQ(xforms.size(), 26u);
    ASSERT_EQ(flags.size(), 26u);
    ASSERT_EQ(has_data.size(), 1u);
    EXPECT_TRUE(has_data[0]->args[0].b);
    ASSERT_EQ(pose.size(), 1u);
    EXPECT_EQ(pose[0]->args[0].s, "default");

    alignas(8) unsigned char slot[8];
    fakegd::Dict* d = hand_pose(i, hand, slot);
    for (int j = 0; j < 26; ++j) {
      std::string what = sh_segment_name(static_cast<sh_segment>(j));
      EXPECT_EQ(xforms[static_cast<size_t>(j)]->args[0].i, j) << what;
      EXPECT_EQ(flags[static_cast<size_t>(j)]->args[0].i, j) << what;
      const Var* hv = fakegd::dict_find(d, static_cast<int64_t>(j));
      ASSERT_NE(hv, nullptr);
      const auto& t = *static_cast<std::array<float, 12>*>(hv->p);  // the node's own read
      const auto& x = xforms[static_cast<size_t>(j)]->args[1].xform;
      // XRHandTracker axes (Godot's humanoid bones): X = -X, Y = -Z (along the bone toward
      // the tip), Z = -Y (out of the palm); the same origin.
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(x[r * 3 + 0], -t[r * 3 + 0], 1e-5) << what;
        EXPECT_NEAR(x[r * 3 + 1], -t[r * 3 + 2], 1e-5) << what;
        EXPECT_NEAR(x[r * 3 + 2], -t[r * 3 + 1], 1e-5) << what;
        EXPECT_NEAR(x[9 + r], t[9 + r], 1e-5) << what;
      }
      EXPECT_EQ(o->joint_transforms[static_cast<size_t>(j)], x);
      int64_t ours = ptr_int(i, "get_segment_flags", {hand, j});
      EXPECT_EQ(flags[static_cast<size_t>(j)]->args[1].i, expected_godot_flags(ours)) << what;
      EXPECT_NE(ours & SH_POSE_ORIENTATION_VALID, 0) << what;
    }
    EXPECT_EQ(pose[0]->args[1].xform, xforms[0]->args[1].xform);  // the palm
    fakegd::dict_free(slot);
    EXPECT_TRUE(o->has_tracking_data);
  }
  // The hands are apart (the comparison was not trivially true).
  EXPECT_GT(std::fabs(left->joint_transforms[0][9] - right->joint_transforms[0][9]), 0.1f);

  // Every frame writes again, only writes.
  engine.xr_calls.clear();
  frame(i);
  EXPECT_EQ(engine.calls("set_hand_joint_transform").size(), 52u);
  EXPECT_EQ(engine.calls("set_hand_joint_flags").size(), 52u);
  EXPECT_EQ(engine.calls("set_has_tracking_data").size(), 2u);
  EXPECT_EQ(engine.calls("add_tracker").size() + engine.calls("remove_tracker").size(), 0u);

  // (3) Leaving the tree removes both and releases them.
  engine.xr_calls.clear();
  notify(i, 11);
  EXPECT_EQ(engine.calls("remove_tracker").size(), 2u);
  EXPECT_TRUE(engine.xr_trackers.empty());
  EXPECT_EQ(engine.xr_destroyed, 2);
  EXPECT_TRUE(left->destroyed && right->destroyed);
  EXPECT_EQ(left->refcount, 0);
  frame(i);  // a late frame publishes nothing
  EXPECT_EQ(engine.calls("add_tracker").size(), 0u);
  destroy(i);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
}

TEST_F(GodotHost, XrHandTrackerWithoutDataSaysSo) {
  // Publishing with no source running: trackers exist, have no tracking data, no pose. The
  // property is set after entering the tree (as a script's _ready() would).
  Instance i = create();
  ptr_set_bool(i, "set_autostart", false);
  notify(i, 10);
  EXPECT_TRUE(i.obj->set_process_calls.empty());
  ptr_set_bool(i, "set_publish_xr_hand_trackers", true);
  ASSERT_EQ(i.obj->set_process_calls, std::vector<bool>{true});
  frame(i);
  fakegd::Object* left = registered("/user/steadyhand/left");
  ASSERT_NE(left, nullptr);
  EXPECT_FALSE(left->has_tracking_data);
  EXPECT_EQ(engine.calls("invalidate_pose", left).size(), 1u);
  EXPECT_EQ(engine.calls("set_pose", left).size(), 0u);
  for (int64_t f : left->joint_flags) EXPECT_EQ(f, 0);
  notify(i, 11);
  EXPECT_TRUE(engine.xr_trackers.empty());
  destroy(i);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
}

TEST_F(GodotHost, XrHandTrackerNameTakenIsReportedNotReplaced) {
  fakegd::Object* foreign = engine.add_foreign_tracker("/user/steadyhand/left");
  Instance i = create();
  set_string(i, "set_sources", kBothHands);
  ptr_set_bool(i, "set_publish_xr_hand_trackers", true);
  notify(i, 10);
  for (int n = 0; n < 3; ++n) frame(i);
  ASSERT_EQ(engine.errors.size(), 1u);  // once, not per frame
  EXPECT_TRUE(contains(engine.errors, "already has a tracker named \"/user/steadyhand/left\""))
      << engine.errors[0];
  EXPECT_EQ(registered("/user/steadyhand/left"), foreign);
  EXPECT_EQ(engine.xr_replaced, 0);
  EXPECT_EQ(foreign->refcount, 1);  // get_tracker's reference was given back
  EXPECT_EQ(engine.xr_destroyed, 0);
  // Only the reference get_tracker handed out was dropped again; nothing was written to it.
  for (auto& c : engine.xr_calls)
    if (c.self == foreign && c.method != "unreference")
      ADD_FAILURE() << "the foreign tracker got " << c.method;
  EXPECT_EQ(engine.calls("unreference", foreign).size(), 1u);  // one name check, not per frame
  ASSERT_NE(registered("/user/steadyhand/right"), nullptr);    // the other hand is published
  EXPECT_EQ(engine.calls("add_tracker").size(), 1u);

  // Another name for the left hand: published at the next frame.
  set_string(i, "set_xr_left_hand_tracker_name", "/user/steadyhand/left2");
  frame(i);
  ASSERT_NE(registered("/user/steadyhand/left2"), nullptr);
  EXPECT_EQ(registered("/user/steadyhand/left"), foreign);
  notify(i, 11);
  EXPECT_EQ(engine.xr_trackers.size(), 1u);  // only the foreign one is left
  EXPECT_EQ(registered("/user/steadyhand/left"), foreign);
  EXPECT_EQ(foreign->refcount, 1);
  destroy(i);
  EXPECT_EQ(engine.errors.size(), 1u);
}

TEST_F(GodotHost, XrHandTrackersCustomNames) {
  Instance i = create();
  set_string(i, "set_sources", kBothHands);
  // Through the call path, with a StringName as GDScript may pass it.
  Var n;
  fakegd::var_string(&n, "/user/glove/left");
  n.type = GDEXTENSION_VARIANT_TYPE_STRING_NAME;
  Var r = call(i, "set_xr_left_hand_tracker_name", {n});
  fakegd::var_free(&r);
  set_string(i, "set_xr_right_hand_tracker_name", "/user/glove/right");
  EXPECT_EQ(ptr_string_ret(i, "get_xr_left_hand_tracker_name"), "/user/glove/left");
  Var on;
  fakegd::var_bool(&on, true);
  r = call(i, "set_publish_xr_hand_trackers", {on});
  fakegd::var_free(&r);
  notify(i, 10);
  frame(i);
  fakegd::Object* left = registered("/user/glove/left");
  fakegd::Object* right = registered("/user/glove/right");
  ASSERT_NE(left, nullptr);
  ASSERT_NE(right, nullptr);
  EXPECT_EQ(engine.xr_trackers.size(), 2u);
  EXPECT_EQ(left->tracker_hand, 1);
  EXPECT_EQ(right->tracker_hand, 2);

  // Renamed while published: the old one is removed and freed, the new one added.
  set_string(i, "set_xr_right_hand_tracker_name", "/user/glove/right2");
  frame(i);
  EXPECT_EQ(registered("/user/glove/right"), nullptr);
  EXPECT_TRUE(right->destroyed);
  ASSERT_NE(registered("/user/glove/right2"), nullptr);
  EXPECT_EQ(registered("/user/glove/left"), left);

  // Turned off while in the tree: both withdrawn at the next frame.
  ptr_set_bool(i, "set_publish_xr_hand_trackers", false);
  frame(i);
  EXPECT_TRUE(engine.xr_trackers.empty());
  EXPECT_TRUE(left->destroyed);
  notify(i, 11);
  destroy(i);
  EXPECT_TRUE(engine.errors.empty()) << engine.errors[0];
}

TEST_F(GodotHost, XrHandTrackerClassMissingIsReportedOnce) {
  engine.xr_hand_tracker_class = false;  // an engine without XRHandTracker
  Instance i = create();
  set_string(i, "set_sources", kBothHands);
  ptr_set_bool(i, "set_publish_xr_hand_trackers", true);
  notify(i, 10);
  run_until_finished(i);
  for (int n = 0; n < 3; ++n) frame(i);
  ASSERT_EQ(engine.errors.size(), 1u) << engine.errors[0];
  EXPECT_TRUE(contains(engine.errors, "XR hand trackers are unavailable"));
  EXPECT_TRUE(contains(engine.errors, "XRHandTracker.set_hand_joint_transform"));
  EXPECT_TRUE(engine.xr_calls.empty());
  EXPECT_TRUE(engine.xr_trackers.empty());
  // The node still works.
  EXPECT_TRUE(ptr_bool(i, "is_running") || ptr_int(i, "get_source_count") == 1);
  EXPECT_NE(
      ptr_int(i, "get_segment_flags", {SH_HAND_LEFT, SH_SEGMENT_PALM}) & SH_POSE_ORIENTATION_VALID,
      0);
  notify(i, 11);
  destroy(i);
  EXPECT_EQ(engine.errors.size(), 1u);
}

TEST(GodotVersions, Godot42ReportsXrHandTrackersUnavailableOnce) {
  Loaded l = load(2);
  ASSERT_TRUE(l.ok);
  init_levels(l, 2);
  Instance i = create();
  set_string(i, "set_sources", kBothHands);
  ptr_set_bool(i, "set_publish_xr_hand_trackers", true);
  notify(i, 10);
  run_until_finished(i);
  for (int n = 0; n < 3; ++n) frame(i);
  ASSERT_EQ(engine.errors.size(), 1u) << engine.errors[0];
  EXPECT_TRUE(contains(engine.errors, "from Godot 4.3 on")) << engine.errors[0];
  EXPECT_TRUE(engine.bind_lookups.empty());  // nothing of the 4.3 API asked for
  EXPECT_TRUE(engine.xr_calls.empty());
  EXPECT_TRUE(engine.unknown_names.empty()) << engine.unknown_names[0];
  EXPECT_NE(
      ptr_int(i, "get_segment_flags", {SH_HAND_RIGHT, SH_SEGMENT_PALM}) & SH_POSE_ORIENTATION_VALID,
      0);
  notify(i, 11);
  destroy(i);
  deinit_levels(l, 2);
}

TEST(GodotVersions, Godot42GetsNothingNewerAndNoEditorHelp) {
  Loaded l = load(2);
  ASSERT_TRUE(l.ok);
  init_levels(l, 3);  // an editor binary also runs the EDITOR level
  EXPECT_EQ(engine.registered, 1);
  EXPECT_TRUE(engine.unknown_names.empty()) << engine.unknown_names[0];
  EXPECT_TRUE(engine.doc_xml.empty());
  deinit_levels(l, 3);
  EXPECT_EQ(engine.unregistered, 1);
}

TEST(GodotVersions, Godot41IsRefusedWithAMessage) {
  Loaded l = load(1);
  EXPECT_FALSE(l.ok);
  EXPECT_TRUE(contains(engine.errors, "4.2"));
  // It asked only for 4.1 functions before giving up.
  EXPECT_TRUE(engine.unknown_names.empty()) << engine.unknown_names[0];
  unload_library(l.handle);
}

TEST(GodotVersions, Godot43EditorLoadsAClassReferenceOfTheRegisteredSurface) {
  Loaded l = load(3);
  ASSERT_TRUE(l.ok);
  init_levels(l, 3);
  EXPECT_TRUE(engine.unknown_names.empty()) << engine.unknown_names[0];
  const std::string& xml = engine.doc_xml;
  ASSERT_NE(xml.find("<class name=\"SteadyhandTracker\" inherits=\"Node\""), std::string::npos);
  for (auto& [name, m] : engine.methods) {
    bool accessor = false;
    for (auto& [p, prop] : engine.properties)
      accessor |= prop.setter == name || prop.getter == name;
    std::string tag = accessor ? "=\"" + name + "\"" : "<method name=\"" + name + "\"";
    EXPECT_NE(xml.find(tag), std::string::npos) << "undocumented method " << name;
  }
  for (auto& [name, p] : engine.properties)
    EXPECT_NE(xml.find("<member name=\"" + name + "\""), std::string::npos) << name;
  for (auto& [name, s] : engine.signals)
    EXPECT_NE(xml.find("<signal name=\"" + name + "\""), std::string::npos) << name;
  for (auto& [name, c] : engine.constants)
    EXPECT_NE(xml.find("<constant name=\"" + name + "\" value=\"" + std::to_string(c.value) + "\""),
              std::string::npos)
        << name;
  deinit_levels(l, 3);
}

TEST(GodotAbi, LibraryStructSizesMatchTheTable) {
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_POSE), 48u);
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_HAND_POSE), 1264u);
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_EVENT), 40u);
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_SOURCE_STATUS), 736u);
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_TRACKER_DESC), 40u);
}

}  // namespace
