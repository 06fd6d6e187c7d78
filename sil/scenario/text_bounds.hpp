// The bounds a scenario text must keep before toml++ sees it: its size and its
// nesting depth. toml++ parses dotted keys and [table.headers] recursively with
// no depth limit of its own (31,250 dotted levels, a 62 KB file, overflow the
// stack); a cheap pre-scan that understands just enough TOML (strings, comments,
// keys, brackets) measures the depth first. Header-only: the scenario loader
// and its fuzz target compile it with no build change.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace detune::sil {

// Why 64 KiB: the largest shipped scenario is 3.8 KB and the effective scenario
// must fit RUN_CONFIG's 16384 bytes of text; a source file four times that leaves
// room for comments, and anything larger is not a scenario.
inline constexpr size_t kMaxScenarioBytes = 64 * 1024;

// Why 16: the deepest path a scenario needs is 3 (bridge.l1_heading.k, a
// [[faults]] entry's key); 16 leaves room for an unknown key to be reported as
// such, and toml++'s recursion is trivially shallow there.
inline constexpr int kMaxNestingDepth = 16;

// Where the text breaks a bound, or line 0 if it keeps them.
struct TextBoundViolation {
    int line = 0, column = 0;
    std::string what;
};

namespace text_bounds_detail {

// A reader over the text that keeps the line and column of the next byte.
class Cursor {
  public:
    explicit Cursor(const std::string& text) : text_(text) {}
    bool done() const { return pos_ >= text_.size(); }
    char peek(size_t ahead = 0) const { return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0'; }
    char next() {
        const char c = text_[pos_++];
        if (c == '\n') {
            ++line_;
            column_ = 1;
        } else {
            ++column_;
        }
        return c;
    }
    bool starts_with(const char* s) const { return text_.compare(pos_, std::char_traits<char>::length(s), s) == 0; }
    int line() const { return line_; }
    int column() const { return column_; }

  private:
    const std::string& text_;
    size_t pos_ = 0;
    int line_ = 1, column_ = 1;
};

inline bool is_ascii(char c) {
    return static_cast<unsigned char>(c) < 0x80;
}

// toml++ 3.3 (Debian 12) classifies some non-ASCII characters as whitespace or not
// by a lookup that reaches __builtin_unreachable for most of them (U+00A1-U+0499,
// U+2C5E-U+3057, U+FB26-U+FEFE; marzer/tomlplusplus#190, #295, fixed upstream
// after 3.3): undefined behaviour, found by fuzz_scenario_load. It asks only
// outside string values (keys, quoted ones included, bare values, between tokens)
// and in a multi-line basic string right after a backslash and after a
// line-ending backslash. None of those places needs non-ASCII in a scenario (its
// keys are ASCII), so there it is refused.
inline constexpr const char* kNonAsciiRefused =
    "a non-ASCII character where toml++ 3.3 has undefined behaviour on it (marzer/tomlplusplus#190): outside a "
    "string value or a comment (scenario keys are ASCII), or after a backslash in a \"\"\" string";

// After a backslash in a multi-line basic string: the escaped character, or for a
// line-ending backslash the whitespace and newlines it trims; refuses non-ASCII there.
inline bool skip_escape(Cursor& in) {
    in.next();  // the backslash
    const char c = in.peek();
    if (!is_ascii(c)) return false;
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
        if (!in.done()) in.next();
        return true;
    }
    while (in.peek() == ' ' || in.peek() == '\t' || in.peek() == '\r' || in.peek() == '\n') in.next();
    return is_ascii(in.peek());
}

// Skips a string whose opening quote is next: basic "..." (backslash escapes),
// literal '...', and their multi-line forms """...""" and '''...''' (which may
// end in up to two more quotes of content). A one-line string ends at the end
// of its line, as toml++ stops there with a syntax error. False where it meets
// a non-ASCII character toml++ cannot take (a key's, or after a backslash); the
// cursor is then on it.
inline bool skip_string(Cursor& in, bool is_key) {
    const char quote = in.peek();
    const bool basic = quote == '"';
    const bool multi = in.peek(1) == quote && in.peek(2) == quote;
    for (int i = 0; i < (multi ? 3 : 1); ++i) in.next();
    while (!in.done()) {
        const char c = in.peek();
        if (!multi && c == '\n') return true;
        if (is_key && !is_ascii(c)) return false;
        if (basic && c == '\\') {
            if (multi && !skip_escape(in)) return false;
            if (!multi) {
                in.next();
                if (!in.done()) in.next();
            }
            continue;
        }
        if (c == quote && (!multi || (in.peek(1) == quote && in.peek(2) == quote))) {
            for (int i = 0; i < (multi ? 3 : 1); ++i) in.next();
            for (int extra = 0; multi && extra < 2 && in.peek() == quote; ++extra) in.next();
            return true;
        }
        in.next();
    }
    return true;
}

inline void skip_comment(Cursor& in) {
    while (!in.done() && in.peek() != '\n') in.next();
}

// The depth scan. Depth counts the keys and indices on a value's path from the
// root: `a.b = 1` puts 1 at 2, `[x.y]` then `k = 1` at 3, `[[f]]` then `k = 1`
// at 3 (f, its entry, k), `a = [[1]]` at 3, `a = {b = {c = 1}}` at 3.
class DepthScan {
  public:
    explicit DepthScan(const std::string& text) : in_(text) {}

