#include "output/pdf_info.hpp"

#include <cstring>
#include <stdexcept>
#include <string_view>

#include <zlib.h>

namespace cardan::output {

namespace {

bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\f' || c == '\0'; }
bool is_delimiter(char c) { return std::strchr("()<>[]{}/%", c) != nullptr && c != '\0'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

class Parser {
 public:
  Parser(std::string_view text, std::size_t at) : s_(text), at_(at) {}

  std::size_t at() const { return at_; }

  void skip_space() {
    while (at_ < s_.size()) {
      if (is_space(s_[at_])) ++at_;
      else if (s_[at_] == '%')
        while (at_ < s_.size() && s_[at_] != '\n' && s_[at_] != '\r') ++at_;
      else break;
    }
  }

  // An unsigned integer token, or nullopt (position unchanged).
  std::optional<long long> integer() {
    skip_space();
    std::size_t i = at_;
    long long v = 0;
    while (i < s_.size() && is_digit(s_[i]) && v < (1LL << 50)) v = v * 10 + (s_[i++] - '0');
    if (i == at_ || (i < s_.size() && !is_space(s_[i]) && !is_delimiter(s_[i]))) return std::nullopt;
    at_ = i;
    return v;
  }

  bool keyword(std::string_view word) {
    skip_space();
    if (s_.compare(at_, word.size(), word) != 0) return false;
    const std::size_t end = at_ + word.size();
    if (end < s_.size() && !is_space(s_[end]) && !is_delimiter(s_[end])) return false;
    at_ = end;
    return true;
  }

  // A dictionary's entries whose values are strings (other values are skipped).
  std::optional<std::map<std::string, std::string>> dictionary() {
    skip_space();
    if (s_.compare(at_, 2, "<<") != 0) return std::nullopt;
    at_ += 2;
    std::map<std::string, std::string> out;
    for (;;) {
      skip_space();
      if (at_ >= s_.size()) return std::nullopt;
      if (s_.compare(at_, 2, ">>") == 0) {
        at_ += 2;
        return out;
      }
      if (s_[at_] != '/') return std::nullopt;
      const std::string key = name();
      skip_space();
      if (at_ < s_.size() && s_[at_] == '(') out[key] = text_string(literal());
      else if (s_.compare(at_, 1, "<") == 0 && s_.compare(at_, 2, "<<") != 0) out[key] = text_string(hex());
      else if (!skip_value()) return std::nullopt;
    }
  }

 private:
  std::string name() {
    ++at_;
    const std::size_t begin = at_;
    while (at_ < s_.size() && !is_space(s_[at_]) && !is_delimiter(s_[at_])) ++at_;
    return std::string(s_.substr(begin, at_ - begin));
  }

  // Skips one value: a dictionary, array, string or name, or a run of plain tokens ("12 0 R").
  bool skip_value() {
    skip_space();
    if (at_ >= s_.size()) return false;
    const char c = s_[at_];
    if (c == '(') return literal(), true;
    if (s_.compare(at_, 2, "<<") == 0) return dictionary().has_value();
    if (c == '<') return hex(), true;
    if (c == '/') return name(), true;
    if (c == '[') {
      ++at_;
      for (;;) {
        skip_space();
        if (at_ >= s_.size()) return false;
        if (s_[at_] == ']') return ++at_, true;
        if (!skip_value()) return false;
      }
    }
    if (is_delimiter(c)) return false;
    while (at_ < s_.size() && !is_delimiter(s_[at_])) ++at_;   // numbers, true, null, "N G R"
    return true;
  }

  // The bytes of a literal string: escapes, octal codes, line continuations, end-of-lines as \n.
  std::string literal() {
    std::string out;
    int depth = 0;
    for (++at_; at_ < s_.size(); ++at_) {
      char c = s_[at_];
      if (c == '(') ++depth;
      if (c == ')' && depth-- == 0) {
        ++at_;
        return out;
      }
      if (c == '\r') {
        if (at_ + 1 < s_.size() && s_[at_ + 1] == '\n') ++at_;
        c = '\n';
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (++at_ >= s_.size()) break;
      c = s_[at_];
      switch (c) {
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case '\r':
          if (at_ + 1 < s_.size() && s_[at_ + 1] == '\n') ++at_;
          break;
        case '\n': break;
        default:
          if (c >= '0' && c <= '7') {
            int v = 0;
            for (int k = 0; k < 3 && at_ < s_.size() && s_[at_] >= '0' && s_[at_] <= '7'; ++k) v = v * 8 + (s_[at_++] - '0');
            --at_;
            out += static_cast<char>(v & 0xff);
          } else {
            out += c;   // \( \) \\ and unknown escapes stand for the character
          }
      }
    }
    return out;
  }

  std::string hex() {
    std::string out;
    int nibbles = 0, value = 0;
    for (++at_; at_ < s_.size() && s_[at_] != '>'; ++at_) {
      const char c = s_[at_];
      int v;
      if (c >= '0' && c <= '9') v = c - '0';
      else if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
      else if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
      else continue;
      value = value * 16 + v;
      if (++nibbles % 2 == 0) out += static_cast<char>(value), value = 0;
    }
    if (nibbles % 2) out += static_cast<char>(value * 16);
    ++at_;
    return out;
  }

  static void put_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) out += static_cast<char>(cp);
    else if (cp < 0x800) out += static_cast<char>(0xc0 | cp >> 6), out += static_cast<char>(0x80 | (cp & 0x3f));
    else if (cp < 0x10000)
      out += static_cast<char>(0xe0 | cp >> 12), out += static_cast<char>(0x80 | (cp >> 6 & 0x3f)),
          out += static_cast<char>(0x80 | (cp & 0x3f));
    else
      out += static_cast<char>(0xf0 | cp >> 18), out += static_cast<char>(0x80 | (cp >> 12 & 0x3f)),
          out += static_cast<char>(0x80 | (cp >> 6 & 0x3f)), out += static_cast<char>(0x80 | (cp & 0x3f));
  }

  // A PDF text string as UTF-8: UTF-16BE after FE FF, else PDFDocEncoding (ASCII, Latin-1 above).
  static std::string text_string(const std::string& bytes) {
    std::string out;
    if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0xfe && static_cast<unsigned char>(bytes[1]) == 0xff) {
      for (std::size_t i = 2; i + 1 < bytes.size(); i += 2) {
        unsigned u = static_cast<unsigned char>(bytes[i]) << 8 | static_cast<unsigned char>(bytes[i + 1]);
        if (u >= 0xd800 && u < 0xdc00 && i + 3 < bytes.size()) {
          const unsigned lo = static_cast<unsigned char>(bytes[i + 2]) << 8 | static_cast<unsigned char>(bytes[i + 3]);
          if (lo >= 0xdc00 && lo < 0xe000) {
            u = 0x10000 + ((u - 0xd800) << 10) + (lo - 0xdc00);
            i += 2;
          }
        }
        put_utf8(out, u);
      }
      return out;
    }
    for (char c : bytes) put_utf8(out, static_cast<unsigned char>(c));
    return out;
  }

