#include "base/uri.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "base/error.hpp"

namespace steadyhand {
namespace {

[[noreturn]] void fail(const std::string& uri, const std::string& what) {
  throw_bad_uri(uri, what);
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decode(const std::string& uri, const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%') {
      if (i + 2 >= s.size()) fail(uri, "truncated %-escape");
      int hi = hex_value(s[i + 1]);
      int lo = hex_value(s[i + 2]);
      if (hi < 0 || lo < 0) fail(uri, "bad %-escape '" + s.substr(i, 3) + "'");
      out.push_back(static_cast<char>(hi * 16 + lo));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

}  // namespace

Uri Uri::parse(const std::string& text) {
  Uri u;
  u.text = text;
  if (text.empty()) fail(text, "empty");
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) fail(text, "control character");
  }
  size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0) fail(text, "missing scheme (expected scheme:...)");
  for (size_t i = 0; i < colon; ++i) {
    char c = text[i];
    bool ok = std::isalpha(static_cast<unsigned char>(c)) ||
              (i > 0 &&
               (std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.'));
    if (!ok) fail(text, "invalid scheme character '" + std::string(1, c) + "'");
    u.scheme.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  std::string rest = text.substr(colon + 1);
  std::string query;
  size_t q = rest.find('?');
  if (q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  if (rest.rfind("//", 0) == 0) {
    u.has_authority = true;
    rest = rest.substr(2);
    size_t slash = rest.find('/');
    std::string authority = rest.substr(0, slash);
    rest = slash == std::string::npos ? std::string() : rest.substr(slash);
    std::string host = authority;
    size_t pc = authority.rfind(':');
    if (!authority.empty() && authority[0] == '[') {
      size_t close = authority.find(']');
      if (close == std::string::npos) fail(text, "unterminated [ in host");
      host = authority.substr(1, close - 1);
      pc = authority.size() > close + 1 && authority[close + 1] == ':' ? close + 1
                                                                       : std::string::npos;
    } else if (pc != std::string::npos) {
      host = authority.substr(0, pc);
    }
    if (pc != std::string::npos) {
      std::string port = authority.substr(pc + 1);
      if (port.empty() || port.size() > 5) fail(text, "bad port '" + port + "'");
      for (char c : port) {
        if (!std::isdigit(static_cast<unsigned char>(c))) fail(text, "bad port '" + port + "'");
      }
      long v = std::strtol(port.c_str(), nullptr, 10);
      if (v < 1 || v > 65535) fail(text, "port out of range '" + port + "'");
      u.port = static_cast<uint16_t>(v);
    }
    if (host.empty()) fail(text, "empty host");
    u.host = decode(text, host);
  }
  u.path = decode(text, rest);
  if (!query.empty()) {
    size_t start = 0;
    while (start <= query.size()) {
      size_t amp = query.find('&', start);
      std::string item =
          query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
      if (item.empty()) fail(text, "empty query item");
      size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0) {
        fail(text, "query item '" + item + "' is not key=value");
      }
      u.query.emplace_back(decode(text, item.substr(0, eq)), decode(text, item.substr(eq + 1)));
      if (amp == std::string::npos) break;
      start = amp + 1;
    }
  }
  return u;
}

UriOptions::UriOptions(const Uri& uri) : uri_(uri) {
  for (const auto& [k, v] : uri.query) {
    if (values_.count(k) && duplicate_.empty()) duplicate_ = k;
    values_[k] = v;
    used_[k] = false;
  }
}

const std::string* UriOptions::find(const std::string& key) {
  auto it = values_.find(key);
  if (it == values_.end()) return nullptr;
  used_[key] = true;
  return &it->second;
}

bool UriOptions::has(const std::string& key) { return find(key) != nullptr; }

std::string UriOptions::get_string(const std::string& key, const std::string& fallback) {
  const std::string* v = find(key);
  return v ? *v : fallback;
}

double UriOptions::get_double(const std::string& key, double fallback, double min, double max) {
  const std::string* v = find(key);
  if (!v) return fallback;
  errno = 0;
  char* end = nullptr;
  double d = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || errno != 0 || !std::isfinite(d)) {
    fail(uri_.text, "key '" + key + "': '" + *v + "' is not a number");
  }
  if (d < min || d > max) {
    fail(uri_.text, "key '" + key + "': " + *v + " is out of range [" + std::to_string(min) + ", " +
                        std::to_string(max) + "]");
  }
  return d;
}

int64_t UriOptions::get_int(const std::string& key, int64_t fallback, int64_t min, int64_t max) {
  const std::string* v = find(key);
  if (!v) return fallback;
  errno = 0;
  char* end = nullptr;
  long long i = std::strtoll(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno != 0) {
    fail(uri_.text, "key '" + key + "': '" + *v + "' is not an integer");
  }
  if (i < min || i > max) {
    fail(uri_.text, "key '" + key + "': " + *v + " is out of range [" + std::to_string(min) + ", " +
                        std::to_string(max) + "]");
  }
  return i;
}

bool UriOptions::get_bool(const std::string& key, bool fallback) {
  const std::string* v = find(key);
  if (!v) return fallback;
  if (*v == "1" || *v == "true" || *v == "yes" || *v == "on") return true;
  if (*v == "0" || *v == "false" || *v == "no" || *v == "off") return false;
  fail(uri_.text, "key '" + key + "': '" + *v + "' is not a boolean (1/0/true/false)");
}

int UriOptions::get_choice(const std::string& key, int fallback,
                           std::initializer_list<const char*> choices) {
  const std::string* v = find(key);
  if (!v) return fallback;
  int i = 0;
  std::string list;
  for (const char* c : choices) {
    if (*v == c) return i;
    list += (i ? "|" : "") + std::string(c);
    ++i;
  }
  fail(uri_.text, "key '" + key + "': '" + *v + "' is not one of " + list);
}

std::vector<double> UriOptions::get_doubles(const std::string& key,
                                            const std::vector<double>& fallback, size_t count) {
  const std::string* v = find(key);
  if (!v) return fallback;
  std::vector<double> out;
  size_t start = 0;
  while (true) {
    size_t comma = v->find(',', start);
    std::string item =
        v->substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    errno = 0;
    double d = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || errno != 0 || !std::isfinite(d)) {
      fail(uri_.text, "key '" + key + "': '" + item + "' is not a number");
    }
    out.push_back(d);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() == 1 && count > 1) out.assign(count, out[0]);
  if (out.size() != count) {
    fail(uri_.text, "key '" + key + "': expected " + std::to_string(count) + " values");
  }
  return out;
}

void UriOptions::finish() const {
  if (!duplicate_.empty()) fail(uri_.text, "key '" + duplicate_ + "' given twice");
  for (const auto& [k, used] : used_) {
    if (!used) fail(uri_.text, "unknown key '" + k + "' for scheme '" + uri_.scheme + "'");
  }
}

void throw_bad_uri(const std::string& uri_text, const std::string& what) {
  throw Error(SH_ERROR_URI, "bad source URI '" + uri_text + "': " + what);
}

}  // namespace steadyhand
