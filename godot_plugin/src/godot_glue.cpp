// steadyhand Godot 4 extension: interface lookup and engine-value helpers.
// SPDX-License-Identifier: MIT
#include "godot_glue.hpp"

#include <cstdio>
#include <cstring>
#include <vector>

namespace shgd {

Interface gd;

namespace {

// The layouts this file relies on (official 64-bit single-precision builds). A wrong header
// or a double-precision build is a compile error here instead of a crash in the engine.
static_assert(sizeof(void*) == 8, "the Godot extension is built for 64-bit engines only");
static_assert(sizeof(GDExtensionPropertyInfo) == 48, "PropertyInfo layout");
static_assert(sizeof(GDExtensionClassMethodInfo) == 88, "ClassMethodInfo layout");
static_assert(sizeof(GDExtensionClassCreationInfo2) == 160, "ClassCreationInfo2 layout");
static_assert(sizeof(GDExtensionInitialization) == 32, "Initialization layout");
static_assert(sizeof(GDExtensionCallError) == 12, "CallError layout");
static_assert(sizeof(GDExtensionGodotVersion) == 24, "GodotVersion layout");
static_assert(sizeof(GDExtensionBool) == 1 && sizeof(GDExtensionInt) == 8, "scalar sizes");

template <typename Fn>
bool lookup(GDExtensionInterfaceGetProcAddress gpa, const char* name, Fn& out,
            std::vector<const char*>& missing) {
  out = reinterpret_cast<Fn>(gpa(name));
  if (!out) missing.push_back(name);
  return out != nullptr;
}

}  // namespace

bool version_at_least(uint32_t major, uint32_t minor) {
  return gd.major > major || (gd.major == major && gd.minor >= minor);
}

bool load_interface(GDExtensionInterfaceGetProcAddress gpa, GDExtensionClassLibraryPtr library) {
  gd = Interface{};
  gd.library = library;
  std::vector<const char*> missing;
  // Present since 4.1: read the version first, so nothing newer than the engine is asked for.
  lookup(gpa, "get_godot_version", gd.get_godot_version, missing);
  lookup(gpa, "print_error", gd.print_error, missing);
  lookup(gpa, "print_warning", gd.print_warning, missing);
  if (!gd.get_godot_version || !gd.print_error) return false;
  GDExtensionGodotVersion v{};
  gd.get_godot_version(&v);
  gd.major = v.major;
  gd.minor = v.minor;
  gd.patch = v.patch;
  if (!version_at_least(4, 2)) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "steadyhand needs Godot 4.2 or newer; this is %u.%u.%u", v.major,
                  v.minor, v.patch);
    gd.print_error(msg, "steadyhand_gdext_init", __FILE__, __LINE__, 1);
    return false;
  }
  // 4.1 functions.
  lookup(gpa, "string_new_with_utf8_chars_and_len", gd.string_new_with_utf8_chars_and_len, missing);
  lookup(gpa, "string_to_utf8_chars", gd.string_to_utf8_chars, missing);
  lookup(gpa, "variant_get_ptr_constructor", gd.variant_get_ptr_constructor, missing);
  lookup(gpa, "variant_get_ptr_destructor", gd.variant_get_ptr_destructor, missing);
  lookup(gpa, "get_variant_from_type_constructor", gd.get_variant_from_type_constructor, missing);
  lookup(gpa, "get_variant_to_type_constructor", gd.get_variant_to_type_constructor, missing);
  lookup(gpa, "variant_get_type", gd.variant_get_type, missing);
  lookup(gpa, "variant_new_nil", gd.variant_new_nil, missing);
  lookup(gpa, "variant_destroy", gd.variant_destroy, missing);
  lookup(gpa, "variant_call", gd.variant_call, missing);
  lookup(gpa, "dictionary_operator_index", gd.dictionary_operator_index, missing);
  lookup(gpa, "classdb_construct_object", gd.classdb_construct_object, missing);
  lookup(gpa, "object_set_instance", gd.object_set_instance, missing);
  lookup(gpa, "global_get_singleton", gd.global_get_singleton, missing);
  lookup(gpa, "classdb_get_method_bind", gd.classdb_get_method_bind, missing);
  lookup(gpa, "object_method_bind_ptrcall", gd.object_method_bind_ptrcall, missing);
  lookup(gpa, "object_destroy", gd.object_destroy, missing);
  lookup(gpa, "classdb_register_extension_class_method", gd.classdb_register_extension_class_method,
         missing);
  lookup(gpa, "classdb_register_extension_class_integer_constant",
         gd.classdb_register_extension_class_integer_constant, missing);
  lookup(gpa, "classdb_register_extension_class_property",
         gd.classdb_register_extension_class_property, missing);
  lookup(gpa, "classdb_register_extension_class_signal", gd.classdb_register_extension_class_signal,
         missing);
  lookup(gpa, "classdb_unregister_extension_class", gd.classdb_unregister_extension_class, missing);
  // 4.2 functions.
  lookup(gpa, "string_name_new_with_latin1_chars", gd.string_name_new_with_latin1_chars, missing);
  lookup(gpa, "classdb_register_extension_class2", gd.classdb_register_extension_class2, missing);
  if (!missing.empty()) {
    std::string msg = "steadyhand: the engine lacks interface functions:";
    for (const char* m : missing) (msg += ' ') += m;
    gd.print_error(msg.c_str(), "steadyhand_gdext_init", __FILE__, __LINE__, 1);
    return false;
  }
  gd.string_empty = gd.variant_get_ptr_constructor(GDEXTENSION_VARIANT_TYPE_STRING, 0);
  gd.string_destroy = gd.variant_get_ptr_destructor(GDEXTENSION_VARIANT_TYPE_STRING);
  gd.string_name_empty = gd.variant_get_ptr_constructor(GDEXTENSION_VARIANT_TYPE_STRING_NAME, 0);
  gd.string_name_destroy = gd.variant_get_ptr_destructor(GDEXTENSION_VARIANT_TYPE_STRING_NAME);
  gd.dictionary_empty = gd.variant_get_ptr_constructor(GDEXTENSION_VARIANT_TYPE_DICTIONARY, 0);
  gd.dictionary_copy = gd.variant_get_ptr_constructor(GDEXTENSION_VARIANT_TYPE_DICTIONARY, 1);
  gd.dictionary_destroy = gd.variant_get_ptr_destructor(GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  gd.array_empty = gd.variant_get_ptr_constructor(GDEXTENSION_VARIANT_TYPE_ARRAY, 0);
  gd.array_copy = gd.variant_get_ptr_constructor(GDEXTENSION_VARIANT_TYPE_ARRAY, 1);
  gd.array_destroy = gd.variant_get_ptr_destructor(GDEXTENSION_VARIANT_TYPE_ARRAY);
  auto from = gd.get_variant_from_type_constructor;
  gd.from_bool = from(GDEXTENSION_VARIANT_TYPE_BOOL);
  gd.from_int = from(GDEXTENSION_VARIANT_TYPE_INT);
  gd.from_float = from(GDEXTENSION_VARIANT_TYPE_FLOAT);
  gd.from_string = from(GDEXTENSION_VARIANT_TYPE_STRING);
  gd.from_string_name = from(GDEXTENSION_VARIANT_TYPE_STRING_NAME);
  gd.from_transform = from(GDEXTENSION_VARIANT_TYPE_TRANSFORM3D);
  gd.from_dictionary = from(GDEXTENSION_VARIANT_TYPE_DICTIONARY);
  gd.from_object = from(GDEXTENSION_VARIANT_TYPE_OBJECT);
  gd.from_array = from(GDEXTENSION_VARIANT_TYPE_ARRAY);
  auto to = gd.get_variant_to_type_constructor;
  gd.to_bool = to(GDEXTENSION_VARIANT_TYPE_BOOL);
  gd.to_int = to(GDEXTENSION_VARIANT_TYPE_INT);
  gd.to_float = to(GDEXTENSION_VARIANT_TYPE_FLOAT);
  gd.to_string = to(GDEXTENSION_VARIANT_TYPE_STRING);
  if (!gd.string_empty || !gd.string_destroy || !gd.string_name_empty || !gd.string_name_destroy ||
      !gd.dictionary_empty || !gd.dictionary_copy || !gd.dictionary_destroy || !gd.array_empty ||
      !gd.array_copy || !gd.array_destroy || !gd.from_array || !gd.from_bool || !gd.from_int ||
      !gd.from_float || !gd.from_string || !gd.from_string_name || !gd.from_transform ||
      !gd.from_dictionary || !gd.from_object || !gd.to_bool || !gd.to_int || !gd.to_float ||
      !gd.to_string) {
    gd.print_error("steadyhand: the engine did not provide a builtin constructor or converter",
                   "steadyhand_gdext_init", __FILE__, __LINE__, 1);
    return false;
  }
  return true;
}

