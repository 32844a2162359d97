#pragma once
// Internals shared by the mesh readers and writers: whole-file reading with clear errors, a
// cursor over the text that yields lines or tokens and knows its line number, and
// locale-independent number parsing and printing (std::from_chars / std::to_chars: strtod and
// printf follow the C locale, which an application may have changed).

#include <cctype>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "fracture/result.hpp"

namespace fracture::detail {

/// The name of a data source in messages: the quoted path, or `fallback` when there is none.
inline std::string source_name(const std::string& source, const char* fallback) {
  return source.empty() ? std::string(fallback) : "'" + source + "'";
}

/// Turns an exception escaping from std or a third-party parser into an Error (nothing throws
/// out of the library). Running out of memory is reported as a budget, not as a bug.
inline Error error_from_exception(const std::string& context) {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    return {ErrorCode::BudgetExceeded, context + ": out of memory"};
  } catch (const std::exception& e) {
    return {ErrorCode::InternalError, context + ": unexpected exception: " + e.what()};
  } catch (...) {
    return {ErrorCode::InternalError, context + ": unexpected exception"};
  }
}

/// Reads the whole file at `path` into `text` (without a leading UTF-8 byte order mark).
/// FileNotFound when it does not exist or cannot be opened, EmptyFile when it holds nothing but
/// whitespace.
inline Status read_text_file(const std::string& path, std::string& text) {
  std::error_code ec;
  const std::filesystem::path p(path);
  if (!std::filesystem::exists(p, ec)) return {ErrorCode::FileNotFound, "cannot open '" + path + "': no such file"};
  if (std::filesystem::is_directory(p, ec)) return {ErrorCode::FileNotFound, "cannot read '" + path + "': it is a directory"};
  std::ifstream in(p, std::ios::binary);
  if (!in) return {ErrorCode::FileNotFound, "cannot open '" + path + "' for reading"};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0 || !in) return {ErrorCode::FileNotFound, "cannot read '" + path + "': not a seekable file"};
  text.assign(static_cast<size_t>(size), '\0');
  if (size > 0) in.read(&text[0], static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) return {ErrorCode::TruncatedFile, "cannot read '" + path + "': read stopped early"};
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 byte order mark
  if (text.find_first_not_of(" \t\r\n\f\v") == std::string::npos) return {ErrorCode::EmptyFile, "'" + path + "' is empty"};
  return {};
}

/// Writes `content` to `path`, replacing the file. FileNotFound when the file cannot be created,
/// TruncatedFile when writing fails part-way (a full disk leaves a truncated file).
inline Status write_text_file(const std::string& path, const std::string& content) {
  std::ofstream out(std::filesystem::path(path), std::ios::binary | std::ios::trunc);
  if (!out) return {ErrorCode::FileNotFound, "cannot open '" + path + "' for writing"};
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) return {ErrorCode::TruncatedFile, "writing '" + path + "' failed part-way"};
  return {};
}

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// A cursor over a text held in memory. It yields the tokens of whole lines (next_line) or single
/// tokens across line breaks (next_token), skipping `comment` to the end of the line when set,
/// and knows the 1-based number of the line it last read from, for messages.
class TextCursor {
 public:
  explicit TextCursor(std::string_view text, char comment = '\0') : text_(text), comment_(comment) {}

  /// The whitespace-separated tokens of the next line that has any; false at the end.
  bool next_line(std::vector<std::string_view>& tokens) {
    tokens.clear();
    while (pos_ < text_.size()) {
      size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(pos_, end - pos_);
      last_line_ = line_;
      pos_ = end < text_.size() ? end + 1 : end;
      if (end < text_.size()) ++line_;
      if (comment_ != '\0') {
        const size_t c = line.find(comment_);
        if (c != std::string_view::npos) line = line.substr(0, c);
      }
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && is_blank(line[i])) ++i;
        const size_t start = i;
        while (i < line.size() && !is_blank(line[i])) ++i;
        if (i > start) tokens.push_back(line.substr(start, i - start));
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }

  /// The next line exactly as written (without its line break, comments kept); false at the end.
  bool next_raw_line(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    last_line_ = line_;
    pos_ = end < text_.size() ? end + 1 : end;
    if (end < text_.size()) ++line_;
    return true;
  }

  /// The next token, crossing line breaks; false at the end.
  bool next_token(std::string_view& token) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (is_blank(c)) {
        ++pos_;
      } else if (comment_ != '\0' && c == comment_) {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
    if (pos_ >= text_.size()) return false;
    const size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && !is_blank(text_[pos_]) && !(comment_ != '\0' && text_[pos_] == comment_)) ++pos_;
    last_line_ = line_;
    token = text_.substr(start, pos_ - start);
    return true;
  }

  /// Line number (1-based) of the line or token read last.
  int line() const { return last_line_; }
  /// Bytes not yet read: announced counts are capped against it.
  size_t remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  char comment_;
  size_t pos_ = 0;
  int line_ = 1;       // line of pos_
  int last_line_ = 0;  // line of the last line or token returned
};

/// Parses a whole token as a double (a leading '+' allowed; "nan" and "inf" accepted, so the
/// callers can report them). Overflow gives +-Inf and underflow +-0, as strtod does.
inline bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return false;
  const char* last = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), last, out);
  if (ptr != last) return false;
  if (ec == std::errc::result_out_of_range) {
    const bool negative = s.front() == '-';
    const size_t e = s.find_first_of("eE");
    const bool tiny = e != std::string_view::npos && e + 1 < s.size() && s[e + 1] == '-';
    out = tiny ? (negative ? -0.0 : 0.0) : (negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity());
    return true;
  }
  return ec == std::errc();
}

/// Parses a whole token as a 64-bit integer (a leading '+' allowed).
inline bool parse_int(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return false;
  const char* last = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), last, out);
  return ec == std::errc() && ptr == last;
}

/// "file:line: what", the ParseError every reader gives for malformed content.
inline Error parse_error(const std::string& path, int line, const std::string& what) {
  return {ErrorCode::ParseError, "'" + path + "' line " + std::to_string(line) + ": " + what};
}

/// The TruncatedFile error for a file that ends before the `count` `what` its header announces.
inline Error truncated_error(const std::string& path, long long count, const std::string& what, long long found) {
  return {ErrorCode::TruncatedFile,
          "'" + path + "' is truncated: it announces " + std::to_string(count) + " " + what + " but ends after " + std::to_string(found)};
}

/// Checks a count announced by a header: a non-negative int, and no more records than the rest
/// of the file can hold at `min_bytes` each (so a corrupt "1e12 nodes" cannot allocate terabytes).
inline Status check_count(const std::string& path, int line, long long count, const char* what, size_t remaining, size_t min_bytes) {
  if (count < 0 || count > std::numeric_limits<int>::max())
    return parse_error(path, line, "invalid number of " + std::string(what) + " " + std::to_string(count));
  if (static_cast<unsigned long long>(count) > remaining / min_bytes + 1)
    return Error{ErrorCode::TruncatedFile, "'" + path + "' is truncated: line " + std::to_string(line) + " announces " + std::to_string(count) + " " +
                                               what + " but only " + std::to_string(remaining) + " bytes follow"};
  return {};
}

/// Lower-case copy, for case-insensitive keywords and extensions.
inline std::string to_lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

/// Appends `v` in the shortest form that reads back to exactly the same double.
inline void append_number(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, res.ptr);
}

inline void append_number(std::string& out, long long v) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, res.ptr);
}

inline void append_number(std::string& out, int v) { append_number(out, static_cast<long long>(v)); }

}  // namespace fracture::detail
