/// @file
/// @brief The JSON writer of the apps: scenario.json, summary.json, campaign.json and the
/// scenario of a replayed campaign run are all written with it, and json_quote() is the one
/// string escaper.
#pragma once

#include <string>
#include <type_traits>
#include <vector>

#include <vpc/core/types.hpp>

namespace vpc::app {

/// JSON string literal of s: quotes, backslashes and control characters escaped.
std::string json_quote(const std::string& s);

/// @brief A streaming JSON writer. A block container puts each entry on its own line, indented by
/// two spaces per enclosing block container; an inline container keeps its entries on one line,
/// separated by ", ". A block container may sit inside an inline one (its entries are indented
/// one level deeper than the enclosing block).
class JsonWriter {
 public:
  /// How numbers are written.
  enum class Numbers {
    Exact,      ///< the shortest form that reads back to the same double (format_exact()).
    TenDigits,  ///< ten significant digits (json_num()), for reports.
  };
  /// How a container lays out its entries.
  enum class Layout { Block, Inline };

  explicit JsonWriter(Numbers numbers = Numbers::Exact) : numbers_(numbers) {}

  /// The document written so far, with a final newline.
  std::string str() const { return out_ + "\n"; }

  void begin_object(Layout layout = Layout::Block) { open('{', layout); }
  void end_object() { close('}'); }
  void begin_array(Layout layout = Layout::Block) { open('[', layout); }
  void end_array() { close(']'); }
  /// The key of the next member of an object.
  void key(const std::string& k);

  void value(double v) { raw(number(v)); }
  void value(bool v) { raw(v ? "true" : "false"); }
  void value(const std::string& v) { raw(json_quote(v)); }
  void value(const char* v) { raw(json_quote(v)); }
  template <typename Int,
            std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, bool>, int> = 0>
  void value(Int v) {
    raw(std::to_string(v));
  }
  void null() { raw("null"); }
  /// key(k) then value(v): one member of an object.
  template <typename T>
  void member(const std::string& k, const T& v) {
    key(k);
    value(v);
  }

  /// An inline array of the entries of a vector or matrix expression, as doubles.
  template <typename Derived>
  void numbers(const Eigen::MatrixBase<Derived>& v) {
    begin_array(Layout::Inline);
    for (Index i = 0; i < v.size(); ++i) value(static_cast<double>(v(i)));
    end_array();
  }
  /// An inline array of doubles.
  void numbers(const std::vector<double>& v);
  /// An inline array of strings.
  void strings(const std::vector<std::string>& v);

  /// Switches how the numbers that follow are written; returns the mode it replaces.
  Numbers set_numbers(Numbers numbers) {
    const Numbers old = numbers_;
    numbers_ = numbers;
    return old;
  }

  /// A number as this writer writes it; null for inf/NaN (JSON has no literal for them).
  std::string number(double v) const;

 private:
  void separator();
  void newline();
  void raw(const std::string& text);
  void open(char c, Layout layout);
  void close(char c);

  Numbers numbers_;
  std::string out_;
  std::vector<bool> first_, inline_;  // per open container: no entry yet, inline layout
  int block_depth_ = 0;               // open block containers
  bool after_key_ = false;
};

}  // namespace vpc::app
