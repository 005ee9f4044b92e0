// Where a file came from, recorded in every file cardan writes and read back by `cardan info`,
// `merge` and `render --resume`:
//   - the cardan version that wrote it (io/version.hpp),
//   - the scene file and the fingerprint of the fully resolved scene (every value after defaults
//     and --set, in canonical form, hashed: scene/canonical.hpp), and the resolved lines,
//   - what else decides the content (a sweep's values and shard, an output's name and keys).
//
// How each format carries it:
//   CSV   comment lines right after the header row (numpy.genfromtxt(names=True, comments='#')
//         takes its names from the first line, commented or not, so the header must come first;
//         pandas.read_csv(comment='#') and numpy.loadtxt(skiprows=1) read the rest):
//           t,phi1,...
//           # cardan: 0.1.0+bc449a0
//           # scene: scenes/double.toml
//           # fingerprint: 3f2a...
//           # sweep.values: 33,33.5
//           # resolved: model.omega = 0.5
//   PNG   tEXt chunks "cardan", "scene", "fingerprint", one per field, and "resolved" (the lines).
//   JSON  a top-level "provenance" object with the same fields ("resolved" an array of lines).
//   mp4, webm, gif, PDF, SVG: the record as text, one "key: value" line each in the CSV order
//         (record_text), in the file's own place for it: a video's "comment" tag, a PDF's
//         /Keywords, an SVG's <metadata> element (output/video_sink.hpp, output/figure_file.hpp).
#pragma once

#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/json.hpp"

namespace cardan::io {

struct Provenance {
  std::string version;                                        // cardan version
  std::string scene;                                          // scene file, as given
  std::string fingerprint;                                    // 64 hex digits
  std::vector<std::pair<std::string, std::string>> fields;    // further keys, in order
  std::vector<std::string> resolved;                          // canonical "key = value" lines

  // The value of a field (version, scene and fingerprint by name too), or nullopt.
  std::optional<std::string> get(std::string_view key) const;
  // Sets (or replaces) a field.
  void set(std::string key, std::string value);
};

// The comment lines of a CSV file (each ending in '\n').
std::string csv_comment_lines(const Provenance& p);

// Folds one CSV comment line ("# key: value", without the newline) into `p`; false when the
// line is not a provenance line.
bool read_csv_comment_line(std::string_view line, Provenance& p);

// The record as text: the CSV comment lines without their "# ", each ending in '\n'; and back
// (lines that are not "key: value" are skipped; nullopt when none is).
std::string record_text(const Provenance& p);
std::optional<Provenance> from_record_text(std::string_view text);

// PNG text chunks (keyword, text).
std::vector<std::pair<std::string, std::string>> png_text_chunks(const Provenance& p);
Provenance from_png_text_chunks(const std::vector<std::pair<std::string, std::string>>& chunks);

// The "provenance" object of a JSON file.
Json to_json(const Provenance& p);
Provenance from_json(const Json& j);

// Reads the comment lines of a CSV file (up to the first data row); nullopt when it has none.
// Throws std::runtime_error naming the file when it cannot be read.
std::optional<Provenance> read_csv_provenance(const std::filesystem::path& path);
std::optional<Provenance> read_csv_provenance(std::istream& in);

// The "provenance" object of a JSON file, or nullopt; throws naming the file on bad JSON.
std::optional<Provenance> read_json_provenance(const std::filesystem::path& path);
// The same for JSON text; `name` names it in errors.
std::optional<Provenance> json_text_provenance(std::string_view text, const std::string& name);

// The lines where two records differ ("key: a -> b", resolved lines by their key), for messages.
std::vector<std::string> differences(const Provenance& a, const Provenance& b);

}  // namespace cardan::io
