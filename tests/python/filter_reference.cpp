// The reference for the Python package's filter test: the same inputs through the C API's
// per-sample path (sh_filter_update + sh_filter_get_orientation), not the batch call the
// package uses. Input (little-endian binary): u32 count, u32 has_mag, u32 mode (sh_filter_mode),
// then count rows of 10 float64: gyro (rad/s) x3, accel (m/s^2) x3, mag (uT) x3, dt (s). The
// values are converted to float32 here, as the package does. Output: count rows of 4 float32,
// the orientation x y z w after each sample (zeros before the filter has initialised).
//   filter_reference IN OUT
#include <cstdint>
#include <cstdio>
#include <vector>

#include "steadyhand/steadyhand.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: filter_reference IN OUT\n");
    return 2;
  }
  std::FILE* in = std::fopen(argv[1], "rb");
  if (!in) {
    std::perror(argv[1]);
    return 1;
  }
  uint32_t head[3];
  if (std::fread(head, sizeof head, 1, in) != 1) {
    std::fprintf(stderr, "filter_reference: short header\n");
    return 1;
  }
  const uint32_t count = head[0];
  std::vector<double> rows(static_cast<size_t>(count) * 10);
  if (std::fread(rows.data(), sizeof(double), rows.size(), in) != rows.size()) {
    std::fprintf(stderr, "filter_reference: short data\n");
    return 1;
  }
  std::fclose(in);
  sh_filter_params p;
  sh_filter_params_init(&p);
  p.mode = static_cast<sh_filter_mode>(head[2]);
  sh_filter* f = nullptr;
  if (sh_filter_create(&p, &f) != SH_OK) {
    std::fprintf(stderr, "filter_reference: %s\n", sh_get_last_error_message());
    return 1;
  }
  std::vector<float> out(static_cast<size_t>(count) * 4, 0.0f);
  for (uint32_t k = 0; k < count; ++k) {
    const double* r = &rows[static_cast<size_t>(k) * 10];
    float g[3], a[3], m[3];
    for (int i = 0; i < 3; ++i) {
      g[i] = static_cast<float>(r[i]);
      a[i] = static_cast<float>(r[3 + i]);
      m[i] = static_cast<float>(r[6 + i]);
    }
    if (sh_filter_update(f, g, a, head[1] ? m : nullptr, r[9]) != SH_OK) {
      std::fprintf(stderr, "filter_reference: sample %u: %s\n", k, sh_get_last_error_message());
      return 1;
    }
    sh_quat q;
    if (sh_filter_get_orientation(f, &q) == SH_OK) {
      out[k * 4 + 0] = q.x;
      out[k * 4 + 1] = q.y;
      out[k * 4 + 2] = q.z;
      out[k * 4 + 3] = q.w;
    }
  }
  sh_filter_destroy(f);
  std::FILE* o = std::fopen(argv[2], "wb");
  if (!o || std::fwrite(out.data(), sizeof(float), out.size(), o) != out.size()) {
    std::perror(argv[2]);
    return 1;
  }
  std::fclose(o);
  return 0;
}
