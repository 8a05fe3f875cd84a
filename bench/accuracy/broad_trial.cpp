#include "broad_trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <zlib.h>
#include <nlohmann/json.hpp>

namespace steadyhand::bench {
namespace {

namespace fs = std::filesystem;

// MAT 5.0 data types and array classes (MATLAB's "MAT-File Format" document).
enum : uint32_t {
  miINT8 = 1,
  miUINT8 = 2,
  miINT16 = 3,
  miUINT16 = 4,
  miINT32 = 5,
  miUINT32 = 6,
  miSINGLE = 7,
  miDOUBLE = 9,
  miINT64 = 12,
  miUINT64 = 13,
  miMATRIX = 14,
  miCOMPRESSED = 15,
};
constexpr uint32_t kClassChar = 4, kClassDouble = 6, kClassUint64 = 15;
constexpr size_t kMaxInflated = size_t{1} << 30;  // refuse more than 1 GiB per variable

struct Fail {
  std::string file;
  [[noreturn]] void operator()(const std::string& what) const {
    throw std::runtime_error(file + ": " + what);
  }
};

uint32_t rd32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

struct Element {
  uint32_t type = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

/// Reads one data element tag at buf[pos] (normal or small format), advances pos past its
/// padded end.
Element next_element(const std::vector<uint8_t>& buf, size_t& pos, const Fail& fail, bool pad) {
  if (buf.size() - pos < 8) fail("truncated data element tag");
  uint32_t first = rd32(&buf[pos]);
  Element e;
  if ((first >> 16) != 0) {  // small data element: 2-byte size, 2-byte type, 4 bytes of data
    e.type = first & 0xFFFFu;
    e.size = first >> 16;
    if (e.size > 4) fail("malformed small data element");
    e.data = &buf[pos + 4];
    pos += 8;
    return e;
  }
  e.type = first;
  e.size = rd32(&buf[pos + 4]);
  pos += 8;
  if (e.size > buf.size() - pos) fail("data element runs past the end of the file");
  e.data = &buf[pos];
  size_t padded =
      pad && e.type != miCOMPRESSED ? (e.size + 7) / 8 * 8 : e.size;  // compressed: unpadded
  pos += std::min(padded, buf.size() - pos);
  return e;
}

std::vector<uint8_t> inflate_all(const uint8_t* data, size_t size, const Fail& fail) {
  std::vector<uint8_t> out(std::max<size_t>(size * 4, 4096));
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) fail("zlib initialisation failed");
  zs.next_in = const_cast<Bytef*>(data);
  zs.avail_in = static_cast<uInt>(std::min<size_t>(size, std::numeric_limits<uInt>::max()));
  size_t produced = 0;
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    if (produced == out.size()) {
      if (out.size() >= kMaxInflated) {
        inflateEnd(&zs);
        fail("a compressed variable inflates to more than 1 GiB");
      }
      out.resize(std::min(out.size() * 2, kMaxInflated));
    }
    zs.next_out = out.data() + produced;
    zs.avail_out = static_cast<uInt>(
        std::min<size_t>(out.size() - produced, std::numeric_limits<uInt>::max()));
    size_t before = zs.avail_out;
    rc = inflate(&zs, Z_NO_FLUSH);
    produced += before - zs.avail_out;
    if (rc == Z_STREAM_END) break;
    if (rc != Z_OK && rc != Z_BUF_ERROR) {
      inflateEnd(&zs);
      fail("corrupt compressed data (zlib error " + std::to_string(rc) + ")");
    }
    if (rc == Z_BUF_ERROR && zs.avail_in == 0) {
      inflateEnd(&zs);
      fail("truncated compressed data");
    }
  }
  inflateEnd(&zs);
  out.resize(produced);
  return out;
}

template <typename T>
void convert(const Element& e, std::vector<double>& out, size_t n, const Fail& fail) {
  if (e.size != n * sizeof(T)) fail("matrix data size does not match its dimensions");
  out.resize(n);
  for (size_t i = 0; i < n; ++i) {
    T v;
    std::memcpy(&v, e.data + i * sizeof(T), sizeof(T));
    out[i] = static_cast<double>(v);
  }
}

/// Parses one miMATRIX body; returns false for arrays that are not real numeric matrices.
bool parse_matrix(const std::vector<uint8_t>& buf, std::string& name, MatArray& arr,
                  const Fail& fail) {
  size_t pos = 0;
  Element flags = next_element(buf, pos, fail, true);
  if (flags.type != miUINT32 || flags.size != 8) fail("matrix without array flags");
  uint32_t f0 = rd32(flags.data);
  uint32_t cls = f0 & 0xFFu;
  bool complex = (f0 & 0x800u) != 0;
  Element dims = next_element(buf, pos, fail, true);
  if (dims.type != miINT32 || dims.size < 8 || dims.size % 4 != 0)
    fail("matrix without dimensions");
  Element nm = next_element(buf, pos, fail, true);
  if (nm.type != miINT8) fail("matrix without a name");
  name.assign(reinterpret_cast<const char*>(nm.data), nm.size);
  if (cls < kClassDouble || cls > kClassUint64 || complex || cls == kClassChar) return false;
  size_t ndims = dims.size / 4;
  if (ndims != 2) return false;
  int32_t r, c;
  std::memcpy(&r, dims.data, 4);
  std::memcpy(&c, dims.data + 4, 4);
  if (r < 0 || c < 0) fail("negative matrix dimension for '" + name + "'");
  arr.rows = static_cast<size_t>(r);
  arr.cols = static_cast<size_t>(c);
  size_t n = arr.rows * arr.cols;
  Element pr = next_element(buf, pos, fail, true);
  switch (pr.type) {
    case miDOUBLE: convert<double>(pr, arr.data, n, fail); break;
    case miSINGLE: convert<float>(pr, arr.data, n, fail); break;
    case miINT8: convert<int8_t>(pr, arr.data, n, fail); break;
    case miUINT8: convert<uint8_t>(pr, arr.data, n, fail); break;
    case miINT16: convert<int16_t>(pr, arr.data, n, fail); break;
    case miUINT16: convert<uint16_t>(pr, arr.data, n, fail); break;
    case miINT32: convert<int32_t>(pr, arr.data, n, fail); break;
    case miUINT32: convert<uint32_t>(pr, arr.data, n, fail); break;
    case miINT64: convert<int64_t>(pr, arr.data, n, fail); break;
    case miUINT64: convert<uint64_t>(pr, arr.data, n, fail); break;
    default: fail("unsupported data type " + std::to_string(pr.type) + " for '" + name + "'");
  }
  return true;
}

}  // namespace

