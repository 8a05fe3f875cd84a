// A fake Godot engine for testing the steadyhand GDExtension without Godot: it serves the
// interface functions the extension asks for, with engine values of its own making (String and
// StringName slots hold a heap std::string; a Variant is 24 bytes, type tag first; Transform3D,
// Dictionary and Array are heap-boxed; Dictionaries and Arrays are reference-counted like the
// engine's; Array.append is served through variant_call), and
// records what the extension registers, prints and emits.
//
// It also plays Godot 4.3's XR classes as far as the extension uses them: an XRServer
// singleton holding trackers by name, XRHandTracker objects (reference-counted), and a class
// database that hands out a method bind only for the right (class, method, hash) triple. The
// hashes are the engine's, written here from extension_api.json independently of the
// extension's pinned ones (check_xr_hashes.py checks both against the file). Every ptrcall on
// those binds is recorded with its decoded arguments.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gdextension_interface.h>

namespace fakegd {

struct Var {  // the 24-byte Variant slot
  int32_t type;
  int32_t pad;
  union {
    uint8_t b;
    int64_t i;
    double f;
    void* p;
  };
  void* p2;
};
static_assert(sizeof(Var) == 24, "Variant slot");

struct Dict {
  int refs = 1;
  std::deque<std::pair<Var, Var>> entries;
};

struct Arr {  // an Array: reference-counted like the engine's
  int refs = 1;
  std::vector<Var> items;
};

struct Object {
  std::string class_name;
  std::string instance_class;
  GDExtensionClassInstancePtr instance = nullptr;
  std::vector<bool> set_process_calls;
  // RefCounted and XRHandTracker state (XR objects only).
  int refcount = 0;
  bool ref_initialized = false;
  bool destroyed = false;
  std::string tracker_name;
  int64_t tracker_hand = 0;
  int64_t hand_tracking_source = 0;
  bool has_tracking_data = false;
  std::array<std::array<float, 12>, 26> joint_transforms{};
  std::array<int64_t, 26> joint_flags{};
  bool has_default_pose = false;
  std::array<float, 12> default_pose{};
  int64_t default_pose_confidence = 0;

  static Object named(const char* cls) {
    Object o;
    o.class_name = cls;
    return o;
  }
};

/// A decoded ptrcall argument of an XR method.
struct XrValue {
  enum Kind { OBJECT, STRING_NAME, INT, BOOL, REAL, TRANSFORM3D, VECTOR3 } kind = INT;
  Object* o = nullptr;
  std::string s;
  int64_t i = 0;
  bool b = false;
  double f = 0.0;
  std::array<float, 12> xform{};
  std::array<float, 3> v3{};
};

struct XrCall {
  std::string cls, method;  // the class that declares the method
  int64_t hash = 0;
  Object* self = nullptr;
  std::vector<XrValue> args;
};

struct BindLookup {
  std::string cls, method;
  int64_t hash = 0;
  bool found = false;
};

struct Method {
  std::string name;
  GDExtensionClassMethodInfo info;
  std::vector<GDExtensionVariantType> arg_types;
  std::vector<std::string> arg_names;
  GDExtensionVariantType return_type;
};

struct Emitted {
  std::string signal;
  std::vector<double> args;  // numbers only (our signals carry ints and floats)
};

struct Engine {
  uint32_t minor = 3;
  bool editor_hint = false;
  std::vector<std::string> unknown_names;
  std::vector<std::string> asked_names;
  std::vector<std::string> errors, warnings;
  // registration
  std::string class_name, parent_name;
  GDExtensionClassCreationInfo2 creation{};
  int registered = 0, unregistered = 0;
  std::map<std::string, Method> methods;
  struct Prop {
    GDExtensionVariantType type;
    uint32_t hint;
    uint32_t usage;
    std::string setter, getter;
  };
  std::map<std::string, Prop> properties;
  struct Const {
    std::string enum_name;
    int64_t value;
    bool bitfield;
  };
  std::map<std::string, Const> constants;
  std::map<std::string, std::vector<std::pair<std::string, GDExtensionVariantType>>> signals;
  std::string doc_xml;
  std::vector<Emitted> emitted;
  Object engine_singleton = Object::named("Engine");
  // XR (4.3+)
  bool xr_hand_tracker_class = true;  // false: an engine without XRHandTracker
  Object xr_server = Object::named("XRServer");
  std::map<std::string, Object*> xr_trackers;       // XRServer's trackers by name
  std::vector<std::unique_ptr<Object>> xr_objects;  // every XR object made, freed ones too
  std::vector<XrCall> xr_calls;
  std::vector<BindLookup> bind_lookups;
  int xr_replaced = 0;   // add_tracker calls that replaced another object of the same name
  int xr_destroyed = 0;  // object_destroy calls on XR objects

  void reset();
  /// A tracker someone else (an OpenXR runtime, another node) registered under `name`.
  Object* add_foreign_tracker(const std::string& name);
  /// The recorded calls of one method, optionally on one object only.
  std::vector<const XrCall*> calls(const std::string& method, const Object* self = nullptr) const;
};

extern Engine engine;

GDExtensionInterfaceFunctionPtr get_proc_address(const char* name);

// Host-side helpers to make and read engine values.
void string_new(void* slot, const std::string& s);
std::string string_get(const void* slot);
void string_free(void* slot);
void var_nil(Var* v);
void var_int(Var* v, int64_t i);
void var_float(Var* v, double f);
void var_bool(Var* v, bool b);
void var_string(Var* v, const std::string& s);
void var_free(Var* v);
Dict* dict_of(const void* slot);  // the Dict behind a Dictionary slot
void dict_free(void* slot);
const Var* dict_find(const Dict* d, int64_t key);
const Var* dict_find(const Dict* d, const std::string& key);
Arr* array_of(const void* slot);  // the Arr behind an Array slot
void array_new(void* slot);       // a live empty Array, as the engine hands a ptrcall return
void array_free(void* slot);

}  // namespace fakegd
