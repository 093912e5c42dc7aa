#include "json_writer.hpp"

#include <cmath>
#include <cstdio>

#include "report_format.hpp"

namespace vpc::app {

std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\r':
        o += "\\r";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\b':
        o += "\\b";
        break;
      case '\f':
        o += "\\f";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          o += buf;
        } else {
          o += ch;
        }
    }
  }
  return o + "\"";
}

void JsonWriter::key(const std::string& k) {
  separator();
  out_ += json_quote(k) + ": ";
  after_key_ = true;
}

void JsonWriter::numbers(const std::vector<double>& v) {
  begin_array(Layout::Inline);
  for (const double x : v) value(x);
  end_array();
}

void JsonWriter::strings(const std::vector<std::string>& v) {
  begin_array(Layout::Inline);
  for (const std::string& s : v) value(s);
  end_array();
}

std::string JsonWriter::number(double v) const {
  if (!std::isfinite(v)) return "null";
  return numbers_ == Numbers::Exact ? format_exact(v) : num(v);
}

void JsonWriter::separator() {
  if (first_.empty()) return;
  if (!first_.back()) out_ += ",";
  first_.back() = false;
  if (inline_.back()) {
    if (out_.back() == ',') out_ += " ";
  } else {
    newline();
  }
}

void JsonWriter::newline() {
  out_ += "\n" + std::string(2 * static_cast<std::size_t>(block_depth_), ' ');
}

void JsonWriter::raw(const std::string& text) {
  if (!after_key_) separator();
  after_key_ = false;
  out_ += text;
}

void JsonWriter::open(char c, Layout layout) {
  if (!after_key_) separator();
  after_key_ = false;
  out_ += c;
  first_.push_back(true);
  inline_.push_back(layout == Layout::Inline);
  if (layout == Layout::Block) ++block_depth_;
}

void JsonWriter::close(char c) {
  const bool empty = first_.back();
  const bool was_inline = inline_.back();
  first_.pop_back();
  inline_.pop_back();
  if (!was_inline) --block_depth_;
  if (!empty && !was_inline) newline();
  out_ += c;
}

}  // namespace vpc::app