std::map<std::string, MatArray> read_mat_file(const std::string& path) {
  Fail fail{path};
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open");
  std::vector<uint8_t> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (file.size() < 128 || std::memcmp(file.data(), "MATLAB 5.0 MAT-file", 19) != 0) {
    fail("not a MATLAB 5.0 MAT-file");
  }
  if (file[126] != 'I' || file[127] != 'M') fail("big-endian MAT-files are not supported");
  std::map<std::string, MatArray> vars;
  size_t pos = 128;
  while (pos < file.size()) {
    Element e = next_element(file, pos, fail, true);
    std::vector<uint8_t> body;
    if (e.type == miCOMPRESSED) {
      std::vector<uint8_t> inner = inflate_all(e.data, e.size, fail);
      size_t ipos = 0;
      Element m = next_element(inner, ipos, fail, false);
      if (m.type != miMATRIX) continue;
      body.assign(m.data, m.data + m.size);
    } else if (e.type == miMATRIX) {
      body.assign(e.data, e.data + e.size);
    } else {
      continue;
    }
    std::string name;
    MatArray arr;
    if (parse_matrix(body, name, arr, fail)) vars[name] = std::move(arr);
  }
  return vars;
}

bool BroadTrial::counts(size_t k) const {
  if (!movement[k]) return false;
  const auto& q = opt_quat[k];
  double n = 0;
  for (double v : q) {
    if (!std::isfinite(v)) return false;
    n += v * v;
  }
  return n > 0.5;
}

