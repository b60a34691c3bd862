// Quoting untrusted bytes (a damaged file's content, a decoder's message about it) in messages.
#pragma once

#include <string>
#include <string_view>

namespace atl::util {

// Every byte outside printable ASCII (0x20..0x7e) as \xNN, so raw bytes of a damaged file
// never reach a terminal (escape sequences) or a log. Non-ASCII UTF-8 is escaped too: the
// text may be any bytes, and one rule is easier to trust than a UTF-8 validator. Backslashes
// stay as they are, so escaping twice changes nothing.
std::string printable(std::string_view text);

} // namespace atl::util