void load_editor_interface(GDExtensionInterfaceGetProcAddress gpa) {
  gd.editor_help_load_xml = nullptr;
  if (!gpa || !version_at_least(4, 3)) return;
  gd.editor_help_load_xml =
      reinterpret_cast<GDExtensionsInterfaceEditorHelpLoadXmlFromUtf8CharsAndLen>(
          gpa("editor_help_load_xml_from_utf8_chars_and_len"));
}

void report_error(const char* what, const char* detail) {
  std::string msg = std::string("steadyhand: ") + what;
  if (detail && *detail) (msg += ": ") += detail;
  if (gd.print_error) gd.print_error(msg.c_str(), what, __FILE__, __LINE__, 1);
}

void report_warning(const char* what, const char* detail) {
  std::string msg = std::string("steadyhand: ") + what;
  if (detail && *detail) (msg += ": ") += detail;
  if (gd.print_warning) gd.print_warning(msg.c_str(), what, __FILE__, __LINE__, 0);
}

// --- StringName / String ------------------------------------------------------------------

StringName::StringName() { gd.string_name_empty(P(slot_), nullptr); }
StringName::StringName(const char* latin1) {
  gd.string_name_new_with_latin1_chars(P(slot_), latin1, 0);
}
StringName::~StringName() { gd.string_name_destroy(P(slot_)); }

