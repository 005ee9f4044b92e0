// --set KEY=VALUE: overwrite one value of a parsed scene before it is read.
//
// KEY is a toml++-style path of bare keys and indices, `model.link[0].stiffness`, where `[*]`
// stands for every element of an array (`model.link[*].stiffness`). VALUE is a TOML literal,
// parsed as the document `v = VALUE`; the nodes keep `--set KEY=VALUE` as their source path, so
// errors found later, when the scene is read, name the override instead of a line of the file.
#include <cctype>
#include <memory>
#include <variant>

#include "scene/scene.hpp"
#include "scene/table_reader.hpp"
#include "scene/toml_internal.hpp"

namespace cardan {

namespace {

struct Wildcard {};
using Step = std::variant<std::string, std::size_t, Wildcard>;  // key, index, [*]

bool is_bare_key_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }

// `model.link[*].stiffness` -> {"model", "link", *, "stiffness"}; nullopt if malformed.
std::optional<std::vector<Step>> parse_path(std::string_view path) {
  std::vector<Step> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = i;
    while (j < path.size() && is_bare_key_char(path[j])) ++j;
    if (j == i) return std::nullopt;
    steps.emplace_back(std::string(path.substr(i, j - i)));
    i = j;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) return std::nullopt;
      const std::string_view inside = path.substr(i + 1, close - i - 1);
      if (inside == "*") {
        steps.emplace_back(Wildcard{});
      } else {
        if (inside.empty() || inside.size() > 9) return std::nullopt;
        std::size_t index = 0;
        for (char c : inside) {
          if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
          index = index * 10 + static_cast<std::size_t>(c - '0');
        }
        steps.emplace_back(index);
      }
      i = close + 1;
    }
    if (i == path.size()) break;
    if (path[i] != '.' || i + 1 == path.size()) return std::nullopt;
    ++i;
  }
  if (steps.empty()) return std::nullopt;
  return steps;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// A word that TOML would reject but a shell leaves behind from `method="fehlberg78"`.
bool is_bare_word(std::string_view s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s.front()))) return false;
  for (char c : s)
    if (!is_bare_key_char(c)) return false;
  return s != "true" && s != "false" && s != "inf" && s != "nan";
}

class Applier {
 public:
  Applier(std::string_view argument, std::string_view value)
      : origin_(std::string(override_source_prefix) + std::string(argument)),
        region_{{}, {}, std::make_shared<const std::string>(origin_)},
        value_(value) {}

  // Assigns the value at steps[i..] below `container`, whose own path is `here`.
  void assign(toml::node& container, const std::vector<Step>& steps, std::size_t i, const std::string& here) {
    const bool last = i + 1 == steps.size();
    if (const auto* key = std::get_if<std::string>(&steps[i])) {
      toml::table& table = *container.as_table();
      const std::string path = here.empty() ? *key : here + "." + *key;
      if (last) {
        // A new key is accepted here and validated when the scene is read.
        toml::table doc = fresh();
        doc.get("v")->visit([&](auto&& v) { table.insert_or_assign(toml::key(*key, region_), std::move(v)); });
        return;
      }
      toml::node* child = table.get(*key);
      if (!child) {
        std::vector<std::string> names;
        for (auto&& [k, v] : table) names.emplace_back(k.str());
        std::string message = "`" + path + "` does not exist";
        if (auto near = nearest_word(*key, names))
          message += ", did you mean `" + (here.empty() ? *near : here + "." + *near) + "`?";
        fail(message);
      }
      descend(*child, steps, i + 1, path);
      return;
    }
    toml::array& array = *container.as_array();
    auto at = [&](std::size_t index) {
      const std::string path = here + "[" + std::to_string(index) + "]";
      if (last) {
        toml::table doc = fresh();
        doc.get("v")->visit(
            [&](auto&& v) { array.replace(array.cbegin() + static_cast<std::ptrdiff_t>(index), std::move(v)); });
      } else {
        descend(*array.get(index), steps, i + 1, path);
      }
    };
    if (std::holds_alternative<Wildcard>(steps[i])) {
      for (std::size_t index = 0; index < array.size(); ++index) at(index);
      return;
    }
    const std::size_t index = std::get<std::size_t>(steps[i]);
    if (index >= array.size())
      fail("`" + here + "` has " + std::to_string(array.size()) + " entries, so index " + std::to_string(index) +
           " does not exist");
    at(index);
  }

  // Moves into `child` if it is the kind of container the next step needs.
  void descend(toml::node& child, const std::vector<Step>& steps, std::size_t i, const std::string& path) {
    const bool wants_table = std::holds_alternative<std::string>(steps[i]);
    if (wants_table && !child.is_table()) fail("`" + path + "` is " + describe_type(child) + ", not a table");
    if (!wants_table && !child.is_array()) fail("`" + path + "` is " + describe_type(child) + ", not an array");
    assign(child, steps, i, path);
  }

  // `v = VALUE`, parsed anew for every target: moved nodes keep their source, copies would not.
  toml::table fresh() {
    auto parsed = parse_value(value_);
    if (!parsed && is_bare_word(value_)) parsed = parse_value(std::string(1, '"').append(value_).append(1, '"'));
    if (!parsed) fail("`" + std::string(value_) + "` is not a TOML value (" + error_ + "); strings need quotes, "
                      "e.g. --set 'integrator.method=\"rk4\"'");
    return std::move(*parsed);
  }

  [[noreturn]] void fail(const std::string& message) const { throw SceneError(origin_, 0, 0, "", message); }

 private:
  std::optional<toml::table> parse_value(std::string_view text) {
    try {
      return toml::parse("v = " + std::string(text), origin_);
    } catch (const toml::parse_error& e) {
      error_ = std::string(e.description());
      return std::nullopt;
    }
  }

  std::string origin_;
  toml::source_region region_;
  std::string_view value_;
  std::string error_;
};

}  // namespace

void apply_override(toml::table& root, std::string_view key_eq_value) {
  const std::size_t eq = key_eq_value.find('=');
  const std::string origin = std::string(override_source_prefix) + std::string(key_eq_value);
  if (eq == std::string_view::npos)
    throw SceneError(origin, 0, 0, "", "expected KEY=VALUE, e.g. --set 'model.link[0].stiffness=36'");
  const std::string_view key = trim(key_eq_value.substr(0, eq));
  const std::string_view value = trim(key_eq_value.substr(eq + 1));
  const auto steps = parse_path(key);
  if (!steps || !std::holds_alternative<std::string>(steps->front()))
    throw SceneError(origin, 0, 0, "",
                     "`" + std::string(key) + "` is not a key path (bare keys, [index] or [*]: model.link[*].stiffness)");
  if (value.empty()) throw SceneError(origin, 0, 0, std::string(key), "missing value after `=`");
  Applier(key_eq_value, value).assign(root, *steps, 0, "");
}

}  // namespace cardan