    TextBoundViolation run() {
        while (!in_.done() && violation_.line == 0) step();
        return violation_;
    }

  private:
    struct Open {
        char bracket;  // '[' array, '{' inline table
        int depth;     // of its elements (array) or of the table itself (inline table)
    };
    Cursor in_;
    std::vector<Open> open_;
    bool line_start_ = true, expect_key_ = true;
    int key_segments_ = 1, value_depth_ = 0, table_depth_ = 0;
    TextBoundViolation violation_;

    void check(int depth, const char* what) {
        if (depth > kMaxNestingDepth && violation_.line == 0)
            violation_ = {in_.line(), in_.column(),
                          std::string(what) + " nests " + std::to_string(depth) + " levels deep, more than the " +
                              std::to_string(kMaxNestingDepth) +
                              " allowed (dotted key segments, [table] headers, inline tables and arrays; a "
                              "scenario needs 3)"};
    }
    void refuse_non_ascii() {
        if (violation_.line == 0) violation_ = {in_.line(), in_.column(), kNonAsciiRefused};
    }
    void string(bool is_key) {
        if (!skip_string(in_, is_key)) refuse_non_ascii();
    }
    int key_base() const { return open_.empty() ? table_depth_ : open_.back().depth; }
    void begin_key() {
        expect_key_ = true;
        key_segments_ = 1;
    }

    void step() {
        const char c = in_.peek();
        if (c == '\n') {
            in_.next();
            if (open_.empty()) {
                line_start_ = true;
                begin_key();
            }
            return;
        }
        if (c == ' ' || c == '\t' || c == '\r') return void(in_.next());
        if (c == '#') return skip_comment(in_);
        if (line_start_ && open_.empty()) {
            line_start_ = false;
            if (c == '[') return table_header();
        }
        if (c == '"' || c == '\'') return string(expect_key_);
        if (!is_ascii(c)) return refuse_non_ascii();
        if (expect_key_) return key_char();
        value_char();
    }

    // [a.b.c] or [[a.b.c]]: the keys below it sit at its segments (+1 for the
    // array entry of [[...]]).
    void table_header() {
        in_.next();
        const bool array_of_tables = in_.peek() == '[';
        if (array_of_tables) in_.next();
        int segments = 1;
        while (!in_.done() && in_.peek() != ']' && in_.peek() != '\n') {
            if (in_.peek() == '"' || in_.peek() == '\'') {
                string(true);
                continue;
            }
            if (!is_ascii(in_.peek())) return refuse_non_ascii();
            if (in_.next() == '.') ++segments;
        }
        table_depth_ = segments + (array_of_tables ? 1 : 0);
        check(table_depth_, "this table header");
        while (in_.peek() == ']') in_.next();
        begin_key();
    }

    void key_char() {
        const char c = in_.next();
        if (c == '.') {
            ++key_segments_;
        } else if (c == '=') {
            value_depth_ = key_base() + key_segments_;
            check(value_depth_, "this key");
            expect_key_ = false;
        } else if (c == '}') {
            close();  // {} or a trailing comma
        }
    }

    void value_char() {
        const char c = in_.next();
        if (c == '[') {
            open_.push_back({'[', value_depth_ + 1});
            value_depth_ += 1;
            check(value_depth_, "this array");
        } else if (c == '{') {
            open_.push_back({'{', value_depth_});
            begin_key();
        } else if (c == ']' || c == '}') {
            close();
        } else if (c == ',' && !open_.empty()) {
            if (open_.back().bracket == '{') {
                begin_key();
            } else {
                value_depth_ = open_.back().depth;
            }
        } else if (c != ',') {
            bare_value();
        }
    }

    // A bare value (a number, a boolean, a date, or junk) runs to the next value
    // terminator, as toml++ reads it: a quote inside it opens no string, and
    // toml++ asks of every character whether it is whitespace, so non-ASCII is
    // refused anywhere in it.
    void bare_value() {
        for (char c = in_.peek(); !in_.done(); c = in_.peek()) {
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ']' || c == '}' || c == ',' || c == '#') return;
            if (!is_ascii(c)) return refuse_non_ascii();
            in_.next();
        }
    }

    void close() {
        if (!open_.empty()) open_.pop_back();
        expect_key_ = false;  // the closed value is done: a ',' or a closing bracket follows
    }
};

}  // namespace text_bounds_detail

// The first bound the text breaks (size, then nesting), or line 0.
inline TextBoundViolation check_text_bounds(const std::string& text) {
    if (text.size() > kMaxScenarioBytes)
        return {1, 1,
                "the scenario is " + std::to_string(text.size()) + " bytes, more than the " +
                    std::to_string(kMaxScenarioBytes) + " allowed"};
    return text_bounds_detail::DepthScan(text).run();
}

}  // namespace detune::sil
