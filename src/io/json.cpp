#include "io/json.hpp"

#include <cmath>

#include "io/atomic_file.hpp"

namespace cardan::io {

std::string json_text(const Json& doc) { return doc.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

void write_json(const std::filesystem::path& path, const Json& doc) {
  AtomicFile file(path);
  file.stream() << json_text(doc);
  file.commit();
}

Json json_number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace cardan::io
