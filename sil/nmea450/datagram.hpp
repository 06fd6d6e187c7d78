// IEC 61162-450 datagram framing (docs/nmea.md): the sentence header `UdPbC\0`,
// then one line per sentence, `\s:<SFI>[,d:<SFI>],n:<line count>,c:<time>*hh\` and
// the sentence itself (with its own `*hh` CR LF). The TAG block's checksum is the
// XOR of what lies between the first `\` and its `*`, as for a sentence.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace detune::sil::nmea450 {

// An SFI: two upper-case letters or digits and four digits ("HE0001"). Returns
// an empty string if `sfi` is one, else what is wrong with it.
std::string sfi_problem(std::string_view sfi);

class Datagram {
  public:
    Datagram();  // the header alone

    // One line: its TAG block (source, optional destination, line count, time in
    // ms) and `sentence`, a whole sentence ending CR LF. Throws std::invalid_argument
    // (naming it) on a malformed SFI or a sentence without CR LF.
    void add_line(std::string_view source, std::string_view destination, uint32_t line_count, int64_t time_ms,
                  std::string_view sentence);

    const std::string& bytes() const { return bytes_; }
    bool empty() const { return lines_ == 0; }
    int lines() const { return lines_; }

  private:
    std::string bytes_;
    int lines_ = 0;
};

// "*hh": the XOR checksum of `text` in two upper-case hex digits, with its star.
std::string checksum_suffix(std::string_view text);

}  // namespace detune::sil::nmea450
