// JSON out: nlohmann::json (Debian's nlohmann-json3-dev), with the one number rule cardan's
// files follow: doubles round-trip exactly, non-finite values become null.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace cardan::io {

using Json = nlohmann::ordered_json;   // keys stay in the order written

// The document as text, two-space indented, with a final newline.
std::string json_text(const Json& doc);

// Writes json_text(doc) to `path` through a temporary name renamed when complete.
void write_json(const std::filesystem::path& path, const Json& doc);

// A number for a document: null when not finite (JSON has no NaN or infinity).
Json json_number(double v);

}  // namespace cardan::io
