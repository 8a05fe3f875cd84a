// steadyhand Godot 4 extension: the engine side of the boundary.
// SPDX-License-Identifier: MIT
//
// Every Godot interface function the extension uses is looked up once, in the entry function,
// into `gd` (the names are listed in godot_glue.cpp, each with the version that introduced it).
// The small RAII helpers below own engine values (StringName, String, Variant, Dictionary)
// and release them with the engine's own destructors. Only this file and godot_glue.cpp know
// how engine values are built; the tracker class works with plain C++ values.
#pragma once

#include <cstdint>
#include <string>

#include <gdextension_interface.h>

#include "steadyhand/steadyhand.h"

namespace shgd {

/// The header gives every kind of engine pointer its own opaque type in C++; the engine value
/// slots below are raw storage, so this converts between them (and to the typed value
/// pointers of ptrcall) explicitly in one place.
struct P {
  void* p;
  template <typename T>
  P(T* x) : p(const_cast<void*>(static_cast<const void*>(x))) {}  // NOLINT: implicit by design
  template <typename T>
  operator T*() const {  // NOLINT
    return reinterpret_cast<T*>(p);
  }
};

// Builtin sizes of official (single-precision) 64-bit builds. Opaque slots are kept as raw
// storage of exactly the engine's size.
constexpr size_t kStringSize = 8;
constexpr size_t kStringNameSize = 8;
constexpr size_t kVariantSize = 24;
constexpr size_t kDictionarySize = 8;
constexpr size_t kArraySize = 8;

struct Interface {
  uint32_t major = 0, minor = 0, patch = 0;
  GDExtensionClassLibraryPtr library = nullptr;

  GDExtensionInterfaceGetGodotVersion get_godot_version = nullptr;
  GDExtensionInterfacePrintError print_error = nullptr;
  GDExtensionInterfacePrintWarning print_warning = nullptr;
  GDExtensionInterfaceStringNewWithUtf8CharsAndLen string_new_with_utf8_chars_and_len = nullptr;
  GDExtensionInterfaceStringToUtf8Chars string_to_utf8_chars = nullptr;
  GDExtensionInterfaceStringNameNewWithLatin1Chars string_name_new_with_latin1_chars = nullptr;
  GDExtensionInterfaceVariantGetPtrConstructor variant_get_ptr_constructor = nullptr;
  GDExtensionInterfaceVariantGetPtrDestructor variant_get_ptr_destructor = nullptr;
  GDExtensionInterfaceGetVariantFromTypeConstructor get_variant_from_type_constructor = nullptr;
  GDExtensionInterfaceGetVariantToTypeConstructor get_variant_to_type_constructor = nullptr;
  GDExtensionInterfaceVariantGetType variant_get_type = nullptr;
  GDExtensionInterfaceVariantNewNil variant_new_nil = nullptr;
  GDExtensionInterfaceVariantDestroy variant_destroy = nullptr;
  GDExtensionInterfaceVariantCall variant_call = nullptr;
  GDExtensionInterfaceDictionaryOperatorIndex dictionary_operator_index = nullptr;
  GDExtensionInterfaceClassdbConstructObject classdb_construct_object = nullptr;
  GDExtensionInterfaceObjectSetInstance object_set_instance = nullptr;
  GDExtensionInterfaceGlobalGetSingleton global_get_singleton = nullptr;
  GDExtensionInterfaceClassdbGetMethodBind classdb_get_method_bind = nullptr;
  GDExtensionInterfaceObjectMethodBindPtrcall object_method_bind_ptrcall = nullptr;
  GDExtensionInterfaceObjectDestroy object_destroy = nullptr;
  GDExtensionInterfaceClassdbRegisterExtensionClass2 classdb_register_extension_class2 = nullptr;
  GDExtensionInterfaceClassdbRegisterExtensionClassMethod classdb_register_extension_class_method =
      nullptr;
  GDExtensionInterfaceClassdbRegisterExtensionClassIntegerConstant
      classdb_register_extension_class_integer_constant = nullptr;
  GDExtensionInterfaceClassdbRegisterExtensionClassProperty
      classdb_register_extension_class_property = nullptr;
  GDExtensionInterfaceClassdbRegisterExtensionClassSignal classdb_register_extension_class_signal =
      nullptr;
  GDExtensionInterfaceClassdbUnregisterExtensionClass classdb_unregister_extension_class = nullptr;
  // 4.3+, looked up only when the engine is 4.3 or newer and only at the EDITOR level.
  GDExtensionsInterfaceEditorHelpLoadXmlFromUtf8CharsAndLen editor_help_load_xml = nullptr;