  std::string_view s_;
  std::size_t at_;
};

// The last "/Info N G R" in the file: N and G.
std::optional<std::pair<long long, long long>> info_reference(std::string_view file) {
  for (std::size_t at = file.rfind("/Info"); at != std::string_view::npos; at = at ? file.rfind("/Info", at - 1) : std::string_view::npos) {
    Parser p(file, at + 5);
    if (p.at() < file.size() && !is_space(file[p.at()])) continue;   // /InfoX, another name
    const auto n = p.integer(), g = n ? p.integer() : std::nullopt;
    if (n && g && p.keyword("R")) return std::pair{*n, *g};
  }
  return std::nullopt;
}

// Where the body of "N G obj" starts in `text` (its last definition), or npos.
std::size_t plain_object(std::string_view text, long long n, long long g) {
  const std::string head = std::to_string(n) + " " + std::to_string(g) + " obj";
  for (std::size_t at = text.rfind(head); at != std::string_view::npos; at = at ? text.rfind(head, at - 1) : std::string_view::npos) {
    const std::size_t end = at + head.size();
    if ((at == 0 || is_space(text[at - 1])) && (end == text.size() || is_space(text[end]) || is_delimiter(text[end])))
      return end;
  }
  return std::string_view::npos;
}

// The stream data inflated, or nullopt (not deflated, or damaged).
std::optional<std::string> inflate_at(std::string_view data) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return std::nullopt;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(std::min<std::size_t>(data.size(), 1u << 30));
  std::string out;
  char buf[65536];
  int rc = Z_OK;
  while (rc == Z_OK && out.size() < (std::size_t(256) << 20)) {
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof buf;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(buf, sizeof buf - z.avail_out);
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) return std::nullopt;
  return out;
}

