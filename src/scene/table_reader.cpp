// Typed reading of TOML tables with positions in every error.
//
// Suggestions use the optimal-string-alignment edit distance (insertions, deletions,
// substitutions and adjacent transpositions, each cost 1), so `stifness`, `stiffnes` and
// `stiffenss` all find `stiffness`.
#include "scene/table_reader.hpp"

#include "scene/toml_internal.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <fstream>
#include <cerrno>
#include <cstring>

namespace cardan {

namespace {

// Optimal-string-alignment distance between a and b.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

// The constraint a range imposes, as text: "> 0", ">= 0 and < 1".
std::string describe_range(const Range& r) {
  std::string out;
  if (r.min) out += std::string(r.min_open ? "> " : ">= ") + format_number(*r.min);
  if (r.max) out += std::string(out.empty() ? "" : " and ") + (r.max_open ? "< " : "<= ") + format_number(*r.max);
  return out;
}

// `a`, `b`, `c` for messages.
std::string join_quoted(std::span<const std::string_view> names) {
  std::string out;
  for (auto name : names) out += (out.empty() ? "`" : ", `") + std::string(name) + "`";
  return out;
}

[[noreturn]] void fail_node(const std::string& file, const toml::node& node, const std::string& key_path,
                            const std::string& message) {
  const SourceLocation at = locate(node.source(), file);
  throw SceneError(at.file, at.line, at.column, key_path, message);
}

void check_range(const std::string& file, const toml::node& node, const std::string& key_path, double x,
                 const Range& r) {
  const bool low = r.min && (r.min_open ? !(x > *r.min) : !(x >= *r.min));
  const bool high = r.max && (r.max_open ? !(x < *r.max) : !(x <= *r.max));
  if (low || high) fail_node(file, node, key_path, "must be " + describe_range(r) + " (got " + format_number(x) + ")");
}

double to_number(const std::string& file, const toml::node& node, const std::string& key_path, const Range& range) {
  double x = 0.0;
  if (auto i = node.as_integer()) x = static_cast<double>(i->get());
  else if (auto f = node.as_floating_point()) x = f->get();
  else fail_node(file, node, key_path, "expected a number, got " + describe_type(node));
  if (!std::isfinite(x)) fail_node(file, node, key_path, "must be finite (got " + format_number(x) + ")");
  check_range(file, node, key_path, x, range);
  return x;
}

std::string to_string(const std::string& file, const toml::node& node, const std::string& key_path, Choices choices) {
  const auto* s = node.as_string();
  if (!s) fail_node(file, node, key_path, "expected a string, got " + describe_type(node));
  const std::string& value = s->get();
  if (choices.names.empty() || std::find(choices.names.begin(), choices.names.end(), value) != choices.names.end())
    return value;
  std::vector<std::string> names(choices.names.begin(), choices.names.end());
  std::string message = "unknown value \"" + value + "\"";
  if (auto near = nearest_word(value, names)) message += ", did you mean \"" + *near + "\"?";
  fail_node(file, node, key_path, message + " (one of " + join_quoted(choices.names) + ")");
}

}  // namespace

std::optional<std::string> nearest_word(std::string_view word, std::span<const std::string> candidates) {
  // A unique candidate that starts with the word is what an abbreviation meant (`ortho`).
  std::optional<std::string> prefixed;
  int prefix_count = 0;
  for (const auto& c : candidates)
    if (word.size() >= 3 && c.size() > word.size() && c.starts_with(word)) prefixed = c, ++prefix_count;
  if (prefix_count == 1) return prefixed;

  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t dist = edit_distance(word, c);
    if (dist < best_distance) best_distance = dist, best = c;
  }
  // A typo changes a few characters; beyond that a "suggestion" is noise.
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (!best || best_distance > limit || best_distance >= std::max(word.size(), best->size())) return std::nullopt;
  return best;
}

std::string describe_type(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "nothing";
  }
}


TableReader::TableReader(const void* table, std::string prefix, std::string file)
    : table_(table), prefix_(std::move(prefix)), file_(std::move(file)) {}

std::string TableReader::path(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

bool TableReader::has(std::string_view key) { return node(key) != nullptr; }

const void* TableReader::node(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  return table_of(table_).get(key);
}

ValueType TableReader::type(std::string_view key) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return ValueType::none;
  switch (n->type()) {
    case toml::node_type::string: return ValueType::string;
    case toml::node_type::integer: return ValueType::integer;
    case toml::node_type::floating_point: return ValueType::floating;
    case toml::node_type::boolean: return ValueType::boolean;
    case toml::node_type::array: return ValueType::array;
    case toml::node_type::table: return ValueType::table;
    default: return ValueType::other;
  }
}

