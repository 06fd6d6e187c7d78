// One line of the serial link (docs/pil.md "The serial line"): a checksummed
// sentence `$...*hh` CR LF, optionally behind a TAG block `\...*hh\`.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace detune::sil::pil {

// `$<body>*hh` CR LF.
std::string sentence_line(std::string_view body);
// A sensor sentence (whole, CR LF included) behind its TAG block \s:<sfi>,c:<utime_us>*hh\.
std::string tagged_line(std::string_view sfi, int64_t utime_us, std::string_view sentence);
// Empty if `line` is a well-formed `$...*hh` CR LF whose checksum holds, else what is wrong.
std::string line_problem(std::string_view line);
// The comma-separated fields between `$` and `*` (the first is the address, e.g. "PDTN").
std::vector<std::string> line_fields(std::string_view line);
// The line without its CR LF, for messages.
std::string printable(std::string_view line);

}  // namespace detune::sil::pil