// An integer entry of a dictionary's text (/N 12), or nullopt.
std::optional<long long> entry(std::string_view dict, std::string_view key) {
  for (std::size_t at = dict.find(key); at != std::string_view::npos; at = dict.find(key, at + 1)) {
    Parser p(dict, at + key.size());
    if (p.at() < dict.size() && !is_space(dict[p.at()])) continue;   // /NX, another name
    if (auto v = p.integer()) return v;
  }
  return std::nullopt;
}

// Object N's dictionary in the last compressed object stream of the file that holds it, and
// where that stream starts; nullopt when none does.
std::optional<std::pair<std::size_t, PdfInfo>> from_object_streams(std::string_view file, long long n) {
  std::optional<std::pair<std::size_t, PdfInfo>> found;
  for (std::size_t at = file.find("/ObjStm"); at != std::string_view::npos; at = file.find("/ObjStm", at + 1)) {
    const std::size_t begin = file.rfind(" obj", at), stream = file.find("stream", at);
    if (begin == std::string_view::npos || stream == std::string_view::npos) continue;
    const std::string_view dict = file.substr(begin, stream - begin);
    if (dict.find("/FlateDecode") == std::string_view::npos) continue;
    const auto count = entry(dict, "/N"), first = entry(dict, "/First");
    if (!count || !first) continue;
    std::size_t data = stream + 6;
    if (data < file.size() && file[data] == '\r') ++data;
    if (data < file.size() && file[data] == '\n') ++data;
    const std::optional<std::string> body = inflate_at(file.substr(data));
    if (!body) continue;
    Parser header(*body, 0);
    for (long long i = 0; i < *count; ++i) {
      const auto number = header.integer(), offset = number ? header.integer() : std::nullopt;
      if (!offset) break;
      if (*number != n) continue;
      Parser object(*body, static_cast<std::size_t>(*first + *offset));
      if (auto d = object.dictionary()) found = std::pair{begin, std::move(*d)};
      break;
    }
  }
  return found;
}

}  // namespace

std::optional<PdfInfo> read_pdf_info(const std::string& file, const std::string& name) {
  const auto ref = info_reference(file);
  if (!ref) return std::nullopt;
  const std::string what = name + ": the PDF's Info dictionary (object " + std::to_string(ref->first) + ")";
  // The definition nearest the end is the newest (updates are appended), plain or in a stream.
  const std::size_t body = plain_object(file, ref->first, ref->second);
  auto streamed = from_object_streams(file, ref->first);
  if (streamed && (body == std::string::npos || streamed->first > body)) return std::move(streamed->second);
  if (body != std::string::npos) {
    Parser p(file, body);
    if (auto d = p.dictionary()) return d;
    throw std::runtime_error(what + " is not a dictionary");
  }
  throw std::runtime_error(what + " is not in the file, nor in an object stream it can read");
}

}  // namespace cardan::output
