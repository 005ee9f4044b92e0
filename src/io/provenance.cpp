#include "io/provenance.hpp"

#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

namespace cardan::io {

namespace {

// Field names with a member of their own.
constexpr std::string_view kVersion = "cardan", kScene = "scene", kFingerprint = "fingerprint",
                           kResolved = "resolved";

// A value on one line: newlines would break CSV comments.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string resolved_key(const std::string& line) {
  const auto eq = line.find(" = ");
  return eq == std::string::npos ? line : line.substr(0, eq);
}

}  // namespace

std::optional<std::string> Provenance::get(std::string_view key) const {
  if (key == kVersion) return version;
  if (key == kScene) return scene;
  if (key == kFingerprint) return fingerprint;
  for (const auto& [k, v] : fields)
    if (k == key) return v;
  return std::nullopt;
}

void Provenance::set(std::string key, std::string value) {
  for (auto& [k, v] : fields)
    if (k == key) {
      v = std::move(value);
      return;
    }
  fields.emplace_back(std::move(key), std::move(value));
}

std::string csv_comment_lines(const Provenance& p) {
  std::string out;
  auto line = [&](std::string_view k, const std::string& v) {
    out.append("# ").append(k).append(": ").append(one_line(v)).append("\n");
  };
  line(kVersion, p.version);
  line(kScene, p.scene);
  line(kFingerprint, p.fingerprint);
  for (const auto& [k, v] : p.fields) line(k, v);
  for (const auto& r : p.resolved) line(kResolved, r);
  return out;
}

bool read_csv_comment_line(std::string_view line, Provenance& p) {
  if (!line.starts_with("# ")) return false;
  line.remove_prefix(2);
  const auto colon = line.find(": ");
  if (colon == std::string_view::npos) return false;
  const std::string key(line.substr(0, colon));
  std::string value(line.substr(colon + 2));
  if (!value.empty() && value.back() == '\r') value.pop_back();
  if (key == kVersion) p.version = value;
  else if (key == kScene) p.scene = value;
  else if (key == kFingerprint) p.fingerprint = value;
  else if (key == kResolved) p.resolved.push_back(value);
  else p.fields.emplace_back(key, value);
  return true;
}

std::string record_text(const Provenance& p) {
  std::string out;
  const std::string lines = csv_comment_lines(p);
  for (std::size_t at = 0; at < lines.size();) {
    const std::size_t nl = lines.find('\n', at);
    out.append(lines, at + 2, nl + 1 - (at + 2));
    at = nl + 1;
  }
  return out;
}

std::optional<Provenance> from_record_text(std::string_view text) {
  Provenance p;
  bool any = false;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t nl = text.find('\n', at);
    if (nl == std::string_view::npos) nl = text.size();
    if (read_csv_comment_line("# " + std::string(text.substr(at, nl - at)), p)) any = true;
    at = nl + 1;
  }
  if (!any) return std::nullopt;
  return p;
}

std::vector<std::pair<std::string, std::string>> png_text_chunks(const Provenance& p) {
  std::vector<std::pair<std::string, std::string>> out{
      {std::string(kVersion), p.version}, {std::string(kScene), p.scene}, {std::string(kFingerprint), p.fingerprint}};
  for (const auto& f : p.fields) out.push_back(f);
  std::string resolved;
  for (const auto& r : p.resolved) resolved.append(r).append("\n");
  if (!resolved.empty()) out.emplace_back(std::string(kResolved), resolved);
  return out;
}

Provenance from_png_text_chunks(const std::vector<std::pair<std::string, std::string>>& chunks) {
  Provenance p;
  for (const auto& [k, v] : chunks) {
    if (k == kVersion) p.version = v;
    else if (k == kScene) p.scene = v;
    else if (k == kFingerprint) p.fingerprint = v;
    else if (k == kResolved) {
      std::size_t start = 0;
      for (std::size_t nl; (nl = v.find('\n', start)) != std::string::npos; start = nl + 1)
        p.resolved.push_back(v.substr(start, nl - start));
      if (start < v.size()) p.resolved.push_back(v.substr(start));
    } else {
      p.fields.emplace_back(k, v);
    }
  }
  return p;
}

Json to_json(const Provenance& p) {
  Json j;
  j[std::string(kVersion)] = p.version;
  j[std::string(kScene)] = p.scene;
  j[std::string(kFingerprint)] = p.fingerprint;
  for (const auto& [k, v] : p.fields) j[k] = v;
  j[std::string(kResolved)] = p.resolved;
  return j;
}

Provenance from_json(const Json& j) {
  Provenance p;
  if (!j.is_object()) throw std::runtime_error("\"provenance\" is not an object");
  for (const auto& [k, v] : j.items()) {
    if (k == kResolved) {
      if (!v.is_array()) throw std::runtime_error("\"provenance.resolved\" is not an array");
      for (const auto& line : v) p.resolved.push_back(line.is_string() ? line.get<std::string>() : line.dump());
      continue;
    }
    const std::string value = v.is_string() ? v.get<std::string>() : v.dump();
    if (k == kVersion) p.version = value;
    else if (k == kScene) p.scene = value;
    else if (k == kFingerprint) p.fingerprint = value;
    else p.fields.emplace_back(k, value);
  }
  return p;
}

std::optional<Provenance> read_csv_provenance(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return read_csv_provenance(in);
}

std::optional<Provenance> read_csv_provenance(std::istream& in) {
  Provenance p;
  bool any = false;
  std::string line;
  // The header row, then the comment lines; the first other line ends them.
  for (int n = 0; std::getline(in, line); ++n) {
    if (read_csv_comment_line(line, p)) any = true;
    else if (n > 0) break;
  }
  if (!any) return std::nullopt;
  return p;
}

std::optional<Provenance> read_json_provenance(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return json_text_provenance(text, path.string());
}

std::optional<Provenance> json_text_provenance(std::string_view text, const std::string& name) {
  const std::string path = name;
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("provenance")) return std::nullopt;
  try {
    return from_json(doc["provenance"]);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::vector<std::string> differences(const Provenance& a, const Provenance& b) {
  std::vector<std::string> out;
  auto compare = [&](const std::string& key, const std::optional<std::string>& x, const std::optional<std::string>& y) {
    if (x != y) out.push_back(key + ": " + x.value_or("(none)") + " -> " + y.value_or("(none)"));
  };
  compare(std::string(kVersion), a.version, b.version);
  compare(std::string(kScene), a.scene, b.scene);
  std::vector<std::string> keys;
  for (const auto& f : a.fields) keys.push_back(f.first);
  for (const auto& f : b.fields)
    if (!a.get(f.first)) keys.push_back(f.first);
  for (const auto& k : keys) compare(k, a.get(k), b.get(k));
  std::map<std::string, std::string> ra, rb;
  for (const auto& l : a.resolved) ra[resolved_key(l)] = l;
  for (const auto& l : b.resolved) rb[resolved_key(l)] = l;
  for (const auto& [k, l] : ra) {
    auto it = rb.find(k);
    if (it == rb.end()) out.push_back(l + " -> (none)");
    else if (it->second != l) out.push_back(l + " -> " + it->second.substr(it->second.find(" = ") + 3));
  }
  for (const auto& [k, l] : rb)
    if (!ra.count(k)) out.push_back("(none) -> " + l);
  return out;
}

}  // namespace cardan::io
