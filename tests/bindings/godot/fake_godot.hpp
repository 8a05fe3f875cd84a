// A fake Godot engine for testing the steadyhand GDExtension without Godot: it serves the
// interface functions the extension asks for, with engine values of its own making (String and
// StringName slots hold a heap std::string; a Variant is 24 bytes, type tag first; Transform3D
// and Dictionary are heap-boxed; Dictionaries are reference-counted like the engine's), and
// records what the extension registers, prints and emits.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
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

struct Object {
  std::string class_name;
  std::string instance_class;
  GDExtensionClassInstancePtr instance = nullptr;
  std::vector<bool> set_process_calls;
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
  Object engine_singleton{"Engine", "", nullptr, {}};

  void reset();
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

}  // namespace fakegd