std::string TableReader::describe(std::string_view key) const {
  const toml::node* n = table_of(table_).get(key);
  return n ? describe_type(*n) : "nothing";
}

std::string TableReader::where_text() const {
  const SourceLocation at = locate(table_of(table_).source(), file_);
  return at.line > 0 ? at.file + ":" + std::to_string(at.line) : at.file;
}

std::vector<std::string> TableReader::keys() const {
  std::vector<std::pair<toml::source_position, std::string>> found;
  for (auto&& [k, v] : table_of(table_)) found.push_back({k.source().begin, std::string(k.str())});
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.first.line < b.first.line || (a.first.line == b.first.line && a.first.column < b.first.column);
  });
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

void TableReader::allow(std::initializer_list<std::string_view> keys) {
  for (auto k : keys) node(k);
}

namespace {
SourceLocation where(const void* table, std::string_view key, const std::string& file) {
  if (const toml::node* n = table_of(table).get(key)) return locate(n->source(), file);
  return locate(table_of(table).source(), file);
}
}  // namespace

void TableReader::fail(std::string_view key, const std::string& message) const {
  const SourceLocation at = where(table_, key, file_);
  throw SceneError(at.file, at.line, at.column, path(key), message);
}

void TableReader::fail(const std::string& message) const {
  const SourceLocation at = locate(table_of(table_).source(), file_);
  throw SceneError(at.file, at.line, at.column, prefix_, message);
}

std::string TableReader::message_at(std::string_view key, const std::string& message) const {
  const SourceLocation at = where(table_, key, file_);
  return format_location(at.file, at.line, at.column, path(key), message);
}

std::optional<double> TableReader::optional_number(std::string_view key, const Range& range) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  return to_number(file_, *n, path(key), range);
}

double TableReader::number(std::string_view key, double fallback, const Range& range) {
  return optional_number(key, range).value_or(fallback);
}

double TableReader::required_number(std::string_view key, const Range& range) {
  if (auto x = optional_number(key, range)) return *x;
  fail(key, "missing: a number is required here");
}

std::optional<std::int64_t> TableReader::optional_integer(std::string_view key, const Range& range) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  std::int64_t v = 0;
  if (auto i = n->as_integer()) {
    v = i->get();
  } else if (auto f = n->as_floating_point()) {
    // 1e8 is a natural way to write a large count; 2.5 is not a count.
    const double x = f->get();
    if (!(std::isfinite(x) && x == std::floor(x) && std::abs(x) < 9.2e18))
      fail_node(file_, *n, path(key), "expected an integer, got " + format_number(x));
    v = static_cast<std::int64_t>(x);
  } else {
    fail_node(file_, *n, path(key), "expected an integer, got " + describe_type(*n));
  }
  check_range(file_, *n, path(key), static_cast<double>(v), range);
  return v;
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, const Range& range) {
  return optional_integer(key, range).value_or(fallback);
}

std::optional<bool> TableReader::optional_boolean(std::string_view key) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  if (auto b = n->as_boolean()) return b->get();
  fail_node(file_, *n, path(key), "expected true or false, got " + describe_type(*n));
}

bool TableReader::boolean(std::string_view key, bool fallback) { return optional_boolean(key).value_or(fallback); }

std::optional<std::string> TableReader::optional_string(std::string_view key, Choices choices) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  return to_string(file_, *n, path(key), choices);
}

std::string TableReader::string(std::string_view key, std::string fallback, Choices choices) {
  if (auto s = optional_string(key, choices)) return *s;
  return fallback;
}

std::string TableReader::required_string(std::string_view key, Choices choices) {
  if (auto s = optional_string(key, choices)) return *s;
  fail(key, choices.names.empty() ? "missing: a string is required here"
                                  : "missing: one of " + join_quoted(choices.names) + " is required here");
}

std::optional<std::vector<double>> TableReader::optional_numbers(std::string_view key,
                                                                 std::optional<std::size_t> length,
                                                                 const Range& range) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) fail_node(file_, *n, path(key), "expected an array of numbers, got " + describe_type(*n));
  if (length && arr->size() != *length)
    fail_node(file_, *n, path(key), "expected " + std::to_string(*length) + " numbers, got " + std::to_string(arr->size()));
  std::vector<double> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i)
    out.push_back(to_number(file_, *arr->get(i), path(key) + "[" + std::to_string(i) + "]", range));
  return out;
}

