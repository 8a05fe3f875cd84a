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

Object* Engine::add_foreign_tracker(const std::string& name) {
  xr_objects.push_back(std::make_unique<Object>());
  Object* o = xr_objects.back().get();
  o->class_name = "XRHandTracker";
  o->tracker_name = name;
  o->refcount = 1;  // XRServer's reference
  o->ref_initialized = true;
  xr_trackers[name] = o;
  return o;
}

std::vector<const XrCall*> Engine::calls(const std::string& method, const Object* self) const {
  std::vector<const XrCall*> out;
  for (const XrCall& c : xr_calls)
    if (c.method == method && (!self || c.self == self)) out.push_back(&c);
  return out;
}

namespace {

using T = GDExtensionVariantType;

std::string*& str_slot(void* slot) { return *static_cast<std::string**>(slot); }
std::string* str_slot(const void* slot) { return *static_cast<std::string* const*>(slot); }
Dict*& dict_slot(void* slot) { return *static_cast<Dict**>(slot); }
Arr*& arr_slot(void* slot) { return *static_cast<Arr**>(slot); }

void dict_unref(Dict* d) {
  if (!d || --d->refs > 0) return;
  for (auto& e : d->entries) {
    var_free(&e.first);
    var_free(&e.second);
  }
  delete d;
}

void arr_unref(Arr* a) {
  if (!a || --a->refs > 0) return;
  for (auto& v : a->items) var_free(&v);
  delete a;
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
    case GDEXTENSION_VARIANT_TYPE_ARRAY: static_cast<Arr*>(src->p)->refs++; break;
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

void arr_ctor0(GDExtensionUninitializedTypePtr r, const GDExtensionConstTypePtr*) {
  arr_slot(r) = new Arr;
}
void arr_ctor1(GDExtensionUninitializedTypePtr r, const GDExtensionConstTypePtr* args) {
  Arr* a = *static_cast<Arr* const*>(static_cast<const void*>(args[0]));
  a->refs++;
  arr_slot(r) = a;
}
void arr_dtor(GDExtensionTypePtr p) {
  arr_unref(arr_slot(p));
  arr_slot(p) = nullptr;
}

GDExtensionPtrConstructor variant_get_ptr_constructor(GDExtensionVariantType t, int32_t i) {
  if ((t == GDEXTENSION_VARIANT_TYPE_STRING || t == GDEXTENSION_VARIANT_TYPE_STRING_NAME) && i == 0)
    return string_ctor0;
  if (t == GDEXTENSION_VARIANT_TYPE_DICTIONARY && i == 0) return dict_ctor0;
  if (t == GDEXTENSION_VARIANT_TYPE_DICTIONARY && i == 1) return dict_ctor1;
  if (t == GDEXTENSION_VARIANT_TYPE_ARRAY && i == 0) return arr_ctor0;
  if (t == GDEXTENSION_VARIANT_TYPE_ARRAY && i == 1) return arr_ctor1;
  engine.unknown_names.push_back("constructor " + std::to_string(t) + "/" + std::to_string(i));
  return nullptr;
}
GDExtensionPtrDestructor variant_get_ptr_destructor(GDExtensionVariantType t) {
  if (t == GDEXTENSION_VARIANT_TYPE_STRING || t == GDEXTENSION_VARIANT_TYPE_STRING_NAME)
    return string_dtor;
  if (t == GDEXTENSION_VARIANT_TYPE_DICTIONARY) return dict_dtor;
  if (t == GDEXTENSION_VARIANT_TYPE_ARRAY) return arr_dtor;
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

Arr* share_arr(void* slot) {
  Arr* a = arr_slot(slot);
  a->refs++;
  return a;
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
FROM(from_array, GDEXTENSION_VARIANT_TYPE_ARRAY, v->p = share_arr(src))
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
    case GDEXTENSION_VARIANT_TYPE_ARRAY: return from_array;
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
  if (s->type == GDEXTENSION_VARIANT_TYPE_ARRAY && name == "append" && argc == 1) {
    Arr* a = static_cast<Arr*>(s->p);
    a->items.emplace_back();
    var_copy(&a->items.back(), CV(args[0]));
    return;
  }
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

bool xr_hand_tracker_exists() { return engine.minor >= 3 && engine.xr_hand_tracker_class; }

GDExtensionObjectPtr classdb_construct_object(GDExtensionConstStringNamePtr cls) {
  const std::string name = *str_slot(cls);
  if (name == "XRHandTracker") {
    if (!xr_hand_tracker_exists()) {
      engine.errors.push_back("fake: construct of an unknown class XRHandTracker");
      return nullptr;
    }
    engine.xr_objects.push_back(std::make_unique<Object>());
    engine.xr_objects.back()->class_name = name;
    return static_cast<GDExtensionObjectPtr>(static_cast<void*>(engine.xr_objects.back().get()));
  }
  auto* o = new Object;
  o->class_name = name;
  return static_cast<GDExtensionObjectPtr>(static_cast<void*>(o));
}

// --- XR classes (4.3 API) -------------------------------------------------------------------

using K = XrValue::Kind;
enum class Ret { NONE, BOOL, REF };

struct FakeBind {
  const char* cls;
  const char* method;
  int64_t hash;
  std::vector<K> args;
  Ret ret;
};

// The engine's methods, hashes as extension_api.json of Godot 4.3 (and 4.4) gives them.
const std::vector<FakeBind>& xr_class_db() {
  static const std::vector<FakeBind> db = {
      {"XRServer", "add_tracker", 684804553, {K::OBJECT}, Ret::NONE},
      {"XRServer", "remove_tracker", 684804553, {K::OBJECT}, Ret::NONE},
      {"XRServer", "get_tracker", 147382240, {K::STRING_NAME}, Ret::REF},
      {"XRTracker", "set_tracker_name", 3304788590, {K::STRING_NAME}, Ret::NONE},
      {"XRPositionalTracker", "set_tracker_hand", 3904108980, {K::INT}, Ret::NONE},
      {"XRPositionalTracker",
       "set_pose",
       3451230163,
       {K::STRING_NAME, K::TRANSFORM3D, K::VECTOR3, K::VECTOR3, K::INT},
       Ret::NONE},
      {"XRPositionalTracker", "invalidate_pose", 3304788590, {K::STRING_NAME}, Ret::NONE},
      {"XRHandTracker", "set_has_tracking_data", 2586408642, {K::BOOL}, Ret::NONE},
      {"XRHandTracker", "set_hand_tracking_source", 2958308861, {K::INT}, Ret::NONE},
      {"XRHandTracker", "set_hand_joint_flags", 3028437365, {K::INT, K::INT}, Ret::NONE},
      {"XRHandTracker",
       "set_hand_joint_transform",
       2529959613,
       {K::INT, K::TRANSFORM3D},
       Ret::NONE},
      {"RefCounted", "init_ref", 2240911060, {}, Ret::BOOL},
      {"RefCounted", "reference", 2240911060, {}, Ret::BOOL},
      {"RefCounted", "unreference", 2240911060, {}, Ret::BOOL},
  };
  return db;
}

bool is_xr_43_class(const std::string& cls) { return cls == "XRHandTracker" || cls == "XRTracker"; }

GDExtensionMethodBindPtr classdb_get_method_bind(GDExtensionConstStringNamePtr cls,
                                                 GDExtensionConstStringNamePtr method,
                                                 GDExtensionInt hash) {
  BindLookup l{*str_slot(cls), *str_slot(method), hash, false};
  const FakeBind* found = nullptr;
  bool exists = xr_hand_tracker_exists() || !is_xr_43_class(l.cls);
  for (const FakeBind& b : xr_class_db())
    if (exists && l.cls == b.cls && l.method == b.method) {
      if (b.hash == hash)
        found = &b;
      else  // what the engine prints for a stale hash
        engine.errors.push_back("fake: hash mismatch for method " + l.cls + "." + l.method +
                                ": asked " + std::to_string(hash) + ", the engine has " +
                                std::to_string(b.hash));
    }
  l.found = found != nullptr;
  engine.bind_lookups.push_back(l);
  return found ? static_cast<GDExtensionMethodBindPtr>(
                     const_cast<void*>(static_cast<const void*>(found)))
               : nullptr;
}

Object* xr_object(const void* p) {
  auto* o = static_cast<Object*>(const_cast<void*>(p));
  for (auto& x : engine.xr_objects)
    if (x.get() == o) return o;
  return nullptr;
}

bool unreference(Object* o) {
  if (o->refcount <= 0) {
    engine.errors.push_back("fake: unreference of an object with no reference");
    return false;
  }
  return --o->refcount == 0;
}

void object_method_bind_ptrcall(GDExtensionMethodBindPtr mb, GDExtensionObjectPtr self,
                                const GDExtensionConstTypePtr* args, GDExtensionTypePtr ret) {
  const auto& b = *static_cast<const FakeBind*>(static_cast<const void*>(mb));
  XrCall c{b.cls, b.method, b.hash, static_cast<Object*>(static_cast<void*>(self)), {}};
  const std::string where = c.cls + "." + c.method;
  const bool on_server = c.cls == "XRServer";
  if (on_server ? c.self != &engine.xr_server : xr_object(self) == nullptr) {
    engine.errors.push_back("fake: " + where + " called on the wrong object");
    return;
  }
  if (c.self->destroyed) {
    engine.errors.push_back("fake: " + where + " called on a freed object");
    return;
  }
  for (size_t i = 0; i < b.args.size(); ++i) {
    const void* a = args[i];
    XrValue v;
    v.kind = b.args[i];
    switch (v.kind) {
      case K::OBJECT: v.o = xr_object(*static_cast<void* const*>(a)); break;
      case K::STRING_NAME: v.s = *str_slot(a); break;
      case K::INT: v.i = *static_cast<const int64_t*>(a); break;
      case K::BOOL: v.b = *static_cast<const uint8_t*>(a) != 0; break;
      case K::REAL: v.f = *static_cast<const double*>(a); break;
      case K::TRANSFORM3D: std::memcpy(v.xform.data(), a, 48); break;
      case K::VECTOR3: std::memcpy(v.v3.data(), a, 12); break;
    }
    c.args.push_back(v);
  }
  engine.xr_calls.push_back(c);
  Object* o = c.self;
  const std::vector<XrValue>& v = c.args;
  const std::string& m = c.method;
  auto joint_ok = [&](int64_t j) {
    if (j >= 0 && j < 26) return true;
    engine.errors.push_back("fake: " + where + " joint " + std::to_string(j) + " out of range");
    return false;
  };
  if (m == "add_tracker" || m == "remove_tracker") {
    Object* t = v[0].o;
    if (!t || t->class_name != "XRHandTracker") {
      engine.errors.push_back("fake: " + where + " of a non-tracker");
      return;
    }
    auto it = engine.xr_trackers.find(t->tracker_name);
    if (m == "add_tracker") {
      if (it != engine.xr_trackers.end() && it->second == t) return;
      if (it != engine.xr_trackers.end()) {  // the engine replaces a tracker of the same name
        ++engine.xr_replaced;
        unreference(it->second);
      }
      engine.xr_trackers[t->tracker_name] = t;
      t->refcount++;
    } else if (it != engine.xr_trackers.end() && it->second == t) {
      engine.xr_trackers.erase(it);
      if (unreference(t)) engine.errors.push_back("fake: XRServer dropped the last reference");
    }
  } else if (m == "get_tracker") {
    auto* slot = static_cast<Object**>(static_cast<void*>(ret));
    if (*slot) engine.errors.push_back("fake: get_tracker into a Ref slot that is not empty");
    auto it = engine.xr_trackers.find(v[0].s);
    *slot = it == engine.xr_trackers.end() ? nullptr : it->second;
    if (*slot) (*slot)->refcount++;
  } else if (m == "init_ref") {
    if (o->ref_initialized) engine.errors.push_back("fake: init_ref twice");
    o->ref_initialized = true;
    o->refcount++;
    *static_cast<uint8_t*>(static_cast<void*>(ret)) = 1;
  } else if (m == "reference") {
    o->refcount++;
    *static_cast<uint8_t*>(static_cast<void*>(ret)) = 1;
  } else if (m == "unreference") {
    *static_cast<uint8_t*>(static_cast<void*>(ret)) = unreference(o) ? 1 : 0;
  } else if (m == "set_tracker_name") {
    o->tracker_name = v[0].s;
  } else if (m == "set_tracker_hand") {
    o->tracker_hand = v[0].i;
  } else if (m == "set_hand_tracking_source") {
    o->hand_tracking_source = v[0].i;
  } else if (m == "set_has_tracking_data") {
    o->has_tracking_data = v[0].b;
  } else if (m == "set_hand_joint_flags") {
    if (joint_ok(v[0].i)) o->joint_flags[static_cast<size_t>(v[0].i)] = v[1].i;
  } else if (m == "set_hand_joint_transform") {
    if (joint_ok(v[0].i)) o->joint_transforms[static_cast<size_t>(v[0].i)] = v[1].xform;
  } else if (m == "set_pose") {
    if (v[0].s != "default") engine.errors.push_back("fake: set_pose of " + v[0].s);
    o->has_default_pose = true;
    o->default_pose = v[1].xform;
    o->default_pose_confidence = v[4].i;
  } else if (m == "invalidate_pose") {
    o->has_default_pose = false;
  }
}

void object_destroy(GDExtensionObjectPtr p) {
  Object* o = xr_object(p);
  if (!o || o->destroyed) {
    engine.errors.push_back("fake: object_destroy of an unknown or freed object");
    return;
  }
  if (o->refcount != 0) engine.errors.push_back("fake: object_destroy of a referenced object");
  o->destroyed = true;
  ++engine.xr_destroyed;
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
  if (*str_slot(name) == "XRServer")
    return static_cast<GDExtensionObjectPtr>(static_cast<void*>(&engine.xr_server));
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
      {"classdb_get_method_bind", 1, fp(classdb_get_method_bind)},
      {"object_method_bind_ptrcall", 1, fp(object_method_bind_ptrcall)},
      {"object_destroy", 1, fp(object_destroy)},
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
    case GDEXTENSION_VARIANT_TYPE_ARRAY: arr_unref(static_cast<Arr*>(v->p)); break;
    default: break;
  }
  var_nil(v);
}
Dict* dict_of(const void* slot) { return *static_cast<Dict* const*>(slot); }
Arr* array_of(const void* slot) { return *static_cast<Arr* const*>(slot); }
void array_new(void* slot) {
  arr_ctor0(static_cast<GDExtensionUninitializedTypePtr>(slot), nullptr);
}
void array_free(void* slot) { arr_dtor(static_cast<GDExtensionTypePtr>(slot)); }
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
