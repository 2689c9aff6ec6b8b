#include "sandglass/io/overrides.hpp"

#include <cctype>

#include "sandglass/core/error.hpp"

namespace sg {
namespace {

// One step of a path: a map key, or a list index.
struct Step {
  bool is_index = false;
  std::string key;
  size_t index = 0;
  std::string shown;  // the path up to and including this step, for messages
};

[[noreturn]] void bad(const std::string& path, const std::string& key, const std::string& why) {
  throw InputError("--set " + path, 0, key, why);
}

std::vector<Step> parse_path(const std::string& path) {
  std::vector<Step> steps;
  std::string shown;
  size_t i = 0;
  const size_t n = path.size();
  if (n == 0) bad(path, "(path)", "empty path (expected --set PATH=VALUE)");
  while (i < n) {
    // a name
    size_t j = i;
    while (j < n && path[j] != '.' && path[j] != '[') ++j;
    if (j == i)
      bad(path, path, "empty name at character " + std::to_string(i + 1) + " of the path");
    Step s;
    s.key = path.substr(i, j - i);
    for (char ch : s.key)
      if (std::isspace(static_cast<unsigned char>(ch)) || ch == ']' || ch == '=')
        bad(path, path, "bad character in the name '" + s.key + "'");
    shown += (shown.empty() ? "" : ".") + s.key;
    s.shown = shown;
    steps.push_back(s);
    i = j;
    // indices
    while (i < n && path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos) bad(path, path, "'[' without ']'");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        bad(path, path, "list index '" + digits + "' is not a whole number >= 0");
      Step x;
      x.is_index = true;
      x.index = std::stoul(digits);
      shown += "[" + digits + "]";
      x.shown = shown;
      steps.push_back(x);
      i = close + 1;
    }
    if (i < n) {
      if (path[i] != '.') bad(path, path, "expected '.' or '[' after ']'");
      ++i;
      if (i == n) bad(path, path, "the path ends with '.'");
    }
  }
  return steps;
}

const char* kind_of(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a list";
  if (n.IsScalar()) return "a value";
  return "empty";
}

bool contains(const YAML::Node& tree, const YAML::Node& node) {
  if (!tree.IsDefined()) return false;
  if (tree.is(node)) return true;
  if (tree.IsSequence()) {
    for (const auto& e : tree)
      if (contains(e, node)) return true;
  } else if (tree.IsMap()) {
    for (const auto& kv : tree)
      if (contains(kv.first, node) || contains(kv.second, node)) return true;
  }
  return false;
}

}  // namespace

YAML::Node find_path(const YAML::Node& root, const std::string& path) {
  YAML::Node node;
  node.reset(root);  // reset, not =: assigning a node writes into the tree it refers to
  for (const Step& s : parse_path(path)) {
    if (s.is_index ? !node.IsSequence() || s.index >= node.size() : !node.IsMap())
      return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& at = node;  // const operator[]: a missing key is not inserted
    const YAML::Node next = s.is_index ? at[s.index] : at[s.key];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(next);
  }
  return node;
}

Override parse_override(const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos)
    throw InputError("--set " + arg, 0, arg, "expected PATH=VALUE (e.g. scenario.g_level=0.17)");
  Override o{arg.substr(0, eq), arg.substr(eq + 1)};
  parse_path(o.path);  // refuse a malformed path now, before any file is read
  return o;
}

std::vector<OverrideOrigin> apply_overrides(YAML::Node& root, const std::vector<Override>& list) {
  std::vector<OverrideOrigin> origins;
  for (const Override& o : list) {
    const std::vector<Step> steps = parse_path(o.path);
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::ParserException& e) {
      bad(o.path, o.path, "the value is not YAML: " + e.msg);
    }
    if (!root.IsMap()) bad(o.path, steps[0].shown, "the case file is not a mapping of keys");
    OverrideOrigin origin{"--set " + o.path, value, {}};
    // the key node of cur[key], to name this --set in errors about a key it created
    auto key_node = [](const YAML::Node& map, const std::string& key) {
      for (const auto& kv : map)
        if (kv.first.IsScalar() && kv.first.Scalar() == key) return YAML::Node(kv.first);
      return YAML::Node();
    };
    YAML::Node cur = root;  // a handle; reset() moves it, assignment would overwrite
    for (size_t k = 0; k < steps.size(); ++k) {
      const Step& s = steps[k];
      const bool last = k + 1 == steps.size();
      const std::string parent = k == 0 ? std::string("(top level)") : steps[k - 1].shown;
      if (s.is_index) {
        if (!cur.IsSequence())
          bad(o.path, s.shown,
              parent + " is " + kind_of(cur) + ", not a list: no index [" +
                  std::to_string(s.index) + "]");
        if (s.index >= cur.size())
          bad(o.path, s.shown,
              "index " + std::to_string(s.index) + " is out of range (" + parent + " has " +
                  std::to_string(cur.size()) + " entries)");
        if (last) {
          cur[s.index] = value;
        } else {
          YAML::Node next = cur[s.index];
          cur.reset(next);
        }
      } else {
        if (cur.IsNull() && k > 0) cur = YAML::Node(YAML::NodeType::Map);  // `key:` left empty
        if (!cur.IsMap())
          bad(o.path, s.shown,
              parent + " is " + kind_of(cur) + ", not a mapping: no key '" + s.key + "'" +
                  (cur.IsSequence() ? " (use an index, " + parent + "[0])" : ""));
        const bool made = !cur[s.key].IsDefined();
        if (last) {
          cur[s.key] = value;
        } else if (made) {
          cur[s.key] = YAML::Node(YAML::NodeType::Map);
        }
        if (made) {
          origin.made.push_back(key_node(cur, s.key));
          if (!last) origin.made.push_back(cur[s.key]);
        }
        if (!last) {
          YAML::Node next = cur[s.key];
          cur.reset(next);
        }
      }
    }
    origins.push_back(std::move(origin));
  }
  return origins;
}

const OverrideOrigin* override_origin(const std::vector<OverrideOrigin>& origins,
                                      const YAML::Node& node) {
  if (!node.IsDefined()) return nullptr;
  // a later override of the same key hides an earlier one: search from the last
  for (auto it = origins.rbegin(); it != origins.rend(); ++it) {
    if (contains(it->value, node)) return &*it;
    for (const YAML::Node& m : it->made)
      if (m.IsDefined() && m.is(node)) return &*it;
  }
  return nullptr;
}

}  // namespace sg
