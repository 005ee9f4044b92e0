// Numbers as text, the two ways cardan writes them.
#pragma once

#include <string>

namespace cardan {

// %.17g: every double reads back exactly (CSV columns).
std::string format_double(double v);

// The shortest text that reads back as the same double (messages, keys, labels, canonical form).
std::string format_number(double x);

// `s` as one word for a POSIX shell: single-quoted, inner quotes as '\''.
std::string shell_quote(const std::string& s);

}  // namespace cardan
