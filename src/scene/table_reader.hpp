// A typed, validating reader for one TOML table: the scene loader's, and that of the other TOML
// files cardan reads (hash libraries), through TomlDocument. toml++ stays behind this interface:
// no header outside src/scene includes it.
//
// Each getter records its key; finish() then rejects any key nobody asked for, suggesting the
// nearest known one. Every error is a SceneError naming file, line, column and full key path.
//
//   TomlDocument doc = TomlDocument::parse_file("tests/my.hashes");
//   TableReader root = doc.root();
//   double fov = root.number("fov", 45.0, Range::open(0, 180));
//   root.finish();
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/format.hpp"
#include "scene/error.hpp"

namespace cardan {

// Allowed interval of a number; each end optional and either closed (>=) or open (>).
struct Range {
  std::optional<double> min, max;
  bool min_open = false, max_open = false;

  static Range positive() { return {0.0, std::nullopt, true, false}; }          // > 0
  static Range non_negative() { return {0.0, std::nullopt, false, false}; }     // >= 0
  static Range at_least(double lo) { return {lo, std::nullopt, false, false}; } // >= lo
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }  // [lo, hi]
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }      // (lo, hi)
  static Range half_open(double lo, double hi) { return {lo, hi, false, true}; }// [lo, hi)
};

// The allowed values of a string key: a braced list or a constant std::array of names.
struct Choices {
  std::span<const std::string_view> names;
  Choices() = default;
  Choices(std::initializer_list<std::string_view> list) : names(list.begin(), list.size()) {}
  Choices(std::span<const std::string_view> list) : names(list) {}
  template <std::size_t N>
  Choices(const std::array<std::string_view, N>& list) : names(list) {}
};

// Nearest candidate by edit distance, if it is close enough to be a plausible typo.
std::optional<std::string> nearest_word(std::string_view word, std::span<const std::string> candidates);


// The type of a value, for keys that take more than one (inertia = [..] or "cylinder").
enum class ValueType { none, string, integer, floating, boolean, array, table, other };

class TableReader {
 public:
  // `table` (a toml::table) must outlive the reader; `prefix` is its key path (`""` for the
  // root, `output[2]`); `file` names the scene for nodes that carry no source path.
  TableReader(const void* table, std::string prefix, std::string file);

  // Whether the key is present (and marks it as known).
  bool has(std::string_view key);
  // The type of the key's value (marks it as known); none when absent.
  ValueType type(std::string_view key);
  // "a string", "an integer", "an array", ... as messages name the key's value.
  std::string describe(std::string_view key) const;

  // Numbers accept TOML integers and floats; they must be finite and inside `range`.
  std::optional<double> optional_number(std::string_view key, const Range& range = {});
  double number(std::string_view key, double fallback, const Range& range = {});
  double required_number(std::string_view key, const Range& range = {});

  // Integers accept floats with an integral value (1e8).
  std::optional<std::int64_t> optional_integer(std::string_view key, const Range& range = {});
  std::int64_t integer(std::string_view key, std::int64_t fallback, const Range& range = {});

  std::optional<bool> optional_boolean(std::string_view key);
  bool boolean(std::string_view key, bool fallback);

  // Strings, optionally restricted to `choices` (empty: any string).
  std::optional<std::string> optional_string(std::string_view key, Choices choices = {});
  std::string string(std::string_view key, std::string fallback, Choices choices = {});
  std::string required_string(std::string_view key, Choices choices = {});

  // An enumerated value by its name in `names` (indexed by the enum), with a did-you-mean.
  template <class E, std::size_t N>
  E choice(std::string_view key, E fallback, const std::array<std::string_view, N>& names) {
    const auto s = optional_string(key, Choices(names));
    if (!s) return fallback;
    std::size_t i = 0;
    while (names[i] != *s) ++i;
    return static_cast<E>(i);
  }

  // Arrays of numbers, of exactly `length` entries if given, each inside `range`.
  std::optional<std::vector<double>> optional_numbers(std::string_view key,
                                                      std::optional<std::size_t> length = {},
                                                      const Range& range = {});
  std::vector<double> numbers(std::string_view key, std::vector<double> fallback,
                              std::optional<std::size_t> length = {}, const Range& range = {});

  // An array of arrays of numbers (markers = [[x, y], ...]), each of `length` entries.
  std::optional<std::vector<std::vector<double>>> optional_number_rows(std::string_view key, std::size_t length,
                                                                       const Range& range = {});

  // Arrays of strings, each from `choices` if given.
  std::optional<std::vector<std::string>> optional_strings(std::string_view key, Choices choices = {});

  // A sub-table (`[camera.light]`), or nullopt if absent; the sub-reader has its own finish().
  std::optional<TableReader> table(std::string_view key);
  // An array of tables (`[[model.link]]`), one reader per entry (prefix `model.link[i]`); empty if absent.
  std::vector<TableReader> tables(std::string_view key);

  // Accept keys that are read elsewhere (they are not reported by finish()).
  void allow(std::initializer_list<std::string_view> keys);
  // Throws SceneError for the first key (in source order) that no getter or allow() named.
  void finish() const;

  // Error at the key's value, or at the table itself if the key is absent.
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  // Error at the table itself (keyed by the prefix).
  [[noreturn]] void fail(const std::string& message) const;
  // The same text as fail() would give, for SceneSpec::warnings.
  std::string message_at(std::string_view key, const std::string& message) const;

  // `prefix.key`, or `key` at the root.
  std::string path(std::string_view key) const;
  const std::string& prefix() const { return prefix_; }
  const std::string& file() const { return file_; }
  // "file:line" of the table itself, for messages about it.
  std::string where_text() const;
  // The keys present, in source order.
  std::vector<std::string> keys() const;
  // The toml::table read (for src/scene only).
  const void* raw() const { return table_; }

 private:
  const void* node(std::string_view key);
  const void* table_;
  std::string prefix_;
  std::string file_;
  std::vector<std::string> known_;
};

// A parsed TOML file that owns its tables (for files other than scenes: hash libraries).
class TomlDocument {
 public:
  // Parses text or a file; a syntax error is a SceneError with its line and column.
  static TomlDocument parse_text(std::string_view text, const std::string& file);
  static TomlDocument parse_file(const std::filesystem::path& path);
  TomlDocument(TomlDocument&&) noexcept;
  TomlDocument& operator=(TomlDocument&&) noexcept;
  ~TomlDocument();
  TableReader root() const;

 private:
  TomlDocument();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cardan
