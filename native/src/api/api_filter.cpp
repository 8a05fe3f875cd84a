// C shims: the standalone filter.
#include <cmath>
#include <memory>

#include "api/api_common.hpp"
#include "filter/conventions.hpp"

using steadyhand::Error;
using steadyhand::OrientationFilter;
using namespace steadyhand::api;

// The public macros pass the caller's sizeof; here the 0.1 symbols themselves are defined.
#undef sh_tracker_desc_init
#undef sh_filter_params_init

namespace {
Eigen::Vector3d vec(const float v[3]) { return Eigen::Vector3d(v[0], v[1], v[2]); }
bool finite3(const float v[3]) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
}  // namespace

extern "C" {

SH_API sh_result SH_CALL sh_filter_params_init_sized(sh_filter_params* params,
                                                     uint32_t struct_size) {
  return guard([&] {
    init_versioned(params, struct_size, steadyhand::default_abi_filter_params(), "params");
    return SH_OK;
  });
}

// The symbol of 0.1-style callers and bindings without the macro: the first released layout.
SH_API sh_result SH_CALL sh_filter_params_init(sh_filter_params* params) {
  return sh_filter_params_init_sized(params, min_struct_size<sh_filter_params>());
}

SH_API sh_result SH_CALL sh_filter_create(const sh_filter_params* params, sh_filter** out) {
  if (out) *out = nullptr;
  return guard([&] {
    require(out, "out");
    sh_filter_params p =
        params ? read_versioned(params, "params", steadyhand::default_abi_filter_params())
               : steadyhand::default_abi_filter_params();
    auto f = std::make_unique<sh_filter>(p);
    if (!HandleRegistry::insert(f.get(), HandleKind::kFilter)) {
      throw Error(SH_ERROR_LIMIT, "too many live trackers and filters (at most " +
                                      std::to_string(SH_MAX_HANDLES) + ")");
    }
    *out = f.release();
    return SH_OK;
  });
}

SH_API void SH_CALL sh_filter_destroy(sh_filter* filter) {
  // As sh_tracker_destroy: a handle that is not live is left alone without being read.
  if (!filter || !HandleRegistry::remove(filter, HandleKind::kFilter)) return;
  if (filter->magic != sh_filter::kMagic) return;  // corrupt: leak rather than crash
  filter->magic = 0;
  delete filter;
}

SH_API sh_result SH_CALL sh_filter_update(sh_filter* filter, const float gyro[3],
                                          const float accel[3], const float mag[3], double dt_s) {
  return guard([&] {
    auto& f = filter_of(filter);
    require(gyro, "gyro_rad_s");
    require(accel, "accel_m_s2");
    if (!std::isfinite(dt_s) || dt_s <= 0.0 || dt_s > 1.0) {
      throw Error(SH_ERROR_INVALID_ARGUMENT, "dt_s must be in (0, 1] s");
    }
    if (!finite3(gyro) || !finite3(accel) || (mag && !finite3(mag))) {
      throw Error(SH_ERROR_INVALID_ARGUMENT, "sample has a non-finite value; ignored");
    }
    Eigen::Vector3d m;
    if (mag) m = vec(mag);
    f.update(vec(gyro), vec(accel), mag ? &m : nullptr, dt_s);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_filter_update_batch(sh_filter* filter, uint32_t count,
                                                const float* gyro, const float* accel,
                                                const float* mag, const double* dt_s,
                                                double fixed_dt_s, sh_quat* out_orientation,
                                                uint32_t* out_processed) {
  if (out_processed) *out_processed = 0;
  return guard([&] {
    auto& f = filter_of(filter);
    if (count == 0) return SH_OK;
    require(gyro, "gyro_rad_s");
    require(accel, "accel_m_s2");
    if (!dt_s && !(std::isfinite(fixed_dt_s) && fixed_dt_s > 0.0 && fixed_dt_s <= 1.0)) {
      throw Error(SH_ERROR_INVALID_ARGUMENT, "fixed_dt_s must be in (0, 1] s when dt_s is NULL");
    }
    Eigen::Vector3d m;
    for (uint32_t k = 0; k < count; ++k) {
      const float* g = gyro + 3 * size_t{k};
      const float* a = accel + 3 * size_t{k};
      const float* b = mag ? mag + 3 * size_t{k} : nullptr;
      const double dt = dt_s ? dt_s[k] : fixed_dt_s;
      // The checks and the update of sh_filter_update, sample by sample.
      if (!std::isfinite(dt) || dt <= 0.0 || dt > 1.0) {
        throw Error(SH_ERROR_INVALID_ARGUMENT,
                    "sample " + std::to_string(k) + ": dt_s must be in (0, 1] s");
      }
      if (!finite3(g) || !finite3(a) || (b && !finite3(b))) {
        throw Error(SH_ERROR_INVALID_ARGUMENT,
                    "sample " + std::to_string(k) + " has a non-finite value");
      }
      if (b) m = vec(b);
      f.update(vec(g), vec(a), b ? &m : nullptr, dt);
      if (out_processed) *out_processed = k + 1;
      if (out_orientation) {
        out_orientation[k] =
            f.initialised() ? steadyhand::to_sh(f.orientation()) : sh_quat{0, 0, 0, 0};
      }
    }
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_filter_get_orientation(const sh_filter* filter, sh_quat* out) {
  return guard([&] {
    const auto& f = filter_of(filter);
    require(out, "out");
    if (!f.initialised()) {
      *out = sh_quat{0, 0, 0, 1};
      throw Error(SH_ERROR_NOT_READY, "the filter has not initialised yet (no still period)");
    }
    *out = steadyhand::to_sh(f.orientation());
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_filter_get_params(const sh_filter* filter, sh_filter_params* out) {
  return guard([&] {
    filter_of(filter);  // validates the handle
    write_versioned(out, filter->abi, "out");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_filter_set_params(sh_filter* filter, const sh_filter_params* params) {
  return guard([&] {
    auto& f = filter_of(filter);
    sh_filter_params p = read_versioned(params, "params", steadyhand::default_abi_filter_params());
    f.set_params(
        steadyhand::filter_params_from_abi(p));  // validates first: nothing changes on error
    filter->abi = p;
    filter->abi.struct_size = sizeof(sh_filter_params);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_filter_get_state(const sh_filter* filter, sh_filter_state* out) {
  return guard([&] {
    const auto& f = filter_of(filter);
    require(out, "out");
    sh_filter_state s;
    f.get_state(&s);
    write_versioned(out, s, "out");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_filter_reset(sh_filter* filter) {
  return guard([&] {
    filter_of(filter).reset();
    return SH_OK;
  });
}

}  // extern "C"