std::vector<double> TableReader::numbers(std::string_view key, std::vector<double> fallback,
                                         std::optional<std::size_t> length, const Range& range) {
  if (auto v = optional_numbers(key, length, range)) return *v;
  return fallback;
}

std::optional<std::vector<std::vector<double>>> TableReader::optional_number_rows(std::string_view key, std::size_t length,
                                                                                const Range& range) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  const std::string shape = "an array of [" + std::string(length == 2 ? "x, y" : std::to_string(length) + " numbers") + "]";
  if (!arr) fail_node(file_, *n, path(key), "expected " + shape + ", got " + describe_type(*n));
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string item = path(key) + "[" + std::to_string(i) + "]";
    const auto* row = arr->get(i)->as_array();
    if (!row) fail_node(file_, *arr->get(i), item, "expected [" + std::to_string(length) + " numbers], got " + describe_type(*arr->get(i)));
    if (row->size() != length)
      fail_node(file_, *arr->get(i), item, "expected " + std::to_string(length) + " numbers, got " + std::to_string(row->size()));
    std::vector<double> v;
    for (std::size_t j = 0; j < row->size(); ++j)
      v.push_back(to_number(file_, *row->get(j), item + "[" + std::to_string(j) + "]", range));
    out.push_back(std::move(v));
  }
  return out;
}

std::optional<std::vector<std::string>> TableReader::optional_strings(std::string_view key, Choices choices) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) fail_node(file_, *n, path(key), "expected an array of strings, got " + describe_type(*n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i)
    out.push_back(to_string(file_, *arr->get(i), path(key) + "[" + std::to_string(i) + "]", choices));
  return out;
}

std::optional<TableReader> TableReader::table(std::string_view key) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return std::nullopt;
  const auto* t = n->as_table();
  if (!t) fail_node(file_, *n, path(key), "expected a table, got " + describe_type(*n));
  return TableReader(t, path(key), file_);
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  const auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return {};
  const auto* arr = n->as_array();
  if (!arr) fail_node(file_, *n, path(key), "expected an array of tables ([[" + path(key) + "]]), got " + describe_type(*n));
  std::vector<TableReader> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string item = path(key) + "[" + std::to_string(i) + "]";
    const auto* t = arr->get(i)->as_table();
    if (!t) fail_node(file_, *arr->get(i), item, "expected a table, got " + describe_type(*arr->get(i)));
    out.emplace_back(t, item, file_);
  }
  return out;
}

void TableReader::finish() const {
  const toml::key* first = nullptr;
  auto before = [](const toml::source_position& a, const toml::source_position& b) {
    return a.line < b.line || (a.line == b.line && a.column < b.column);
  };
  for (auto&& [k, v] : table_of(table_)) {
    if (std::find(known_.begin(), known_.end(), k.str()) != known_.end()) continue;
    if (!first || before(k.source().begin, first->source().begin)) first = &k;
  }
  if (!first) return;
  std::string message = "unknown key `" + std::string(first->str()) + "`";
  if (auto near = nearest_word(first->str(), known_)) {
    message += ", did you mean `" + *near + "`?";
  } else {
    std::vector<std::string_view> names(known_.begin(), known_.end());
    message += " (known keys here: " + join_quoted(names) + ")";
  }
  const SourceLocation at = locate(first->source(), file_);
  throw SceneError(at.file, at.line, at.column, path(first->str()), message);
}

}  // namespace cardan

namespace cardan {

struct TomlDocument::Impl {
  toml::table table;
  std::string file;
};

TomlDocument::TomlDocument() : impl_(std::make_unique<Impl>()) {}
TomlDocument::TomlDocument(TomlDocument&&) noexcept = default;
TomlDocument& TomlDocument::operator=(TomlDocument&&) noexcept = default;
TomlDocument::~TomlDocument() = default;

TomlDocument TomlDocument::parse_text(std::string_view text, const std::string& file) {
  TomlDocument doc;
  doc.impl_->file = file;
  try {
    doc.impl_->table = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw SceneError(file, e.source().begin.line, e.source().begin.column, "", std::string(e.description()));
  }
  return doc;
}

TomlDocument TomlDocument::parse_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path.string(), 0, 0, "", std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_text(text.str(), path.string());
}

TableReader TomlDocument::root() const { return TableReader(&impl_->table, "", impl_->file); }

}  // namespace cardan