BroadTrial load_broad_trial(const std::string& dir, const std::string& name) {
  std::string path = (fs::path(dir) / (name + ".mat")).string();
  Fail fail{path};
  auto vars = read_mat_file(path);
  auto get = [&](const char* var, size_t cols) -> const MatArray& {
    auto it = vars.find(var);
    if (it == vars.end()) fail(std::string("variable '") + var + "' is missing");
    if (it->second.cols != cols) {
      fail(std::string("variable '") + var + "' has " + std::to_string(it->second.cols) +
           " columns, expected " + std::to_string(cols));
    }
    return it->second;
  };
  const MatArray& g = get("imu_gyr", 3);
  const MatArray& a = get("imu_acc", 3);
  const MatArray& m = get("imu_mag", 3);
  const MatArray& q = get("opt_quat", 4);
  MatArray mv = vars.count("movement") ? vars["movement"] : MatArray{};
  if (mv.rows == 1 && mv.cols > 1) std::swap(mv.rows, mv.cols);  // either orientation
  if (mv.cols != 1) fail("variable 'movement' is missing or not a vector");
  const MatArray& rate = get("sampling_rate", 1);
  size_t n = g.rows;
  if (n == 0) fail("no samples");
  if (a.rows != n || m.rows != n || q.rows != n || mv.rows != n) {
    fail("imu_gyr, imu_acc, imu_mag, opt_quat and movement differ in length");
  }
  if (rate.data.empty() || !std::isfinite(rate.data[0]) || rate.data[0] <= 0) {
    fail("sampling_rate is not a positive number");
  }
  BroadTrial t;
  t.name = name;
  t.rate_hz = rate.data[0];
  t.gyr.resize(n);
  t.acc.resize(n);
  t.mag.resize(n);
  t.opt_quat.resize(n);
  t.movement.resize(n);
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < 3; ++i) {
      t.gyr[k][i] = g.at(k, i);
      t.acc[k][i] = a.at(k, i);
      t.mag[k][i] = m.at(k, i);
    }
    for (size_t i = 0; i < 4; ++i) t.opt_quat[k][i] = q.at(k, i);
    t.movement[k] = mv.data[k] != 0 ? 1 : 0;
  }
  return t;
}

BroadIndex index_broad_dir(const std::string& dir) {
  BroadIndex idx;
  std::string jpath = (fs::path(dir) / "trials.json").string();
  std::ifstream in(jpath);
  if (!in) throw std::runtime_error(jpath + ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(jpath + ": " + e.what());
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".mat") idx.trials.push_back(entry.path().stem().string());
  }
  std::sort(idx.trials.begin(), idx.trials.end());
  for (const auto& name : idx.trials) {
    const auto* groups =
        j.contains("trials") && j["trials"].contains(name) && j["trials"][name].contains("groups")
            ? &j["trials"][name]["groups"]
            : nullptr;
    if (!groups || !groups->is_array()) {
      throw std::runtime_error(jpath + ": no groups for trial '" + name + "'");
    }
    std::string grp;
    for (const auto& gname : *groups) {
      if (gname == "undisturbed" || gname == "disturbed") grp = gname.get<std::string>();
    }
    if (grp.empty()) throw std::runtime_error(jpath + ": trial '" + name + "' is in neither group");
    idx.group[name] = grp;
  }
  return idx;
}

bool broad_dir_present(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::exists(fs::path(dir) / "trials.json", ec);
}

}  // namespace steadyhand::bench
