// The Info dictionary of a PDF file (/Title, /Creator, /Keywords, ... as UTF-8), read from the
// file's own structure, without a PDF library:
//   1. the /Info reference: the last "/Info N G R" in the file. It is in the trailer dictionary,
//      or in the dictionary of a cross-reference stream (PDF 1.5): plain text either way, and the
//      last one is the newest (an incremental update appends a trailer);
//   2. object "N G obj": plain in the file (cairo 1.16), or inside a compressed object stream
//      (/Type /ObjStm, as cairo 1.17.6 and later write with PDF 1.5): inflated with zlib, its
//      header lists /N pairs "object-number offset", offsets counted from /First;
//   3. the dictionary's string values: literal strings (balanced parentheses, backslash escapes,
//      octal \ddd) and hex strings, as text strings: UTF-16BE after a FE FF byte-order mark
//      (cairo writes so any value with a newline or a non-ASCII character), else PDFDocEncoding,
//      whose printable ASCII is ASCII (other bytes are taken as Latin-1).
// Encrypted files are not supported (their strings are ciphertext).
#pragma once

#include <map>
#include <optional>
#include <string>

namespace cardan::output {

using PdfInfo = std::map<std::string, std::string>;   // key without its '/', value as UTF-8

// The Info dictionary of the PDF bytes `file`; nullopt when it has none. Throws
// std::runtime_error naming `name` when the dictionary cannot be found or read where the
// reference points.
std::optional<PdfInfo> read_pdf_info(const std::string& file, const std::string& name);

}  // namespace cardan::output
