// Scene error formatting.
#include "scene/error.hpp"
#include "scene/toml_internal.hpp"

namespace cardan {

std::string format_location(const std::string& file, std::uint32_t line, std::uint32_t column,
                            const std::string& key, const std::string& message) {
  std::string out = file;
  if (line > 0) {
    out.append(":").append(std::to_string(line));
    if (column > 0) out.append(":").append(std::to_string(column));
  }
  out += ": ";
  if (!key.empty()) out += key + ": ";
  return out + message;
}

SceneError::SceneError(std::string file_, std::uint32_t line_, std::uint32_t column_, std::string key_,
                       std::string message_)
    : std::runtime_error(format_location(file_, line_, column_, key_, message_)),
      file(std::move(file_)),
      line(line_),
      column(column_),
      key(std::move(key_)),
      message(std::move(message_)) {}

SourceLocation locate(const toml::source_region& region, const std::string& fallback_file) {
  if (!region.path || region.path->empty()) return {fallback_file, region.begin.line, region.begin.column};
  const std::string& path = *region.path;
  // Positions inside the parsed `v = VALUE` of an override would mislead: name the argument only.
  if (path.starts_with(override_source_prefix)) return {path, 0, 0};
  return {path, region.begin.line, region.begin.column};
}

}  // namespace cardan