  // Constructors / destructors / converters fetched once after the functions above.
  GDExtensionPtrConstructor string_empty = nullptr;
  GDExtensionPtrDestructor string_destroy = nullptr;
  GDExtensionPtrConstructor string_name_empty = nullptr;
  GDExtensionPtrDestructor string_name_destroy = nullptr;
  GDExtensionPtrConstructor dictionary_empty = nullptr;
  GDExtensionPtrConstructor dictionary_copy = nullptr;
  GDExtensionPtrDestructor dictionary_destroy = nullptr;
  GDExtensionPtrConstructor array_empty = nullptr;
  GDExtensionPtrConstructor array_copy = nullptr;
  GDExtensionPtrDestructor array_destroy = nullptr;
  GDExtensionVariantFromTypeConstructorFunc from_bool = nullptr, from_int = nullptr,
                                            from_float = nullptr, from_string = nullptr,
                                            from_string_name = nullptr, from_transform = nullptr,
                                            from_dictionary = nullptr, from_object = nullptr,
                                            from_array = nullptr;
  GDExtensionTypeFromVariantConstructorFunc to_bool = nullptr, to_int = nullptr, to_float = nullptr,
                                            to_string = nullptr;
};

extern Interface gd;

/// Looks up every function the extension needs from `get_proc_address`. Returns false (after
/// printing what is missing through the engine when possible) if the engine is older than 4.2
/// or a function is absent.
bool load_interface(GDExtensionInterfaceGetProcAddress get_proc_address,
                    GDExtensionClassLibraryPtr library);
/// The editor-help loader (4.3+); NULL on older engines, where it is never asked for.
void load_editor_interface(GDExtensionInterfaceGetProcAddress get_proc_address);
bool version_at_least(uint32_t major, uint32_t minor);

/// Godot's error output, tagged with the C function that failed and its native message.
void report_error(const char* what, const char* detail);
void report_warning(const char* what, const char* detail);

class StringName {
 public:
  StringName();
  explicit StringName(const char* latin1);
  ~StringName();
  StringName(const StringName&) = delete;
  StringName& operator=(const StringName&) = delete;
  P ptr() { return slot_; }
  P cptr() const { return slot_; }

 private:
  alignas(8) unsigned char slot_[kStringNameSize];
};

class String {
 public:
  String();
  explicit String(const std::string& utf8);
  ~String();
  String(const String&) = delete;
  String& operator=(const String&) = delete;
  P ptr() { return slot_; }

 private:
  alignas(8) unsigned char slot_[kStringSize];
};

/// UTF-8 text of an engine String.
std::string to_utf8(GDExtensionConstStringPtr s);
/// Destroys the live String at `dst` and constructs `utf8` in its place (ptrcall returns).
void assign_string(GDExtensionStringPtr dst, const std::string& utf8);

class Variant {
 public:
  Variant();  // NIL
  ~Variant();
  Variant(const Variant&) = delete;
  Variant& operator=(const Variant&) = delete;
  static void make_bool(Variant& v, bool b);
  static void make_int(Variant& v, int64_t i);
  static void make_float(Variant& v, double d);
  static void make_string(Variant& v, const std::string& s);
  static void make_string_name(Variant& v, const char* latin1);
  static void make_object(Variant& v, GDExtensionObjectPtr obj);
  P ptr() { return slot_; }
  P cptr() const { return slot_; }
  /// Releases the held value; the slot is NIL again.
  void reset();

 private:
  alignas(8) unsigned char slot_[kVariantSize];
};

/// A value that a method returns, or a dictionary entry's value.
struct Value {
  enum Kind { NIL, BOOL, INT, FLOAT, STRING, TRANSFORM3D } kind = NIL;
  bool b = false;
  int64_t i = 0;
  double f = 0.0;
  std::string s;
  float xform[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
};

/// Writes `v` into an uninitialized Variant slot.
void write_variant(GDExtensionUninitializedVariantPtr dst, const Value& v);

/// A Dictionary being filled, then moved into a return slot.
class Dictionary {
 public:
  Dictionary();
  ~Dictionary();
  Dictionary(const Dictionary&) = delete;
  Dictionary& operator=(const Dictionary&) = delete;
  void set(const char* key, const Value& v);
  void set(int64_t key, const Value& v);
  P ptr() { return slot_; }
  /// Destroys the live Dictionary at `dst` and makes it share this one's content.
  void assign_to(GDExtensionTypePtr dst);
  /// Puts this Dictionary into an uninitialized Variant slot.
  void write_variant(GDExtensionUninitializedVariantPtr dst);

 private:
  void set_entry(Variant& key, const Value& v);
  alignas(8) unsigned char slot_[kDictionarySize];
};

/// An Array being filled (of Dictionaries), then moved into a return slot.
class Array {
 public:
  Array();
  ~Array();
  Array(const Array&) = delete;
  Array& operator=(const Array&) = delete;
  /// Appends a Dictionary that shares `d`'s content (Array.append, called by name).
  void append(Dictionary& d);
  /// Destroys the live Array at `dst` and makes it share this one's content.
  void assign_to(GDExtensionTypePtr dst);
  /// Puts this Array into an uninitialized Variant slot.
  void write_variant(GDExtensionUninitializedVariantPtr dst);

 private:
  alignas(8) unsigned char slot_[kArraySize];
};

/// Calls `method` on an engine object through a Variant (by name; no method hashes needed).
/// Returns false if the call reported an error.
bool call_object(GDExtensionObjectPtr obj, const char* method, const Variant* const* args, int argc,
                 Variant* ret);

}  // namespace shgd
