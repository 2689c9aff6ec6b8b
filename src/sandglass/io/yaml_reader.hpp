#pragma once
// The case parser's reading kit (internal to io/): a Reader that turns YAML nodes into checked
// values and throws InputError naming file, line, key and reason.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/core/vec3.hpp"
#include "sandglass/io/overrides.hpp"
#include "sandglass/io/units.hpp"

namespace sg::caseio {

// yaml-cpp throws on Type() of a missing key's node; these are safe on any node.
inline bool is_seq(const YAML::Node& n) {
  return n.IsDefined() && n.IsSequence();
}
inline bool is_map(const YAML::Node& n) {
  return n.IsDefined() && n.IsMap();
}
inline bool is_scalar(const YAML::Node& n) {
  return n.IsDefined() && n.IsScalar();
}

// Reads one YAML document with file/line/key context for every error.
class Reader {
 public:
  explicit Reader(std::string file, std::vector<OverrideOrigin> origins = {})
      : file_(std::move(file)), origins_(std::move(origins)) {}

  // An error at a node that came from a `--set PATH=VALUE` names that `--set` instead of a line.
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& why) const {
    if (const OverrideOrigin* o = override_origin(origins_, at))
      throw InputError(o->label, 0, key, why);
    const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
    throw InputError(file_, line, key, why);
  }

  void expect_map(const YAML::Node& n, const std::string& key) const {
    if (!is_map(n)) fail(n, key, "expected a mapping of keys");
  }
  void expect_seq(const YAML::Node& n, const std::string& key) const {
    if (!is_seq(n)) fail(n, key, "expected a list");
  }

  // Keys of map n must be scalars and unique (YAML itself lets a repeated key pass silently).
  void check_unique(const YAML::Node& n, const std::string& path) const {
    expect_map(n, path.empty() ? "(top level)" : path);
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!is_scalar(kv.first))
        fail(kv.first, path.empty() ? "(key)" : path, "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) fail(kv.first, join(path, k), "key given twice");
    }
  }

  // Every key of map n must be in allowed, and given once.
  void check_keys(const YAML::Node& n, const std::string& path,
                  std::initializer_list<const char*> allowed) const {
    check_unique(n, path);
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }) ==
          allowed.end()) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(kv.first, join(path, k), "unknown key (allowed here: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double scalar(const YAML::Node& v, const std::string& key, Dim dim) const {
    if (!is_scalar(v)) fail(v, key, std::string("expected one value of ") + dim_name(dim));
    std::string why;
    const auto q = parse_quantity(v.Scalar(), dim, why);
    if (!q) fail(v, key, why);
    return *q;
  }

  double number(const YAML::Node& parent, const std::string& path, const char* key, Dim dim) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) fail(parent, join(path, key), "missing required key");
    return scalar(v, join(path, key), dim);
  }
  double number_or(const YAML::Node& parent, const std::string& path, const char* key, Dim dim,
                   double fallback) const {
    const YAML::Node v = parent[key];
    return v.IsDefined() ? scalar(v, join(path, key), dim) : fallback;
  }

  Vec3 vec3(const YAML::Node& v, const std::string& key, Dim dim) const {
    if (!is_seq(v) || v.size() != 3) fail(v, key, "expected a list of 3 numbers [x, y, z]");
    return {scalar(v[0], key, dim), scalar(v[1], key, dim), scalar(v[2], key, dim)};
  }
  Vec3 vec3_or(const YAML::Node& parent, const std::string& path, const char* key, Dim dim,
               Vec3 fallback) const {
    const YAML::Node v = parent[key];
    return v.IsDefined() ? vec3(v, join(path, key), dim) : fallback;
  }

  std::string text(const YAML::Node& parent, const std::string& path, const char* key) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) fail(parent, join(path, key), "missing required key");
    if (!is_scalar(v)) fail(v, join(path, key), "expected a text value");
    return v.Scalar();
  }
  bool flag_or(const YAML::Node& parent, const std::string& path, const char* key,
               bool fallback) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) return fallback;
    if (is_scalar(v)) {
      const std::string s = v.Scalar();
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    fail(v, join(path, key), "expected true or false");
  }
  int64_t integer_or(const YAML::Node& parent, const std::string& path, const char* key,
                     int64_t fallback) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) return fallback;
    try {
      if (is_scalar(v)) return v.as<int64_t>();
    } catch (const YAML::Exception&) {
    }
    fail(v, join(path, key), "expected a whole number");
  }

  const std::string& file() const { return file_; }
  const std::vector<OverrideOrigin>& origins() const { return origins_; }

  // A keyword from a fixed table (a sub-model, a profile): its value, or an error listing them.
  template <class E>
  E choice(const YAML::Node& parent, const std::string& path, const char* key, const char* what,
           std::initializer_list<std::pair<const char*, E>> table) const {
    return choice_in<E>(parent, path, key, what, table);
  }
  // The same from a table of rows {name, id} (contact/laws.hpp: kAdhesionNames, kRollingNames).
  template <class Row, size_t N>
  auto choice(const YAML::Node& parent, const std::string& path, const char* key,
              const char* what, const Row (&table)[N]) const {
    return choice_in<decltype(table[0].id)>(parent, path, key, what, table);
  }

 private:
  template <class E, class Table>
  E choice_in(const YAML::Node& parent, const std::string& path, const char* key,
              const char* what, const Table& table) const {
    const std::string v = text(parent, path, key);
    std::string list;
    for (const auto& [name, value] : table) {
      if (v == name) return value;
      list += std::string(list.empty() ? "" : ", ") + name;
    }
    fail(parent[key], join(path, key),
         "unknown " + std::string(what) + " '" + v + "' (" + list + ")");
  }

  std::string file_;
  std::vector<OverrideOrigin> origins_;
};

// range checks with the rule in the message
inline void require(const Reader& rd, bool ok, const YAML::Node& at, const std::string& key,
                    const std::string& why) {
  if (!ok) rd.fail(at, key, why);
}

inline std::string fmt_num(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

}  // namespace sg::caseio
