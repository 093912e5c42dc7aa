#include "expression.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <vpc/core/types.hpp>

namespace vpc::app {

namespace {

/// Recursive-descent evaluator of  expr := term (('+'|'-') term)*,  term := unary (('*'|'/')
/// unary)*,  unary := ('+'|'-') unary | primary,  primary := number | 'pi' | '(' expr ')'.
class ExpressionParser {
 public:
  explicit ExpressionParser(const std::string& text) : text_(text) {}

  double parse() {
    skip_space();
    if (pos_ == text_.size()) fail("empty expression");
    const double v = expr();
    skip_space();
    if (pos_ != text_.size()) fail(std::string("unexpected '") + text_[pos_] + "'");
    if (!std::isfinite(v)) fail("the result is not finite");
    return v;
  }

 private:
  // Nesting bound, so that a hostile string cannot overflow the stack.
  static constexpr int kMaxDepth = 64;

  [[noreturn]] void fail(const std::string& why) const {
    throw ExpressionError("cannot evaluate '" + text_ + "': " + why + " at position " +
                          std::to_string(pos_ + 1) +
                          " (expected numbers, pi, + - * / and parentheses, e.g. 3*pi/8)");
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  double expr() {
    if (++depth_ > kMaxDepth) fail("expression nested too deeply");
    double v = term();
    for (;;) {
      if (accept('+')) {
        v += term();
      } else if (accept('-')) {
        v -= term();
      } else {
        break;
      }
    }
    --depth_;
    return v;
  }
  double term() {
    double v = unary();
    for (;;) {
      if (accept('*')) {
        v *= unary();
      } else if (accept('/')) {
        const std::size_t at = pos_;
        const double d = unary();
        if (d == 0.0) {
          pos_ = at;
          fail("division by zero");
        }
        v /= d;
      } else {
        break;
      }
    }
    return v;
  }
  double unary() {
    if (++depth_ > kMaxDepth) fail("expression nested too deeply");
    double v = 0.0;
    if (accept('-')) {
      v = -unary();
    } else if (accept('+')) {
      v = unary();
    } else {
      v = primary();
    }
    --depth_;
    return v;
  }
  double primary() {
    skip_space();
    if (pos_ == text_.size()) fail("unexpected end; expected a number, 'pi' or '('");
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      const double v = expr();
      if (!accept(')')) fail("missing ')'");
      return v;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = pos_;
      while (pos_ < text_.size() &&
             (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
        ++pos_;
      }
      const std::string name = text_.substr(start, pos_ - start);
      if (name == "pi" || name == "PI") return kPi;
      pos_ = start;
      fail("unknown name '" + name + "' (only 'pi' is known)");
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    fail(std::string("unexpected '") + c + "'; expected a number, 'pi' or '('");
  }
  // digits [. digits] [(e|E) [+|-] digits], then strtod on exactly that span.
  double number() {
    const std::size_t start = pos_;
    auto digits = [this] {
      std::size_t n = 0;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        ++pos_;
        ++n;
      }
      return n;
    };
    std::size_t n = digits();
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      n += digits();
    }
    if (n == 0) fail("malformed number");
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (digits() == 0) fail("malformed exponent");
    }
    const std::string span = text_.substr(start, pos_ - start);
    return std::strtod(span.c_str(), nullptr);
  }

  const std::string& text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

double evaluate_expression(const std::string& text) { return ExpressionParser(text).parse(); }

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string suggest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  for (const std::string& c : candidates) {
    const bool related = word.size() >= 2 && (c.find(word) != std::string::npos ||
                                              (c.size() >= 2 && word.find(c) != std::string::npos));
    if (related && (best.empty() || c.size() < best.size())) best = c;
  }
  if (!best.empty()) return best;
  best = nearest_word(word, candidates);
  if (best.empty()) return best;
  const std::size_t limit = std::max<std::size_t>(2, std::max(word.size(), best.size()) / 2);
  return edit_distance(word, best) <= limit ? best : std::string();
}

}  // namespace vpc::app