String::String() { gd.string_empty(P(slot_), nullptr); }
String::String(const std::string& utf8) {
  gd.string_new_with_utf8_chars_and_len(P(slot_), utf8.data(),
                                        static_cast<GDExtensionInt>(utf8.size()));
}
String::~String() { gd.string_destroy(P(slot_)); }

std::string to_utf8(GDExtensionConstStringPtr s) {
  GDExtensionInt n = gd.string_to_utf8_chars(s, nullptr, 0);
  if (n <= 0) return {};
  std::string out(static_cast<size_t>(n), '\0');
  gd.string_to_utf8_chars(s, out.data(), n);
  return out;
}

void assign_string(GDExtensionStringPtr dst, const std::string& utf8) {
  gd.string_destroy(P(dst));
  gd.string_new_with_utf8_chars_and_len(P(dst), utf8.data(),
                                        static_cast<GDExtensionInt>(utf8.size()));
}

// --- Variant ------------------------------------------------------------------------------

Variant::Variant() { gd.variant_new_nil(P(slot_)); }
Variant::~Variant() { gd.variant_destroy(P(slot_)); }
void Variant::reset() {
  gd.variant_destroy(P(slot_));
  gd.variant_new_nil(P(slot_));
}
void Variant::make_bool(Variant& v, bool b) {
  gd.variant_destroy(P(v.slot_));
  GDExtensionBool x = b ? 1 : 0;
  gd.from_bool(P(v.slot_), P(&x));
}
void Variant::make_int(Variant& v, int64_t i) {
  gd.variant_destroy(P(v.slot_));
  gd.from_int(P(v.slot_), P(&i));
}
void Variant::make_float(Variant& v, double d) {
  gd.variant_destroy(P(v.slot_));
  gd.from_float(P(v.slot_), P(&d));
}
void Variant::make_string(Variant& v, const std::string& s) {
  String str(s);
  gd.variant_destroy(P(v.slot_));
  gd.from_string(P(v.slot_), str.ptr());
}
void Variant::make_string_name(Variant& v, const char* latin1) {
  StringName name(latin1);
  gd.variant_destroy(P(v.slot_));
  gd.from_string_name(P(v.slot_), name.ptr());
}
void Variant::make_object(Variant& v, GDExtensionObjectPtr obj) {
  gd.variant_destroy(P(v.slot_));
  gd.from_object(P(v.slot_), P(&obj));
}

