// The fake engine's interface functions (see fake_godot.hpp).
#include "fake_godot.hpp"

#include <array>
#include <cstring>

namespace fakegd {

Engine engine;

void Engine::reset() {
  uint32_t m = minor;
  bool e = editor_hint;
  *this = Engine{};
  minor = m;
  editor_hint = e;
}

namespace {

using T = GDExtensionVariantType;

std::string*& str_slot(void* slot) { return *static_cast<std::string**>(slot); }
std::string* str_slot(const void* slot) { return *static_cast<std::string* const*>(slot); }
Dict*& dict_slot(void* slot) { return *static_cast<Dict**>(slot); }

void dict_unref(Dict* d) {
  if (!d || --d->refs > 0) return;
  for (auto& e : d->entries) {
    var_free(&e.first);
    var_free(&e.second);
  }
  delete d;
}

std::string variant_text_key(const Var* v) {
  if (v->type == GDEXTENSION_VARIANT_TYPE_STRING || v->type == GDEXTENSION_VARIANT_TYPE_STRING_NAME)
    return "s:" + *static_cast<std::string*>(v->p);
  if (v->type == GDEXTENSION_VARIANT_TYPE_INT) return "i:" + std::to_string(v->i);
  return "?";
}

void var_copy(Var* dst, const Var* src) {
  *dst = *src;
  switch (src->type) {
    case GDEXTENSION_VARIANT_TYPE_STRING:
    case GDEXTENSION_VARIANT_TYPE_STRING_NAME:
      dst->p = new std::string(*static_cast<std::string*>(src->p));
      break;
    case GDEXTENSION_VARIANT_TYPE_TRANSFORM3D:
      dst->p = new std::array<float, 12>(*static_cast<std::array<float, 12>*>(src->p));
      break;
    case GDEXTENSION_VARIANT_TYPE_DICTIONARY: static_cast<Dict*>(src->p)->refs++; break;
    default: break;
  }
}

// --- interface functions -------------------------------------------------------------------

void get_godot_version(GDExtensionGodotVersion* v) {
  v->major = 4;
  v->minor = engine.minor;
  v->patch = 0;
  v->string = "Godot Engine v4.x.fake";
}
void print_error(const char* d, const char*, const char*, int32_t, GDExtensionBool) {
  engine.errors.push_back(d ? d : "");
}
void print_warning(const char* d, const char*, const char*, int32_t, GDExtensionBool) {
  engine.warnings.push_back(d ? d : "");
}
void string_new_with_utf8_chars_and_len(GDExtensionUninitializedStringPtr r, const char* s,
                                        GDExtensionInt n) {
  str_slot(r) = new std::string(s, static_cast<size_t>(n));
}
GDExtensionInt string_to_utf8_chars(GDExtensionConstStringPtr s, char* out, GDExtensionInt max) {
  const std::string& v = *str_slot(s);
  if (out) std::memcpy(out, v.data(), std::min(v.size(), static_cast<size_t>(max)));
  return static_cast<GDExtensionInt>(v.size());
}
void string_name_new_with_latin1_chars(GDExtensionUninitializedStringNamePtr r, const char* s,
                                       GDExtensionBool) {
  str_slot(r) = new std::string(s);
}

void string_ctor0(GDExtensionUninitializedTypePtr r, const GDExtensionConstTypePtr*) {
  str_slot(r) = new std::string();
}
void string_dtor(GDExtensionTypePtr p) {
  delete str_slot(p);
  str_slot(p) = nullptr;
}
void dict_ctor0(GDExtensionUninitializedTypePtr r, const GDExtensionConstTypePtr*) {
  dict_slot(r) = new Dict;
}
void dict_ctor1(GDExtensionUninitializedTypePtr r, const GDExtensionConstTypePtr* args) {
  Dict* d = *static_cast<Dict* const*>(static_cast<const void*>(args[0]));
  d->refs++;
  dict_slot(r) = d;
}
void dict_dtor(GDExtensionTypePtr p) {
  dict_unref(dict_slot(p));
  dict_slot(p) = nullptr;
}

GDExtensionPtrConstructor variant_get_ptr_constructor(GDExtensionVariantType t, int32_t i) {
  if ((t == GDEXTENSION_VARIANT_TYPE_STRING || t == GDEXTENSION_VARIANT_TYPE_STRING_NAME) && i == 0)
    return string_ctor0;
  if (t == GDEXTENSION_VARIANT_TYPE_DICTIONARY && i == 0) return dict_ctor0;
  if (t == GDEXTENSION_VARIANT_TYPE_DICTIONARY && i == 1) return dict_ctor1;
  engine.unknown_names.push_back("constructor " + std::to_string(t) + "/" + std::to_string(i));
  return nullptr;
}
GDExtensionPtrDestructor variant_get_ptr_destructor(GDExtensionVariantType t) {
  if (t == GDEXTENSION_VARIANT_TYPE_STRING || t == GDEXTENSION_VARIANT_TYPE_STRING_NAME)
    return string_dtor;
  if (t == GDEXTENSION_VARIANT_TYPE_DICTIONARY) return dict_dtor;
  return nullptr;
}

std::array<float, 12>* box_transform(const void* src) {
  auto* a = new std::array<float, 12>;
  std::memcpy(a->data(), src, 48);
  return a;
}
Dict* share_dict(void* slot) {
  Dict* d = dict_slot(slot);
  d->refs++;
  return d;
}

Var* V(void* p) { return static_cast<Var*>(p); }
const Var* CV(const void* p) { return static_cast<const Var*>(p); }

#define FROM(NAME, TYPE, BODY)                                                \
  void NAME(GDExtensionUninitializedVariantPtr r, GDExtensionTypePtr value) { \
    Var* v = V(r);                                                            \
    std::memset(v, 0, sizeof *v);                                             \
    v->type = TYPE;                                                           \
    void* src = value;                                                        \
    BODY;                                                                     \
  }
FROM(from_bool, GDEXTENSION_VARIANT_TYPE_BOOL, v->b = *static_cast<uint8_t*>(src))
FROM(from_int, GDEXTENSION_VARIANT_TYPE_INT, v->i = *static_cast<int64_t*>(src))
FROM(from_float, GDEXTENSION_VARIANT_TYPE_FLOAT, v->f = *static_cast<double*>(src))
FROM(from_string, GDEXTENSION_VARIANT_TYPE_STRING, v->p = new std::string(*str_slot(src)))
FROM(from_string_name, GDEXTENSION_VARIANT_TYPE_STRING_NAME, v->p = new std::string(*str_slot(src)))
FROM(from_transform, GDEXTENSION_VARIANT_TYPE_TRANSFORM3D, v->p = box_transform(src))
FROM(from_dictionary, GDEXTENSION_VARIANT_TYPE_DICTIONARY, v->p = share_dict(src))
FROM(from_object, GDEXTENSION_VARIANT_TYPE_OBJECT, v->p = *static_cast<void**>(src))
#undef FROM

GDExtensionVariantFromTypeConstructorFunc get_variant_from_type_constructor(T t) {
  switch (t) {
    case GDEXTENSION_VARIANT_TYPE_BOOL: return from_bool;
    case GDEXTENSION_VARIANT_TYPE_INT: return from_int;
    case GDEXTENSION_VARIANT_TYPE_FLOAT: return from_float;
    case GDEXTENSION_VARIANT_TYPE_STRING: return from_string;
    case GDEXTENSION_VARIANT_TYPE_STRING_NAME: return from_string_name;
    case GDEXTENSION_VARIANT_TYPE_TRANSFORM3D: return from_transform;
    case GDEXTENSION_VARIANT_TYPE_DICTIONARY: return from_dictionary;
    case GDEXTENSION_VARIANT_TYPE_OBJECT: return from_object;
    default: return nullptr;
  }
}

void to_bool(GDExtensionUninitializedTypePtr r, GDExtensionVariantPtr v) {
  *static_cast<uint8_t*>(static_cast<void*>(r)) = CV(v)->b;
}
void to_int(GDExtensionUninitializedTypePtr r, GDExtensionVariantPtr v) {
  *static_cast<int64_t*>(static_cast<void*>(r)) = CV(v)->i;
}
void to_float(GDExtensionUninitializedTypePtr r, GDExtensionVariantPtr v) {
  const Var* x = CV(v);
  *static_cast<double*>(static_cast<void*>(r)) =
      x->type == GDEXTENSION_VARIANT_TYPE_INT ? static_cast<double>(x->i) : x->f;
}
void to_string(GDExtensionUninitializedTypePtr r, GDExtensionVariantPtr v) {
  const Var* x = CV(v);
  bool text =
      x->type == GDEXTENSION_VARIANT_TYPE_STRING || x->type == GDEXTENSION_VARIANT_TYPE_STRING_NAME;
  str_slot(r) = new std::string(text ? *static_cast<std::string*>(x->p) : std::string());
}
GDExtensionTypeFromVariantConstructorFunc get_variant_to_type_constructor(T t) {
  switch (t) {
    case GDEXTENSION_VARIANT_TYPE_BOOL: return to_bool;
    case GDEXTENSION_VARIANT_TYPE_INT: return to_int;
    case GDEXTENSION_VARIANT_TYPE_FLOAT: return to_float;
    case GDEXTENSION_VARIANT_TYPE_STRING: return to_string;
    default: return nullptr;
  }
}

GDExtensionVariantType variant_get_type(GDExtensionConstVariantPtr v) {
  return static_cast<T>(CV(v)->type);
}
void variant_new_nil(GDExtensionUninitializedVariantPtr r) { var_nil(V(r)); }
void variant_destroy(GDExtensionVariantPtr v) { var_free(V(v)); }

void variant_call(GDExtensionVariantPtr self, GDExtensionConstStringNamePtr method,
                  const GDExtensionConstVariantPtr* args, GDExtensionInt argc,
                  GDExtensionUninitializedVariantPtr r_ret, GDExtensionCallError* err) {
  var_nil(V(r_ret));
  const Var* s = CV(self);
  std::string name = *str_slot(method);
  if (s->type != GDEXTENSION_VARIANT_TYPE_OBJECT || !s->p) {
    err->error = GDEXTENSION_CALL_ERROR_INSTANCE_IS_NULL;
    return;
  }
  auto* obj = static_cast<Object*>(s->p);
  if (obj == &engine.engine_singleton && name == "is_editor_hint" && argc == 0) {
    var_bool(V(r_ret), engine.editor_hint);
    return;
  }
  if (obj != &engine.engine_singleton && name == "set_process" && argc == 1 &&
      CV(args[0])->type == GDEXTENSION_VARIANT_TYPE_BOOL) {
    obj->set_process_calls.push_back(CV(args[0])->b != 0);
    return;
  }
  if (obj != &engine.engine_singleton && name == "emit_signal" && argc >= 1 &&
      CV(args[0])->type == GDEXTENSION_VARIANT_TYPE_STRING_NAME) {
    Emitted e;
    e.signal = *static_cast<std::string*>(CV(args[0])->p);
    for (GDExtensionInt i = 1; i < argc; ++i) {
      const Var* a = CV(args[i]);
      e.args.push_back(a->type == GDEXTENSION_VARIANT_TYPE_INT     ? static_cast<double>(a->i)
                       : a->type == GDEXTENSION_VARIANT_TYPE_FLOAT ? a->f
                                                                   : -12345.0);
    }
    auto sig = engine.signals.find(e.signal);
    if (sig == engine.signals.end() || sig->second.size() != e.args.size()) {
      engine.errors.push_back("fake: emit_signal of an unregistered signal or wrong arity: " +
                              e.signal);
      err->error = GDEXTENSION_CALL_ERROR_INVALID_ARGUMENT;
      return;
    }
    engine.emitted.push_back(e);
    return;
  }
  engine.errors.push_back("fake: variant_call of an unknown method " + name);
  err->error = GDEXTENSION_CALL_ERROR_INVALID_METHOD;
}

GDExtensionVariantPtr dictionary_operator_index(GDExtensionTypePtr self,
                                                GDExtensionConstVariantPtr key) {
  Dict* d = dict_slot(self);
  std::string k = variant_text_key(CV(key));
  for (auto& e : d->entries)
    if (variant_text_key(&e.first) == k)
      return static_cast<GDExtensionVariantPtr>(static_cast<void*>(&e.second));
  d->entries.emplace_back();
  var_copy(&d->entries.back().first, CV(key));
  var_nil(&d->entries.back().second);
  return static_cast<GDExtensionVariantPtr>(static_cast<void*>(&d->entries.back().second));
}

GDExtensionObjectPtr classdb_construct_object(GDExtensionConstStringNamePtr cls) {
  auto* o = new Object;
  o->class_name = *str_slot(cls);
  return static_cast<GDExtensionObjectPtr>(static_cast<void*>(o));
}
void object_set_instance(GDExtensionObjectPtr o, GDExtensionConstStringNamePtr cls,
                         GDExtensionClassInstancePtr inst) {
  auto* obj = static_cast<Object*>(static_cast<void*>(o));
  obj->instance_class = *str_slot(cls);
  obj->instance = inst;
}
GDExtensionObjectPtr global_get_singleton(GDExtensionConstStringNamePtr name) {
  if (*str_slot(name) == "Engine")
    return static_cast<GDExtensionObjectPtr>(static_cast<void*>(&engine.engine_singleton));
  return nullptr;
}

void register_class2(GDExtensionClassLibraryPtr, GDExtensionConstStringNamePtr cls,
                     GDExtensionConstStringNamePtr parent,
                     const GDExtensionClassCreationInfo2* info) {
  engine.class_name = *str_slot(cls);
  engine.parent_name = *str_slot(parent);
  engine.creation = *info;
  engine.registered++;
}
void check_property_info(const GDExtensionPropertyInfo& p, const std::string& where) {
  if (!p.name || !p.class_name || !p.hint_string || !str_slot(p.name) || !str_slot(p.class_name) ||
      !str_slot(p.hint_string))
    engine.errors.push_back("fake: NULL pointer in a PropertyInfo of " + where);
}
void register_method(GDExtensionClassLibraryPtr, GDExtensionConstStringNamePtr cls,
                     const GDExtensionClassMethodInfo* info) {
  Method m;
  m.name = *str_slot(info->name);
  if (*str_slot(cls) != engine.class_name)
    engine.errors.push_back("fake: method for another class");
  m.info = *info;
  m.info.name = nullptr;  // not valid after the call
  m.info.return_value_info = nullptr;
  m.info.arguments_info = nullptr;
  m.info.arguments_metadata = nullptr;
  if (info->argument_count > 0 && (!info->arguments_info || !info->arguments_metadata))
    engine.errors.push_back("fake: NULL argument info or metadata for " + m.name);
  for (uint32_t i = 0; i < info->argument_count && info->arguments_info; ++i) {
    check_property_info(info->arguments_info[i], m.name);
    m.arg_types.push_back(info->arguments_info[i].type);
    m.arg_names.push_back(*str_slot(info->arguments_info[i].name));
  }
  m.return_type = GDEXTENSION_VARIANT_TYPE_NIL;
  if (info->has_return_value) {
    if (!info->return_value_info)
      engine.errors.push_back("fake: NULL return info for " + m.name);
    else {
      check_property_info(*info->return_value_info, m.name);
      m.return_type = info->return_value_info->type;
    }
  }
  if (!info->call_func || !info->ptrcall_func)
    engine.errors.push_back("fake: missing call/ptrcall for " + m.name);
  engine.methods[m.name] = m;
}
void register_constant(GDExtensionClassLibraryPtr, GDExtensionConstStringNamePtr,
                       GDExtensionConstStringNamePtr enum_name, GDExtensionConstStringNamePtr name,
                       GDExtensionInt value, GDExtensionBool bitfield) {
  engine.constants[*str_slot(name)] = {*str_slot(enum_name), value, bitfield != 0};
}
void register_property(GDExtensionClassLibraryPtr, GDExtensionConstStringNamePtr,
                       const GDExtensionPropertyInfo* info, GDExtensionConstStringNamePtr setter,
                       GDExtensionConstStringNamePtr getter) {
  check_property_info(*info, "property");
  engine.properties[*str_slot(info->name)] = {info->type, info->hint, info->usage,
                                              *str_slot(setter), *str_slot(getter)};
}
void register_signal(GDExtensionClassLibraryPtr, GDExtensionConstStringNamePtr,
                     GDExtensionConstStringNamePtr name, const GDExtensionPropertyInfo* args,
                     GDExtensionInt n) {
  auto& v = engine.signals[*str_slot(name)];
  for (GDExtensionInt i = 0; i < n; ++i) {
    check_property_info(args[i], "signal");
    v.emplace_back(*str_slot(args[i].name), args[i].type);
  }
}
void unregister_class(GDExtensionClassLibraryPtr, GDExtensionConstStringNamePtr cls) {
  if (*str_slot(cls) == engine.class_name) engine.unregistered++;
}
void editor_help_load_xml(const char* data, GDExtensionInt n) {
  engine.doc_xml.assign(data, static_cast<size_t>(n));
}

struct Entry {
  const char* name;
  uint32_t since_minor;
  GDExtensionInterfaceFunctionPtr fn;
};

template <typename F>
GDExtensionInterfaceFunctionPtr fp(F f) {
  return reinterpret_cast<GDExtensionInterfaceFunctionPtr>(f);
}

const std::vector<Entry>& table() {
  static const std::vector<Entry> t = {
      {"get_godot_version", 1, fp(get_godot_version)},
      {"print_error", 1, fp(print_error)},
      {"print_warning", 1, fp(print_warning)},
      {"string_new_with_utf8_chars_and_len", 1, fp(string_new_with_utf8_chars_and_len)},
      {"string_to_utf8_chars", 1, fp(string_to_utf8_chars)},
      {"string_name_new_with_latin1_chars", 2, fp(string_name_new_with_latin1_chars)},
      {"variant_get_ptr_constructor", 1, fp(variant_get_ptr_constructor)},
      {"variant_get_ptr_destructor", 1, fp(variant_get_ptr_destructor)},
      {"get_variant_from_type_constructor", 1, fp(get_variant_from_type_constructor)},
      {"get_variant_to_type_constructor", 1, fp(get_variant_to_type_constructor)},
      {"variant_get_type", 1, fp(variant_get_type)},
      {"variant_new_nil", 1, fp(variant_new_nil)},
      {"variant_destroy", 1, fp(variant_destroy)},
      {"variant_call", 1, fp(variant_call)},
      {"dictionary_operator_index", 1, fp(dictionary_operator_index)},
      {"classdb_construct_object", 1, fp(classdb_construct_object)},
      {"object_set_instance", 1, fp(object_set_instance)},
      {"global_get_singleton", 1, fp(global_get_singleton)},
      {"classdb_register_extension_class2", 2, fp(register_class2)},
      {"classdb_register_extension_class_method", 1, fp(register_method)},
      {"classdb_register_extension_class_integer_constant", 1, fp(register_constant)},
      {"classdb_register_extension_class_property", 1, fp(register_property)},
      {"classdb_register_extension_class_signal", 1, fp(register_signal)},
      {"classdb_unregister_extension_class", 1, fp(unregister_class)},
      {"editor_help_load_xml_from_utf8_chars_and_len", 3, fp(editor_help_load_xml)},
  };
  return t;
}

}  // namespace

GDExtensionInterfaceFunctionPtr get_proc_address(const char* name) {
  std::string n = name ? name : "(null)";
  engine.asked_names.push_back(n);
  for (const Entry& e : table())
    if (n == e.name && e.since_minor <= engine.minor) return e.fn;
  engine.unknown_names.push_back(n);
  return nullptr;
}

void string_new(void* slot, const std::string& s) { str_slot(slot) = new std::string(s); }
std::string string_get(const void* slot) { return *str_slot(slot); }
void string_free(void* slot) { string_dtor(static_cast<GDExtensionTypePtr>(slot)); }
void var_nil(Var* v) {
  std::memset(v, 0, sizeof *v);
  v->type = GDEXTENSION_VARIANT_TYPE_NIL;
}
void var_int(Var* v, int64_t i) {
  var_nil(v);
  v->type = GDEXTENSION_VARIANT_TYPE_INT;
  v->i = i;
}
void var_float(Var* v, double f) {
  var_nil(v);
  v->type = GDEXTENSION_VARIANT_TYPE_FLOAT;
  v->f = f;
}
void var_bool(Var* v, bool b) {
  var_nil(v);
  v->type = GDEXTENSION_VARIANT_TYPE_BOOL;
  v->b = b ? 1 : 0;
}
void var_string(Var* v, const std::string& s) {
  var_nil(v);
  v->type = GDEXTENSION_VARIANT_TYPE_STRING;
  v->p = new std::string(s);
}
void var_free(Var* v) {
  switch (v->type) {
    case GDEXTENSION_VARIANT_TYPE_STRING:
    case GDEXTENSION_VARIANT_TYPE_STRING_NAME: delete static_cast<std::string*>(v->p); break;
    case GDEXTENSION_VARIANT_TYPE_TRANSFORM3D:
      delete static_cast<std::array<float, 12>*>(v->p);
      break;
    case GDEXTENSION_VARIANT_TYPE_DICTIONARY: dict_unref(static_cast<Dict*>(v->p)); break;
    default: break;
  }
  var_nil(v);
}
Dict* dict_of(const void* slot) { return *static_cast<Dict* const*>(slot); }
void dict_free(void* slot) { dict_dtor(static_cast<GDExtensionTypePtr>(slot)); }
const Var* dict_find(const Dict* d, int64_t key) {
  for (auto& e : d->entries)
    if (e.first.type == GDEXTENSION_VARIANT_TYPE_INT && e.first.i == key) return &e.second;
  return nullptr;
}
const Var* dict_find(const Dict* d, const std::string& key) {
  for (auto& e : d->entries)
    if (e.first.type == GDEXTENSION_VARIANT_TYPE_STRING &&
        *static_cast<std::string*>(e.first.p) == key)
      return &e.second;
  return nullptr;
}

}  // namespace fakegd
