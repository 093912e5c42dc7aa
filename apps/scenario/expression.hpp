/// @file
/// @brief The arithmetic expressions of scenario files (`3*pi/8`) and the edit distance behind
/// the reader's "did you mean" suggestions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <vpc/core/error.hpp>

namespace vpc::app {

/// An arithmetic expression that cannot be evaluated; the message names the text.
class ExpressionError : public vpc::Error {
 public:
  explicit ExpressionError(const std::string& what) : vpc::Error(what) {}
};

/// @brief Evaluates a scalar arithmetic expression: numbers (`0.5`, `1e-4`), `pi`, `+ - * /`,
/// unary minus and parentheses, e.g. `3*pi/8` or `-pi/16`. Nothing else is evaluated.
/// @param[in] text  the expression.
/// @return its finite value.
/// @throws ExpressionError naming the text and the position of the problem (unknown name, division
///         by zero, unbalanced parenthesis, trailing characters, non-finite result).
double evaluate_expression(const std::string& text);

/// @brief Levenshtein edit distance between two strings (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// @brief The candidate nearest to `word` by edit distance (the first one on ties); empty when
/// there is no candidate.
std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates);

/// @brief A plausible intended candidate for a misspelt `word`: the shortest candidate containing
/// it (or contained in it, `rk4` -> `local_rk4`), else the nearest one by edit distance if at most
/// max(2, half the longer length) edits away; empty when nothing is close.
std::string suggest_word(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace vpc::app