void write_variant(GDExtensionUninitializedVariantPtr dst, const Value& v) {
  switch (v.kind) {
    case Value::NIL: gd.variant_new_nil(dst); break;
    case Value::BOOL: {
      GDExtensionBool x = v.b ? 1 : 0;
      gd.from_bool(dst, P(&x));
      break;
    }
    case Value::INT: {
      int64_t x = v.i;
      gd.from_int(dst, P(&x));
      break;
    }
    case Value::FLOAT: {
      double x = v.f;
      gd.from_float(dst, P(&x));
      break;
    }
    case Value::STRING: {
      String s(v.s);
      gd.from_string(dst, s.ptr());
      break;
    }
    case Value::TRANSFORM3D: {
      float x[12];
      std::memcpy(x, v.xform, sizeof x);
      gd.from_transform(dst, P(x));
      break;
    }
  }
}

// --- Dictionary ---------------------------------------------------------------------------

Dictionary::Dictionary() { gd.dictionary_empty(P(slot_), nullptr); }
Dictionary::~Dictionary() { gd.dictionary_destroy(P(slot_)); }

void Dictionary::set_entry(Variant& key, const Value& v) {
  // The index operator inserts the key (NIL value) and returns the live value slot.
  GDExtensionVariantPtr slot = gd.dictionary_operator_index(P(slot_), key.cptr());
  if (!slot) return;
  gd.variant_destroy(slot);
  shgd::write_variant(P(slot), v);
}
void Dictionary::set(const char* key, const Value& v) {
  Variant k;
  Variant::make_string(k, key);
  set_entry(k, v);
}
void Dictionary::set(int64_t key, const Value& v) {
  Variant k;
  Variant::make_int(k, key);
  set_entry(k, v);
}
void Dictionary::assign_to(GDExtensionTypePtr dst) {
  gd.dictionary_destroy(P(dst));
  GDExtensionConstTypePtr args[1] = {P(slot_)};
  gd.dictionary_copy(P(dst), args);
}
void Dictionary::write_variant(GDExtensionUninitializedVariantPtr dst) {
  gd.from_dictionary(dst, P(slot_));
}

// --- Array --------------------------------------------------------------------------------

Array::Array() { gd.array_empty(P(slot_), nullptr); }
Array::~Array() { gd.array_destroy(P(slot_)); }

void Array::append(Dictionary& d) {
  // A Variant holding this Array shares its content, so appending through it appends here.
  Variant self, item, ret;
  gd.variant_destroy(self.ptr());
  gd.from_array(self.ptr(), P(slot_));
  gd.variant_destroy(item.ptr());
  d.write_variant(item.ptr());
  StringName name("append");
  GDExtensionConstVariantPtr argv[1] = {item.cptr()};
  GDExtensionCallError err{};
  gd.variant_destroy(ret.ptr());
  gd.variant_call(self.ptr(), name.cptr(), argv, 1, ret.ptr(), &err);
}
void Array::assign_to(GDExtensionTypePtr dst) {
  gd.array_destroy(P(dst));
  GDExtensionConstTypePtr args[1] = {P(slot_)};
  gd.array_copy(P(dst), args);
}
void Array::write_variant(GDExtensionUninitializedVariantPtr dst) { gd.from_array(dst, P(slot_)); }

bool call_object(GDExtensionObjectPtr obj, const char* method, const Variant* const* args, int argc,
                 Variant* ret) {
  if (!obj) return false;
  Variant self;
  Variant::make_object(self, obj);
  StringName name(method);
  std::vector<GDExtensionConstVariantPtr> argv;
  for (int i = 0; i < argc; ++i) argv.push_back(args[i]->cptr());
  GDExtensionCallError err{};
  Variant local;
  Variant* r = ret ? ret : &local;
  gd.variant_destroy(r->ptr());
  gd.variant_call(self.ptr(), name.cptr(), argv.empty() ? nullptr : argv.data(), argc, r->ptr(),
                  &err);
  return err.error == GDEXTENSION_CALL_OK;
}

}  // namespace shgd
